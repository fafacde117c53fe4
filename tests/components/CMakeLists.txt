# Unit tests of the components' own code (the components run whole in tests/integration): every
# *_test.cpp here.
lookout_add_gtests(components LIBS lookout_search_components)

# Per done view: the whole plan (before issue 25) against a change (bench_plan_changes).
if(LOOKOUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_plan_changes bench_plan_changes.cpp)
  target_link_libraries(bench_plan_changes PRIVATE lookout_idl benchmark::benchmark)
endif()
