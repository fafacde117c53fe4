# lookout_camera_driver: the camera driver's pure part (issue 24): the ROS camera_calibration file,
# the zoom calibration table, capture sources and the frame grabber over OpenCV's VideoCapture.
# No DDS, no runtime; the camera component wraps it.
find_package(OpenCV REQUIRED COMPONENTS core imgproc videoio)
add_library(lookout_camera_driver STATIC calibration.cpp capture_source.cpp)
target_include_directories(lookout_camera_driver PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(lookout_camera_driver SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
target_link_libraries(lookout_camera_driver PUBLIC lookout_common ${OpenCV_LIBS})

# The camera driver component (CameraDriver): image_raw, camera_info and frame_info from a
# capture source, linked whole into lookout_container.
lookout_add_component_library(lookout_camera_components
  SOURCES components/camera_driver.cpp
  LIBS lookout_camera_driver)
