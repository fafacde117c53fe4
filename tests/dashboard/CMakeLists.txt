# The dashboard: its JSON and tokens (unit tests), and the page in a real browser (integration).
if(NOT TARGET lookout_dashboard)
  return()
endif()
lookout_add_gtest(dashboard_state_test SOURCES state_test.cpp LIBS lookout_dashboard_core)
lookout_add_gtest(dashboard_auth_test SOURCES auth_test.cpp LIBS lookout_dashboard_core
                  lookout_runtime)

