# The dashboard: its JSON and tokens (unit tests), and the page in a real browser (integration).
if(NOT TARGET lookout_dashboard)
  return()
endif()
lookout_add_gtest(dashboard_state_test SOURCES state_test.cpp LIBS lookout_dashboard_core)
lookout_add_gtest(dashboard_auth_test SOURCES auth_test.cpp LIBS lookout_dashboard_core
                  lookout_runtime)
# The dashboard process over loopback DDS, fed by the test (no search, no browser).
lookout_add_gtest(dashboard_dds_test SOURCES dds_test.cpp LIBS lookout_runtime
                  nlohmann_json::nlohmann_json TIMEOUT 200 LABELS integration)
target_compile_definitions(dashboard_dds_test PRIVATE
                           LOOKOUT_DASHBOARD="$<TARGET_FILE:lookout_dashboard>")
add_dependencies(dashboard_dds_test lookout_dashboard)

# The page in headless Chromium over a real search (slow: vision trains its objects at start).
lookout_dds_test_environment(browser_env)
add_test(NAME dashboard_browser_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/browser $<TARGET_FILE:lookout_dashboard>
                 $<TARGET_FILE:lookout_container>)
set_tests_properties(dashboard_browser_test PROPERTIES ENVIRONMENT "${browser_env}" TIMEOUT 900
                     SKIP_RETURN_CODE 77 LABELS "integration;slow")
