# MCAP recording and replay: the file format (pure C++) and `lookout record` / `lookout play`.
add_library(lookout_mcap STATIC mcap.cpp)
target_include_directories(lookout_mcap PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout_mcap PUBLIC spdlog::spdlog)

add_library(lookout_bag_dds STATIC bag_dds.cpp)
target_link_libraries(lookout_bag_dds PUBLIC lookout_runtime PRIVATE yaml-cpp)

# A recorded frame read back (lookout detect and recognize --mcap).
add_library(lookout_bag_image STATIC bag_image.cpp)
target_link_libraries(lookout_bag_image PUBLIC lookout_runtime PRIVATE lookout_mcap lookout_bag_dds)

add_executable(lookout-record record_main.cpp)
target_link_libraries(lookout-record PRIVATE lookout_mcap lookout_bag_dds lookout_runtime)
add_executable(lookout-play play_main.cpp)
target_link_libraries(lookout-play PRIVATE lookout_mcap lookout_bag_dds lookout_runtime)

# The Recorder component: lookout record inside the container (messages of its process come
# zero-copy). lookout_add_component_library links it into lookout_container.
lookout_add_component_library(lookout_record_components SOURCES recorder_component.cpp
                              LIBS lookout_mcap lookout_bag_dds)
