# lookout-world (`lookout world generate`): generated worlds with their objects files (issue 23).
add_executable(lookout-world world_main.cpp)
target_link_libraries(lookout-world PRIVATE lookout_sim_generator)
install(TARGETS lookout-world RUNTIME DESTINATION bin)
