# Several robots, one search (issue 27): the coordinator's decisions, its launch file, and fleets
# of robots in containers of their own over loopback DDS.
lookout_add_gtests(fleet LIBS lookout_fleet_components EXCEPT fleet_search_test.cpp launch_test.cpp)
lookout_add_gtest(fleet_launch_test SOURCES launch_test.cpp LIBS lookout_runtime)
target_compile_definitions(fleet_launch_test PRIVATE LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")

# Slow, as the other whole searches: two robots' vision trains its objects at start and each
# search runs minutes of simulated views (under the sanitizers longer than its 170 s wait).
if(TARGET lookout-world AND TARGET lookout-search)
  lookout_add_gtest(fleet_search_test SOURCES fleet_search_test.cpp LIBS lookout_runtime
                    TIMEOUT 600 LABELS "integration;slow")
  target_compile_definitions(fleet_search_test PRIVATE
                             LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>"
                             LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
                             LOOKOUT_WORLD_TOOL="$<TARGET_FILE:lookout-world>"
                             LOOKOUT_SEARCH_TOOL="$<TARGET_FILE:lookout-search>")
  add_dependencies(fleet_search_test lookout_container lookout-world lookout-search)
endif()
