# Unit tests of the components' own code (the components run whole in tests/integration).
if(TARGET lookout_search_components)
  lookout_add_gtest(components_conversions_test SOURCES conversions_test.cpp
                    LIBS lookout_search_components)
endif()
