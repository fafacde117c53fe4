# lookout-search: asks a running system for a search over DDS and follows it to the end.
add_executable(lookout-search search_main.cpp)
target_link_libraries(lookout-search PRIVATE lookout_runtime lookout_idl)
