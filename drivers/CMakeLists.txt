# Robot drivers: the simulator (a pure world/rendering library, then its components).
add_subdirectory(sim)
# The camera driver's pure library (capture sources, calibration files; issue 24).
add_subdirectory(camera)
# The pan/tilt/zoom head's VISCA protocol, a pure library (issue 24).
add_subdirectory(ptz_visca)
# The Nav2 bridge: the base of a robot that ROS 2 Nav2 drives (issue 24).
add_subdirectory(nav2_bridge)
