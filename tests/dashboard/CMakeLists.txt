# The dashboard: its JSON and tokens (unit tests), and the page in a real browser (integration).
if(NOT TARGET lookout_dashboard)
  return()
endif()
lookout_add_gtest(dashboard_state_test SOURCES state_test.cpp LIBS lookout_dashboard_core)
lookout_add_gtest(dashboard_auth_test SOURCES auth_test.cpp LIBS lookout_dashboard_core
                  lookout_runtime)

# The page in headless Chromium over a real search (slow: vision trains its objects at start).
lookout_dds_test_environment(browser_env)
add_test(NAME dashboard_browser_test
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.sh ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/browser $<TARGET_FILE:lookout_dashboard>
                 $<TARGET_FILE:lookout_container>)
set_tests_properties(dashboard_browser_test PROPERTIES ENVIRONMENT "${browser_env}" TIMEOUT 900
                     SKIP_RETURN_CODE 77 LABELS "integration;slow")
