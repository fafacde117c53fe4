# Benchmarks. Run them with launch_scripts/bench.sh; record figures in docs/BENCHMARKS.md.
if(LOOKOUT_BUILD_BENCHMARKS)
  add_executable(bench_transport bench_transport_main.cpp)
  target_link_libraries(bench_transport PRIVATE lookout_runtime)
  # A smoke run so the benchmark cannot rot; its figures are not checked (tests never time).
  lookout_dds_test_environment(env)
  add_test(NAME bench_transport_smoke COMMAND bench_transport --count 20)
  set_tests_properties(bench_transport_smoke PROPERTIES ENVIRONMENT "${env}" TIMEOUT 300
                                                        LABELS "bench;slow")
endif()
add_subdirectory(building)  # the search on generated buildings; its smoke test always builds
add_subdirectory(fleet)  # the fleet benchmark's vision oracle and its container (issue 27)
