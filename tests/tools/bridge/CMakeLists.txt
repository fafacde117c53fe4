# lookout bridge (issue 26): the Foxglove WebSocket protocol's framing and JSON (unit test), and
# the bridge as Foxglove meets it: @foxglove/ws-protocol's client over a played recording.
if(NOT TARGET lookout-bridge)
  return()
endif()
lookout_add_gtest(bridge_foxglove_ws_test SOURCES foxglove_ws_test.cpp
                  LIBS lookout_foxglove_ws nlohmann_json::nlohmann_json)

# The bridge as a process with WebSocket clients of the test's own: a client that never reads
# holds up nobody, a topic whose publishers are gone is unadvertised.
lookout_add_gtest(bridge_clients_test SOURCES bridge_clients_test.cpp
                  LIBS lookout_runtime lookout_idl nlohmann_json::nlohmann_json TIMEOUT 200
                  LABELS integration)
target_compile_definitions(bridge_clients_test PRIVATE
                           LOOKOUT_BRIDGE="$<TARGET_FILE:lookout-bridge>")
add_dependencies(bridge_clients_test lookout-bridge)

# @foxglove/ws-protocol's client against the bridge while lookout play publishes a recording
# (npm packages installed into the build folder, as the dashboard's browser test does).
lookout_dds_test_environment(bridge_node_env)
add_test(NAME bridge_node_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/bridge_node_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/node $<TARGET_FILE:lookout-bridge>
                 $<TARGET_FILE:lookout-play> $<TARGET_FILE:record_play_test>)
set_tests_properties(bridge_node_test PROPERTIES ENVIRONMENT "${bridge_node_env}" TIMEOUT 300
                     SKIP_RETURN_CODE 77 LABELS integration)
