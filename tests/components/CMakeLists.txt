# Unit tests of the components' own code (the components run whole in tests/integration): every
# *_test.cpp here.
lookout_add_gtests(components LIBS lookout_search_components)
