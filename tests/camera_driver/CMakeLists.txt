# Tests of the camera driver's pure library (drivers/camera): calibration files, the zoom table,
# capture sources and the frame grabber on opencv-doc's videos.
lookout_add_gtests(camera_driver LIBS lookout_camera_driver)
