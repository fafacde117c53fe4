# Tests of lookout_vision, on real photographs from Debian's opencv-doc package.
lookout_add_gtest(vision_options_test SOURCES options_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_rfch_test SOURCES rfch_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_zoom_test SOURCES zoom_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_zoom_windows_test SOURCES zoom_windows_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_localization_test SOURCES localization_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_distance_test SOURCES distance_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_recognition_test SOURCES recognition_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_object_database_test SOURCES object_database_test.cpp LIBS lookout_vision)
lookout_add_gtest(vision_visual_search_test SOURCES visual_search_test.cpp LIBS lookout_vision)

if(LOOKOUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_vision vision_benchmark.cpp)
  target_link_libraries(bench_vision PRIVATE lookout_vision benchmark::benchmark)
endif()

# The paper's vision evaluation (4.1, 4.2) on the simulator's eval worlds, when it is built.
if(TARGET lookout_sim_world)
  add_executable(vision_eval vision_eval.cpp)
  target_link_libraries(vision_eval PRIVATE lookout_vision lookout_sim_world)
endif()
