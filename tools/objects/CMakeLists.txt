# lookout-objects (`lookout objects`): a world's objects as an objects file.
add_executable(lookout-objects objects_main.cpp)
target_link_libraries(lookout-objects PRIVATE lookout_sim_world lookout_vision)
install(TARGETS lookout-objects RUNTIME DESTINATION bin)
