# MCAP recording and replay (issue 26): the writer and reader (unit tests), lookout record and
# lookout play over loopback DDS, and the recording read by the tools' own npm libraries.
if(NOT TARGET lookout-record)
  return()
endif()
lookout_add_gtests(record LIBS lookout_mcap lookout_bag_dds lookout_idl
                   EXCEPT record_play_test.cpp recorder_component_test.cpp recorder_benchmark.cpp
                        play_dashboard_test.cpp record_whole_search_test.cpp)
# The Recorder component in one process with its publishers.
lookout_add_gtest(record_recorder_component_test SOURCES recorder_component_test.cpp
                  LIBS lookout_record_components lookout_runtime)

# lookout record and lookout play as a user runs them, against raw DDS publishers and readers.
lookout_add_gtest(record_play_test SOURCES record_play_test.cpp
                  LIBS lookout_mcap lookout_bag_dds lookout_runtime TIMEOUT 600 LABELS integration)
target_compile_definitions(record_play_test PRIVATE
                           LOOKOUT_RECORD="$<TARGET_FILE:lookout-record>"
                           LOOKOUT_PLAY="$<TARGET_FILE:lookout-play>")
add_dependencies(record_play_test lookout-record lookout-play)

# A whole search (a small generated world) without a recorder, with the Recorder component and
# with lookout record beside it: the same found objects, views and robot time; that recording
# played by lookout play to lookout_dashboard shows the search. 21 s at load 2, 134 s (without
# the dashboard part) at load 16.
if(TARGET lookout_search_components AND TARGET lookout-world AND TARGET lookout_dashboard)
  lookout_add_gtest(record_whole_search_test SOURCES record_whole_search_test.cpp
                    LIBS nlohmann_json::nlohmann_json TIMEOUT 600 LABELS "integration;slow")
  target_compile_definitions(record_whole_search_test PRIVATE
                             LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
                             LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>"
                             LOOKOUT_WORLD_TOOL="$<TARGET_FILE:lookout-world>"
                             LOOKOUT_RECORD="$<TARGET_FILE:lookout-record>"
                             LOOKOUT_PLAY="$<TARGET_FILE:lookout-play>"
                             LOOKOUT_DASHBOARD="$<TARGET_FILE:lookout_dashboard>")
  add_dependencies(record_whole_search_test lookout_container lookout-world lookout-record
                   lookout-play lookout_dashboard)
endif()

# The recording read by @mcap/core and decoded by @foxglove/rosmsg2-serialization (npm packages
# installed into the build folder, as the dashboard's browser test does).
lookout_dds_test_environment(mcap_node_env)
add_test(NAME record_mcap_node_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mcap_node_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/node $<TARGET_FILE:record_play_test>)
set_tests_properties(record_mcap_node_test PROPERTIES ENVIRONMENT "${mcap_node_env}" TIMEOUT 600
                     SKIP_RETURN_CODE 77 LABELS integration)

# lookout play of a recorded search drives the dashboard (its /api/state shows what was played).
if(TARGET lookout_dashboard)
  lookout_add_gtest(record_play_dashboard_test SOURCES play_dashboard_test.cpp
                    LIBS lookout_mcap lookout_bag_dds lookout_runtime lookout_idl
                         nlohmann_json::nlohmann_json TIMEOUT 200 LABELS integration)
  target_compile_definitions(record_play_dashboard_test PRIVATE
                             LOOKOUT_DASHBOARD="$<TARGET_FILE:lookout_dashboard>"
                             LOOKOUT_PLAY="$<TARGET_FILE:lookout-play>")
  add_dependencies(record_play_dashboard_test lookout_dashboard lookout-play)
endif()

# What recording costs per message (docs/BENCHMARKS.md, "Recording"); built into tests/bench so
# launch_scripts/bench.sh runs it with the others.
if(LOOKOUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_recorder recorder_benchmark.cpp)
  target_link_libraries(bench_recorder PRIVATE lookout_mcap lookout_bag_dds lookout_runtime
                                               benchmark::benchmark)
  set_target_properties(bench_recorder PROPERTIES RUNTIME_OUTPUT_DIRECTORY
                                                  ${PROJECT_BINARY_DIR}/tests/bench)
endif()
