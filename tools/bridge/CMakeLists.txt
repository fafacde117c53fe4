# lookout bridge: the Foxglove WebSocket protocol over DDS (issue 26). The protocol's framing and
# JSON are a library of their own (no sockets, no DDS) for the unit tests; the process takes the
# dashboard's listen address and token rule, and its civetweb, from lookout_dashboard_core.
add_library(lookout_foxglove_ws STATIC foxglove_ws.cpp)
target_include_directories(lookout_foxglove_ws PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(lookout_foxglove_ws PRIVATE nlohmann_json::nlohmann_json)

add_executable(lookout-bridge bridge_main.cpp)
target_link_libraries(lookout-bridge PRIVATE lookout_foxglove_ws lookout_bag_dds lookout_runtime
                      lookout_dashboard_core)
