# lookout-graph (`lookout graph --map`): a navigation graph file from a saved map (issue 24).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
add_executable(lookout-graph graph_main.cpp)
target_link_libraries(lookout-graph PRIVATE lookout_search_components lookout_planning_graph_file
                                            lookout_planning ${OpenCV_LIBS})
install(TARGETS lookout-graph RUNTIME DESTINATION bin)
