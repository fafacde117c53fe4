# lookout-plan: the planner's command-line front end (issue 3). Needs the simulator's world loader
# (drivers/sim, target lookout_sim_planning) for --world and OpenCV for --png.
if(TARGET lookout_sim_planning)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  add_executable(lookout-plan plan_main.cpp)
  target_link_libraries(lookout-plan PRIVATE lookout_tool_problem lookout_sim_planning lookout_planning
                                             ${OpenCV_LIBS})
  if(TARGET lookout_planning_octomap AND TARGET lookout_sim_octomap)
    target_link_libraries(lookout-plan PRIVATE lookout_planning_octomap lookout_sim_octomap)
    target_compile_definitions(lookout-plan PRIVATE LOOKOUT_HAVE_OCTOMAP=1)
  endif()
  if(TARGET lookout_planning_ilp)
    target_link_libraries(lookout-plan PRIVATE lookout_planning_ilp)
  endif()
else()
  message(STATUS "lookout-plan: drivers/sim (lookout_sim_planning) not in the build, skipped")
endif()
