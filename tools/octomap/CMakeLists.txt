# lookout-octomap: the 3D OctoMap of a world (simulated depth sweeps) and the planners' true
# coverage on it (issue 7). Needs the simulator (lookout_sim_octomap) and the OctoMap planner.
if(TARGET lookout_sim_octomap AND TARGET lookout_planning_octomap AND TARGET lookout_sim_planning)
  # True coverage of a plan in a world, shared by the tool, the tests and the benchmark.
  add_library(lookout_plan_coverage STATIC coverage.cpp)
  target_link_libraries(lookout_plan_coverage PUBLIC lookout_sim_octomap lookout_sim_planning
                                                     lookout_planning_octomap lookout_tool_problem)
  add_executable(lookout-octomap octomap_main.cpp)
  target_link_libraries(lookout-octomap PRIVATE lookout_plan_coverage)
else()
  message(STATUS "lookout-octomap: simulator or OctoMap planner not in the build, skipped")
endif()
