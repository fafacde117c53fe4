add_executable(lookout-topic topic_main.cpp)
target_link_libraries(lookout-topic PRIVATE lookout_runtime lookout_bag_dds)
