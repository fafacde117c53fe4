# Tests of lookout_vision, on real photographs from Debian's opencv-doc package.
lookout_add_gtest(vision_options_test SOURCES options_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_rfch_test SOURCES rfch_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_zoom_test SOURCES zoom_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_zoom_windows_test SOURCES zoom_windows_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_localization_test SOURCES localization_test.cpp LIBS lookout_vision)
