# lookout_common: the YAML reading layer the project's own files share (no DDS, no runtime).
add_library(lookout_common STATIC yaml_reader.cpp)
target_include_directories(lookout_common PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout_common PUBLIC yaml-cpp)
