# The Nav2 bridge component in lookout_container against a fake Nav2 over loopback DDS.
if(TARGET lookout_nav2_bridge_components)
  lookout_add_gtest(nav2_bridge_dds_test SOURCES nav2_bridge_dds_test.cpp LIBS lookout_runtime
                    LABELS integration)
  target_compile_definitions(nav2_bridge_dds_test
                             PRIVATE LOOKOUT_CONTAINER="$<TARGET_FILE:lookout_container>")
  add_dependencies(nav2_bridge_dds_test lookout_container)
endif()
