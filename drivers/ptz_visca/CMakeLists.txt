# lookout_ptz_visca: the VISCA protocol of the pan/tilt/zoom head (commands, replies, the serial
# stream decoder, VISCA over IP framing, the head's units). Pure: C++ and std only, no I/O, no
# DDS, no runtime; the head driver component wraps it.
add_library(lookout_ptz_visca STATIC visca.cpp visca_ip.cpp head_options.cpp)
target_include_directories(lookout_ptz_visca PUBLIC ${PROJECT_SOURCE_DIR})
