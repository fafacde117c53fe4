# Tests of the camera driver's pure library (drivers/camera): calibration files, the zoom table,
# capture sources and the frame grabber on opencv-doc's videos.
lookout_add_gtests(camera_driver LIBS lookout_camera_driver
                   EXCEPT camera_component_test.cpp camera_dds_test.cpp)
# The CameraDriver component: in one process (errors at start, a file's end and loop), and in
# lookout_container seen over loopback DDS (image, camera info and frame info of each frame).
if(TARGET lookout_camera_components)
  lookout_add_gtest(camera_driver_component_test SOURCES camera_component_test.cpp
                    LIBS lookout_camera_components)
  lookout_add_gtest(camera_driver_dds_test SOURCES camera_dds_test.cpp
                    LIBS lookout_runtime lookout_camera_driver LABELS integration)
  target_compile_definitions(camera_driver_dds_test
                             PRIVATE LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>")
  add_dependencies(camera_driver_dds_test lookout_container)
endif()
