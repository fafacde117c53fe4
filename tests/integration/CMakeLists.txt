# Integration tests: processes talking over loopback DDS, each test binary on its own domain.
add_executable(lookout_test_raw_image_publisher raw_image_publisher_main.cpp)
target_link_libraries(lookout_test_raw_image_publisher PRIVATE lookout_idl)

set(tools_defs LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>"
               LOOKOUT_TOPIC_TOOL="$<TARGET_FILE:lookout-topic>"
               LOOKOUT_RAW_PUBLISHER="$<TARGET_FILE:lookout_test_raw_image_publisher>")

lookout_add_gtest(integration_dds_test SOURCES dds_test.cpp LIBS lookout_runtime TIMEOUT 400
                  LABELS integration)
target_compile_definitions(integration_dds_test PRIVATE ${tools_defs})
add_dependencies(integration_dds_test lookout_container lookout-topic
                 lookout_test_raw_image_publisher)

# Per-topic sample size limits: a raw publisher in another process sends oversized images.
lookout_add_gtest(integration_sample_limits_test SOURCES sample_limits_test.cpp LIBS lookout_runtime
                  TIMEOUT 200 LABELS integration)
target_compile_definitions(integration_sample_limits_test PRIVATE ${tools_defs})
add_dependencies(integration_sample_limits_test lookout_test_raw_image_publisher)

# QoS request/offer rules across processes: a raw best-effort publisher, a reliable subscription.
lookout_add_gtest(integration_incompatible_qos_test SOURCES incompatible_qos_test.cpp
                  LIBS lookout_runtime TIMEOUT 200 LABELS integration)
target_compile_definitions(integration_incompatible_qos_test PRIVATE ${tools_defs})
add_dependencies(integration_incompatible_qos_test lookout_test_raw_image_publisher)

# At a stock kernel's socket buffer limits, which it sets for the whole machine: run it alone.
lookout_add_gtest(integration_stock_kernel_test SOURCES stock_kernel_test.cpp TIMEOUT 300
                  LABELS integration)
target_compile_definitions(integration_stock_kernel_test PRIVATE ${tools_defs})
add_dependencies(integration_stock_kernel_test lookout_container lookout-topic)
set_tests_properties(integration_stock_kernel_test PROPERTIES RUN_SERIAL TRUE)

lookout_add_gtest(integration_bad_launch_test SOURCES bad_launch_test.cpp LIBS lookout_runtime
                  TIMEOUT 200 LABELS integration)
target_compile_definitions(integration_bad_launch_test PRIVATE ${tools_defs})
add_dependencies(integration_bad_launch_test lookout_container)

# The whole search, end to end (slow: vision trains its objects at start).
if(TARGET lookout_search_components)
  lookout_add_gtest(integration_search_test SOURCES search_test.cpp LIBS lookout_runtime
                    nlohmann_json::nlohmann_json TIMEOUT 1500 LABELS "integration;slow")
  target_compile_definitions(integration_search_test PRIVATE ${tools_defs}
                             LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
                             LOOKOUT_OCTOMAP_TOOL="$<TARGET_FILE:lookout-octomap>"
                             LOOKOUT_SEARCH_TOOL="$<TARGET_FILE:lookout-search>"
                             LOOKOUT_OBJECTS_TOOL="$<TARGET_FILE:lookout-objects>")
  if(LOOKOUT_SANITIZE)
    target_compile_definitions(integration_search_test PRIVATE LOOKOUT_SANITIZED)
  endif()
  add_dependencies(integration_search_test lookout_container lookout-octomap lookout-search
                   lookout-objects)
  # The longest test (several minutes of searches): start it first so the others run beside it.
  set_tests_properties(integration_search_test PROPERTIES COST 100000)

  # Soak: 20 searches in one container, asked for with `lookout search`; RSS flat within 10%.
  lookout_add_gtest(integration_soak_test SOURCES soak_test.cpp TIMEOUT 3600
                    LABELS "integration;slow")
  target_compile_definitions(integration_soak_test PRIVATE ${tools_defs}
                             LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
                             LOOKOUT_SEARCH_TOOL="$<TARGET_FILE:lookout-search>"
                             LOOKOUT_OBJECTS_TOOL="$<TARGET_FILE:lookout-objects>")
  add_dependencies(integration_soak_test lookout_container lookout-search lookout-objects)
endif()

# A whole search on a small generated world with its absent object (issue 23): it ends, and never
# reports what the world does not hold. About 6 s.
if(TARGET lookout_search_components AND TARGET lookout-world)
  lookout_add_gtest(integration_generated_world_test SOURCES generated_world_test.cpp
                    LIBS lookout_runtime nlohmann_json::nlohmann_json TIMEOUT 300
                    LABELS integration)
  target_compile_definitions(integration_generated_world_test PRIVATE ${tools_defs}
                             LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
                             LOOKOUT_WORLD_TOOL="$<TARGET_FILE:lookout-world>")
  add_dependencies(integration_generated_world_test lookout_container lookout-world)
endif()

# launch_scripts/robot.launch.yaml: its files and parameters check (--check), and a search on it
# with the real drivers against emulators: the VISCA emulator over UDP, the camera on an
# opencv-doc video, a Nav2 that always arrives (fake_nav2.hpp). About a minute.
if(TARGET lookout_search_components AND TARGET lookout_camera_components
   AND TARGET lookout_ptz_visca_components AND TARGET lookout_nav2_bridge_components)
  lookout_add_cli_test(robot_launch_check
                       COMMAND lookout_container ${PROJECT_SOURCE_DIR}/launch_scripts/robot.launch.yaml
                               --check
                       LABELS integration OUTPUT "launch file is valid: 6 component")
  if(TARGET lookout-world AND TARGET lookout-search)  # visca_emulator: tests/ptz_visca, later
    lookout_add_gtest(integration_robot_launch_test SOURCES robot_launch_test.cpp
                      LIBS lookout_runtime nlohmann_json::nlohmann_json TIMEOUT 600
                      LABELS integration)
    target_compile_definitions(integration_robot_launch_test PRIVATE ${tools_defs}
                               LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}"
                               LOOKOUT_WORLD_TOOL="$<TARGET_FILE:lookout-world>"
                               LOOKOUT_SEARCH_TOOL="$<TARGET_FILE:lookout-search>"
                               VISCA_EMULATOR="$<TARGET_FILE:visca_emulator>")
    add_dependencies(integration_robot_launch_test lookout_container lookout-world lookout-search
                     visca_emulator)
  endif()
endif()
