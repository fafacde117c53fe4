# Robot drivers: the simulator (a pure world/rendering library, then its components).
add_subdirectory(sim)
# The pan/tilt/zoom head's VISCA protocol, a pure library (issue 24).
add_subdirectory(ptz_visca)
