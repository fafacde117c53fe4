# Command-line tools. `lookout VERB ...` runs the executable `lookout-VERB` beside it, so every
# tool is built into one folder.
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/tools)
add_executable(lookout lookout_main.cpp)
# The planning problem of lookout plan and lookout octomap: a world file, or a map_server map and
# an objects file (read with the planner component's and vision's readers).
if(TARGET lookout_sim_planning)
  add_library(lookout_tool_problem STATIC problem.cpp)
  target_link_libraries(lookout_tool_problem PUBLIC lookout_sim_planning lookout_planning
                                             lookout_planning_graph_file
                                             PRIVATE lookout_search_components lookout_vision)
endif()
foreach(tool topic record bridge plan train render octomap vision eval search objects world graph)
  add_subdirectory(${tool})
endforeach()
