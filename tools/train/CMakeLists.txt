# lookout-train (`lookout train`): adds one object to a vision object database.
add_executable(lookout-train train_main.cpp)
target_link_libraries(lookout-train PRIVATE lookout_vision)
install(TARGETS lookout-train RUNTIME DESTINATION bin)
