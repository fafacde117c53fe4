# MCAP recording and replay (issue 26): the writer and reader (unit tests), lookout record and
# lookout play over loopback DDS, and the recording read by the tools' own npm libraries.
if(NOT TARGET lookout-record)
  return()
endif()
lookout_add_gtests(record LIBS lookout_mcap lookout_bag_dds lookout_idl
                   EXCEPT record_play_test.cpp)
