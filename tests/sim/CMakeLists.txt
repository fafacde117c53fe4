# Generated worlds (issue 23): drivers/sim/world_generator.hpp (the simulator's components and
# world library are tested in tests/drivers; `lookout world generate` in tests/tools).
if(NOT TARGET lookout_sim_generator)
  return()
endif()
lookout_add_gtest(sim_world_generator_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/world_generator_test.cpp
                  LIBS lookout_sim_generator lookout_vision)
target_compile_definitions(sim_world_generator_test
                           PRIVATE LOOKOUT_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/world_generator")

# The same worlds as the planner sees them (its line map, occupancy grid and rooms).
if(TARGET lookout_sim_planning)
  lookout_add_gtest(sim_world_generator_planning_test
                    SOURCES ${CMAKE_CURRENT_LIST_DIR}/world_generator_planning_test.cpp
                    LIBS lookout_sim_generator lookout_sim_planning)
  target_compile_definitions(sim_world_generator_planning_test
                             PRIVATE LOOKOUT_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/world_generator")
endif()

# A navigation graph built from the laser map alone (planning/graph_from_map.hpp, issue 24): its
# rooms against the world's, on the shipped worlds and development seeds 0-5.
if(TARGET lookout_sim_planning)
  lookout_add_gtest(sim_graph_from_map_worlds_test
                    SOURCES ${CMAKE_CURRENT_LIST_DIR}/graph_from_map_worlds_test.cpp
                    LIBS lookout_sim_generator lookout_sim_planning)
  target_compile_definitions(sim_graph_from_map_worlds_test
                             PRIVATE LOOKOUT_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/world_generator"
                                     LOOKOUT_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endif()

# Generated buildings and the simulator's spatial indexes (issue 25): same answers as testing
# every surface.
if(TARGET lookout_sim_octomap)
  lookout_add_gtest(sim_building_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/building_test.cpp
                    LIBS lookout_sim_generator lookout_sim_octomap)
  target_compile_definitions(sim_building_test
                             PRIVATE LOOKOUT_TEST_WORK_DIR="${CMAKE_CURRENT_BINARY_DIR}/building")
endif()

# Node reservation between robots in one world (issue 27): the rule, and two simulators in one
# process.
if(TARGET lookout_sim_components)
  lookout_add_gtest(sim_reservation_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/reservation_test.cpp
                    LIBS "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_sim_components>")
  target_compile_definitions(sim_reservation_test PRIVATE LOOKOUT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
