# Tests of lookout_vision, on real photographs from Debian's opencv-doc package.
lookout_add_gtests(vision LIBS lookout_vision)

if(LOOKOUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_vision vision_benchmark_main.cpp)
  target_link_libraries(bench_vision PRIVATE lookout_vision benchmark::benchmark)
endif()

# `lookout eval vision` (tools/eval/) on a tiny subset, so that the entry point cannot rot: one
# object, two distances, one image, every output (tables, PNG plots, JSON).
if(TARGET lookout-eval AND TARGET lookout)
  lookout_add_cli_test(vision_eval_smoke_test
                       COMMAND lookout eval vision --world eval_wall --objects cup --nodes 2,4
                               --images 1 --png ${CMAKE_CURRENT_BINARY_DIR}/eval_smoke
                               --json ${CMAKE_CURRENT_BINARY_DIR}/eval_smoke/vision.json
                       TIMEOUT 120 OUTPUT "\\| 2\\.0 \\| 1 \\| .*\\| cup \\| [0-9]+% / .*\\] done")
  lookout_add_cli_test(vision_eval_bad_node_test COMMAND lookout eval vision --nodes 9
                       OUTPUT "--nodes: '9' is not a whole number in \\[1, 8\\]" FAILS)
  lookout_add_cli_test(vision_eval_seed_test
                       COMMAND lookout eval vision --world eval_wall --objects cup --nodes 2
                               --images 1 --quick --seed 3
                       TIMEOUT 120 OUTPUT "\\| 1\\.0 \\| 1 \\| .*\\] done")
  # Both worlds (the default): Figures 7 to 10 over both backgrounds, two images per distance.
  lookout_add_cli_test(vision_eval_both_backgrounds_test
                       COMMAND lookout eval vision --objects cup --nodes 2 --images 1 --quick
                               --png ${CMAKE_CURRENT_BINARY_DIR}/eval_both
                       TIMEOUT 120 OUTPUT "## Both backgrounds.*\\| 1\\.0 \\| 2 \\| .*\\| distance m \\| RFCH n .*\\| 1\\.0 \\| [0-2] \\| .*\\] done")
  lookout_add_cli_test(vision_eval_bad_seed_test COMMAND lookout eval vision --seed -1
                       OUTPUT "--seed: '-1' is not a whole number in \\[0, 1000000\\]" FAILS)
endif()

# lookout-train end to end: a database entry from box.png, then a clear failure on a bad image.
if(TARGET lookout-train)
  set(_data /usr/share/doc/opencv-doc/examples/data)
  lookout_add_cli_test(vision_train_tool_test
                       COMMAND lookout-train --name box --image ${_data}/box.png --width 0.2
                               --height 0.1376 --background ${_data}/building.jpg
                               --db ${CMAKE_CURRENT_BINARY_DIR}/train_tool_db
                       OUTPUT "box: 320x220 px region.*database .*: 1 objects")
  # lookout-train adds to a database it finds: each run starts from none (not one left by an
  # earlier run, maybe of an older format).
  add_test(NAME vision_train_tool_fresh_db
           COMMAND ${CMAKE_COMMAND} -E rm -rf ${CMAKE_CURRENT_BINARY_DIR}/train_tool_db)
  set_tests_properties(vision_train_tool_fresh_db PROPERTIES FIXTURES_SETUP vision_train_tool_db)
  set_tests_properties(vision_train_tool_test PROPERTIES FIXTURES_REQUIRED vision_train_tool_db)
  lookout_add_cli_test(vision_train_tool_bad_image_test
                       COMMAND lookout-train --name box --image ${_data}/no_such_photo.png
                               --width 0.2 --height 0.1
                               --db ${CMAKE_CURRENT_BINARY_DIR}/train_tool_bad_db
                       OUTPUT "lookout train: cannot read image.*no_such_photo.png" FAILS)
endif()
