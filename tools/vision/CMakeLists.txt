# lookout detect, lookout recognize: the vision library on one image (a file or a recorded frame).
add_library(lookout_vision_tool_common STATIC common.cpp)
target_link_libraries(lookout_vision_tool_common PUBLIC lookout_vision nlohmann_json::nlohmann_json
                                                  PRIVATE lookout_bag_image lookout_search_components)
add_executable(lookout-detect detect_main.cpp)
target_link_libraries(lookout-detect PRIVATE lookout_vision_tool_common nlohmann_json::nlohmann_json)
add_executable(lookout-recognize recognize_main.cpp)
target_link_libraries(lookout-recognize PRIVATE lookout_vision_tool_common
                                                nlohmann_json::nlohmann_json)
