# The fleet benchmark's vision oracle (issue 27, tests/bench/fleet_makespan.sh --oracle): the
# search's robots with a vision that answers from the world's ground truth, so the benchmark
# measures coordination apart from recognition. It lives in a container of its own,
# lookout_bench_container, never in lookout_container (no product launch file can load it).
if(TARGET lookout_search_eval AND TARGET lookout_sim_components AND TARGET lookout_fleet_components)
  add_library(lookout_bench_oracle STATIC oracle_vision.cpp)
  target_link_libraries(lookout_bench_oracle PUBLIC lookout_runtime lookout_search_eval)
  target_include_directories(lookout_bench_oracle PUBLIC ${PROJECT_SOURCE_DIR})

  # The fleet's components (fleet.launch.yaml's) and the oracle, linked whole so they register
  # (the search components come whole with the fleet's).
  add_executable(lookout_bench_container ${PROJECT_SOURCE_DIR}/components/container_main.cpp)
  target_link_libraries(lookout_bench_container PRIVATE lookout_runtime
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_bench_oracle>"
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_sim_components>"
    "$<LINK_LIBRARY:WHOLE_ARCHIVE,lookout_fleet_components>")
  # lookout_tool_problem (under the oracle) links the search components plainly; CMake refuses
  # one library linked both plainly and whole (as bench_building).
  set_property(TARGET lookout_bench_container PROPERTY
               LINK_LIBRARY_OVERRIDE_lookout_search_components WHOLE_ARCHIVE)

  lookout_add_gtest(bench_oracle_vision_test SOURCES oracle_vision_test.cpp
                    LIBS lookout_bench_oracle)
  target_compile_definitions(bench_oracle_vision_test PRIVATE
                             LOOKOUT_SOURCE_DIR_PATH="${PROJECT_SOURCE_DIR}")
endif()
