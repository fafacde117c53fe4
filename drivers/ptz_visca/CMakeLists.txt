# lookout_ptz_visca: the VISCA protocol of the pan/tilt/zoom head (commands, replies, the serial
# stream decoder, VISCA over IP framing, the head's units). Pure: C++ and std only, no I/O, no
# DDS, no runtime; the head driver component wraps it.
add_library(lookout_ptz_visca STATIC visca.cpp visca_ip.cpp head_options.cpp)
target_include_directories(lookout_ptz_visca PUBLIC ${PROJECT_SOURCE_DIR})

# The head driver component (ViscaHead) and its transports (termios serial, VISCA over IP on
# UDP): the I/O and the runtime live here, apart from the pure library above. Linked whole into
# lookout_container.
add_library(lookout_ptz_visca_transport STATIC components/transport.cpp)
target_link_libraries(lookout_ptz_visca_transport PUBLIC lookout_ptz_visca)
lookout_add_component_library(lookout_ptz_visca_components
  SOURCES components/visca_head.cpp
  LIBS lookout_ptz_visca_transport)
