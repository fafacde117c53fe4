# MCAP recording and replay (issue 26): the writer and reader (unit tests), lookout record and
# lookout play over loopback DDS, and the recording read by the tools' own npm libraries.
if(NOT TARGET lookout-record)
  return()
endif()
lookout_add_gtests(record LIBS lookout_mcap lookout_bag_dds lookout_idl
                   EXCEPT record_play_test.cpp)

# lookout record and lookout play as a user runs them, against raw DDS publishers and readers.
lookout_add_gtest(record_play_test SOURCES record_play_test.cpp
                  LIBS lookout_mcap lookout_runtime TIMEOUT 600 LABELS integration)
target_compile_definitions(record_play_test PRIVATE
                           LOOKOUT_RECORD="$<TARGET_FILE:lookout-record>"
                           LOOKOUT_PLAY="$<TARGET_FILE:lookout-play>")
add_dependencies(record_play_test lookout-record lookout-play)
