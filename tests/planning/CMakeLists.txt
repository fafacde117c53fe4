# Unit tests of the planning library (behaviour, never wall time) and its benchmark.
lookout_add_gtests(planning LIBS lookout_planning
                   EXCEPT ilp_cover_test.cpp octomap_planner_test.cpp octomap_coverage_test.cpp
                          graph_file_test.cpp plan_repair_test.cpp)
lookout_add_gtest(planning_graph_file_test SOURCES graph_file_test.cpp
                  LIBS lookout_planning_graph_file)
if(TARGET lookout_planning_ilp)
  lookout_add_gtest(planning_ilp_cover_test SOURCES ilp_cover_test.cpp LIBS lookout_planning_ilp)
endif()

if(LOOKOUT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_executable(bench_planning ${PROJECT_SOURCE_DIR}/tests/bench/bench_planner.cpp)
  if(TARGET lookout_planning_ilp)
    target_link_libraries(bench_planning PRIVATE lookout_planning_ilp benchmark::benchmark)
  else()
    target_link_libraries(bench_planning PRIVATE lookout_planning benchmark::benchmark)
  endif()
  # A smoke run so the benchmark cannot rot; its figures are not checked (tests never time).
  add_test(NAME planning_bench_smoke COMMAND bench_planning --benchmark_filter=BM_PlanPaperRoom/2)
  set_tests_properties(planning_bench_smoke PROPERTIES LABELS "bench")
endif()

# The command-line tool on a shipped world: a plan with views and JSON, and clear errors.
if(TARGET lookout-plan)
  set(_world ${PROJECT_SOURCE_DIR}/launch_scripts/worlds/three_rooms.yaml)
  lookout_add_cli_test(planning_lookout_plan_cli
                       COMMAND lookout-plan --world ${_world}
                               --json ${CMAKE_CURRENT_BINARY_DIR}/plan.json
                               --png ${CMAKE_CURRENT_BINARY_DIR}/plan.png
                       OUTPUT "three_rooms \\(greedy\\): [1-9][0-9]* views at [1-9][0-9]* nodes")
  lookout_add_cli_test(planning_lookout_plan_cli_unknown_object
                       COMMAND lookout-plan --world ${_world} --objects sofa
                       OUTPUT "--objects: no object named 'sofa' in .*three_rooms.yaml" FAILS)
  lookout_add_cli_test(planning_lookout_plan_cli_missing_world
                       COMMAND lookout-plan --world /nonexistent.yaml
                       OUTPUT "/nonexistent.yaml.*cannot open the world file" FAILS)
  lookout_add_cli_test(planning_lookout_plan_cli_unknown_room
                       COMMAND lookout-plan --world ${_world} --rooms 1,3
                       OUTPUT "room 3 is not in the graph \\(rooms 0 to 2\\)" FAILS)
  # Three rooms shared out between two robots: each rule gives every robot a room.
  lookout_add_cli_test(planning_lookout_plan_cli_robots
                       COMMAND lookout-plan --world ${_world} --robots 2
                       OUTPUT "rooms to share: 3.*2 robots, greedy: makespan [0-9]+ s.*robot2: [0-9]+ s, rooms [0-9].*2 robots, auction: makespan [0-9]+ s.*robot2: [0-9]+ s, rooms [0-9]")
  lookout_add_cli_test(planning_lookout_plan_cli_bad_robots
                       COMMAND lookout-plan --world ${_world} --robots 0
                       OUTPUT "--robots" FAILS)
endif()

# The OctoMap 3D-aware planner (issue 7): pieces on hand-made maps, and true coverage on the
# shipped worlds (needs the simulator) as a regression of docs/EVALUATION.md.
if(TARGET lookout_planning_octomap)
  lookout_add_gtest(planning_octomap_planner_test SOURCES octomap_planner_test.cpp
                    LIBS lookout_planning_octomap)
  # A repair keeps what was searched (issue 25), for the grid and the OctoMap planner.
  lookout_add_gtest(planning_plan_repair_test SOURCES plan_repair_test.cpp
                    LIBS lookout_planning_octomap)
endif()
if(TARGET lookout_plan_coverage)
  # Builds OctoMaps of the shipped worlds: 250 s under the sanitizers on a busy 2-core machine.
  lookout_add_gtest(planning_octomap_coverage_test SOURCES octomap_coverage_test.cpp
                    LIBS lookout_plan_coverage TIMEOUT 900)
  target_compile_definitions(planning_octomap_coverage_test PRIVATE
                             LOOKOUT_SOURCE_DIR_DEFAULT="${PROJECT_SOURCE_DIR}")
endif()
if(LOOKOUT_BUILD_BENCHMARKS AND TARGET lookout_plan_coverage)
  # A repair after half a search, before and now (issue 25); a plain program: bench_plan_repair
  # WORLD.yaml [RUNS].
  add_executable(bench_plan_repair ${CMAKE_CURRENT_SOURCE_DIR}/bench_plan_repair.cpp)
  target_link_libraries(bench_plan_repair PRIVATE lookout_plan_coverage)
  find_package(benchmark REQUIRED)
  add_executable(bench_octomap_planner ${CMAKE_CURRENT_SOURCE_DIR}/bench_octomap_planner.cpp)
  target_link_libraries(bench_octomap_planner PRIVATE lookout_plan_coverage benchmark::benchmark)
  target_compile_definitions(bench_octomap_planner PRIVATE
                             LOOKOUT_WORLDS_DIR="${PROJECT_SOURCE_DIR}/launch_scripts/worlds")
  add_test(NAME planning_octomap_bench_smoke
           COMMAND bench_octomap_planner --benchmark_filter=BM_PlanOctoMap)
  set_tests_properties(planning_octomap_bench_smoke PROPERTIES LABELS "bench")
endif()
if(TARGET lookout-octomap)
  lookout_add_cli_test(planning_lookout_octomap_cli
                       COMMAND lookout-octomap
                               --world ${PROJECT_SOURCE_DIR}/launch_scripts/worlds/occluded_room.yaml
                               --out ${CMAKE_CURRENT_BINARY_DIR}/occluded_room.bt --resolution 0.1
                               --step 2
                       OUTPUT "occluded_room: 7 sweeps, [1-9][0-9]* points")
  # The OctoMap plan as JSON and PNG, like the grid plan's; the JSON must parse and name the planner.
  add_test(NAME planning_lookout_plan_octomap_outputs
           COMMAND sh -c "\"$1\" --world \"$2\" --planner octomap --resolution 0.1 --json \"$3/plan_octomap.json\" --png \"$3/plan_octomap.png\" && \"$4\" -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d[\"planner\"]==\"octomap\" and d[\"stats\"][\"views\"]>0 and all(\"z\" in u for u in d[\"uncovered\"]), d[\"stats\"]' \"$3/plan_octomap.json\" && test -s \"$3/plan_octomap.png\""
                   sh $<TARGET_FILE:lookout-plan> ${PROJECT_SOURCE_DIR}/launch_scripts/worlds/occluded_room.yaml
                   ${CMAKE_CURRENT_BINARY_DIR} ${Python3_EXECUTABLE})
  lookout_add_cli_test(planning_lookout_plan_octomap_missing_map
                       COMMAND lookout-plan
                               --world ${PROJECT_SOURCE_DIR}/launch_scripts/worlds/occluded_room.yaml
                               --planner octomap --octomap /nonexistent.bt
                       OUTPUT "/nonexistent.bt: no such map file" FAILS)
endif()
