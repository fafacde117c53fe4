# lookout-render: one simulated camera frame to a PNG.
add_executable(lookout-render render_main.cpp)
target_link_libraries(lookout-render PRIVATE lookout_sim_world)
install(TARGETS lookout-render RUNTIME DESTINATION bin)
