# bench_building: the real search path (simulator, planner with the OctoMap planner, search
# manager, a vision stand-in that answers at once) on generated buildings (issue 25, part 3).
add_executable(bench_building bench_building_main.cpp instant_vision.cpp)
target_link_libraries(bench_building PRIVATE
  lookout_runtime lookout_sim_generator lookout_sim_octomap lookout_sim_planning
  lookout_planning_octomap lookout_tool_problem nlohmann_json::nlohmann_json
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_sim_components>"
  "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_search_components>")
target_include_directories(bench_building PRIVATE ${PROJECT_SOURCE_DIR})
# lookout_tool_problem links the search components plainly; CMake refuses one library linked both
# plainly and whole, so here it is whole everywhere (the components must register themselves).
set_property(TARGET bench_building PROPERTY LINK_LIBRARY_OVERRIDE_lookout_search_components
                                            WHOLE_ARCHIVE)
# A smoke run so the harness cannot rot: three rooms, the search must end done.
lookout_dds_test_environment(env)
add_test(NAME bench_building_smoke COMMAND bench_building --rooms 3 --objects 2
                                           --dir ${CMAKE_CURRENT_BINARY_DIR}/smoke)
set_tests_properties(bench_building_smoke PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300
                                                     LABELS "bench")
