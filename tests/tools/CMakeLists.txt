# Command-line tools, run as a user runs them.
if(TARGET lookout-detect AND TARGET lookout-train)
  add_test(NAME tools_vision_detect_recognize
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/vision_tools_test.sh ${PROJECT_BINARY_DIR}/tools
                   ${CMAKE_CURRENT_BINARY_DIR}/vision_tools)
  set_tests_properties(tools_vision_detect_recognize PROPERTIES TIMEOUT 300)
endif()
# lookout detect / recognize on frames of an MCAP recording (--mcap --topic --index, issue 26).
if(TARGET lookout-detect AND TARGET lookout-train AND TARGET lookout_bag_dds)
  lookout_add_gtest(tools_vision_mcap_test SOURCES vision_mcap_test.cpp
                    LIBS lookout_mcap lookout_bag_dds lookout_runtime lookout_idl lookout_vision
                         nlohmann_json::nlohmann_json)
  target_compile_definitions(tools_vision_mcap_test PRIVATE
                             LOOKOUT_TOOLS_DIR="${PROJECT_BINARY_DIR}/tools")
  add_dependencies(tools_vision_mcap_test lookout-detect lookout-recognize lookout-train)
endif()

# `lookout world generate` (issue 23): bad arguments exit 2, good ones write the world and its
# objects file, deterministically (the generator library's own tests are in tests/sim).
if(TARGET lookout-world)
  add_test(NAME tools_world_generate
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/world_generate_test.sh ${PROJECT_BINARY_DIR}/tools
                   ${CMAKE_CURRENT_BINARY_DIR}/world_generate)
  set_tests_properties(tools_world_generate PROPERTIES TIMEOUT 120)
endif()

# `lookout plan` and `lookout octomap` from a map_server map, an objects file and an OctoMap
# file (what a robot has) instead of the world's geometry and objects.
if(TARGET lookout-plan AND TARGET lookout-octomap AND TARGET lookout-objects)
  add_test(NAME tools_plan_from_map
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/plan_from_map_test.sh ${PROJECT_BINARY_DIR}/tools
                   ${CMAKE_CURRENT_BINARY_DIR}/plan_from_map
                   ${PROJECT_SOURCE_DIR}/launch_scripts/worlds ${Python3_EXECUTABLE})
  set_tests_properties(tools_plan_from_map PROPERTIES TIMEOUT 300)
endif()

# lookout record and lookout play (issue 26): tests/tools/record.
add_subdirectory(record)
# lookout bridge, the Foxglove WebSocket (issue 26): tests/tools/bridge.
add_subdirectory(bridge)

# `lookout world map`, `lookout graph --map` and `lookout plan --map --graph --objects-file`
# without a world (issue 24).
if(TARGET lookout-graph AND TARGET lookout-plan AND TARGET lookout-world AND TARGET lookout-objects
   AND TARGET lookout-octomap)
  add_test(NAME tools_graph_from_map
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/graph_from_map_test.sh ${PROJECT_BINARY_DIR}/tools
                   ${CMAKE_CURRENT_BINARY_DIR}/graph_from_map
                   ${PROJECT_SOURCE_DIR}/launch_scripts/worlds ${Python3_EXECUTABLE})
  set_tests_properties(tools_graph_from_map PROPERTIES TIMEOUT 300)
endif()
