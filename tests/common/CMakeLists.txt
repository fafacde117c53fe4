# Tests of lookout_common: the camera description (common/camera.hpp).
lookout_add_gtests(common LIBS lookout_common)
