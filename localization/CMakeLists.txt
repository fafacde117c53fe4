# lookout_localization: pose refinement by scan matching against the map (pure: Eigen, OpenCV's
# distance transform, the planning library's occupancy grid; no DDS, no runtime).
find_package(OpenCV REQUIRED COMPONENTS core imgproc)
add_library(lookout_localization STATIC scan_matcher.cpp)
target_include_directories(lookout_localization PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lookout_localization SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lookout_localization PUBLIC lookout_planning PRIVATE ${OpenCV_LIBS})
