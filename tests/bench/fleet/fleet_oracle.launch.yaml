# BENCHMARKS ONLY (tests/bench/fleet_makespan.sh --oracle, issue 27): launch_scripts/
# fleet.launch.yaml with the vision oracle (tests/bench/fleet/oracle_vision.hpp) in place of each
# robot's vision, so that the fleet's makespans measure coordination apart from recognition.
# Run it with lookout_bench_container (build/tests/bench/fleet/), not lookout_container, which has
# no oracle; the oracle answers from the world file it is given, which must be the simulator's:
#   lookout_bench_container tests/bench/fleet/fleet_oracle.launch.yaml --process robot1 \
#     --set sim.world:=W --set vision.world:=W
executor: {threads: 2}
log_level: info
parameter_files: ["$(dirname)/../../../launch_scripts/search.params.yaml",
                  "$(dirname)/../../../launch_scripts/fleet.params.yaml",
                  "$(dirname)/fleet_oracle.params.yaml"]
components:
  - {name: sim, namespace: /robot1, class: lookout::sim::Simulator, process: robot1}
  - {name: planner, namespace: /robot1, class: lookout::search::Planner, process: robot1}
  - {name: vision, namespace: /robot1, class: lookout::bench::OracleVision, process: robot1}
  - {name: search, namespace: /robot1, class: lookout::search::SearchManager, process: robot1}
  - {name: coordinator, namespace: /robot1, class: lookout::fleet::Coordinator, process: robot1}
  - {name: sim, namespace: /robot2, class: lookout::sim::Simulator, process: robot2}
  - {name: planner, namespace: /robot2, class: lookout::search::Planner, process: robot2}
  - {name: vision, namespace: /robot2, class: lookout::bench::OracleVision, process: robot2}
  - {name: search, namespace: /robot2, class: lookout::search::SearchManager, process: robot2}
  - {name: coordinator, namespace: /robot2, class: lookout::fleet::Coordinator, process: robot2}
  - {name: sim, namespace: /robot3, class: lookout::sim::Simulator, process: robot3}
  - {name: planner, namespace: /robot3, class: lookout::search::Planner, process: robot3}
  - {name: vision, namespace: /robot3, class: lookout::bench::OracleVision, process: robot3}
  - {name: search, namespace: /robot3, class: lookout::search::SearchManager, process: robot3}
  - {name: coordinator, namespace: /robot3, class: lookout::fleet::Coordinator, process: robot3}
  - {name: sim, namespace: /robot4, class: lookout::sim::Simulator, process: robot4}
  - {name: planner, namespace: /robot4, class: lookout::search::Planner, process: robot4}
  - {name: vision, namespace: /robot4, class: lookout::bench::OracleVision, process: robot4}
  - {name: search, namespace: /robot4, class: lookout::search::SearchManager, process: robot4}
  - {name: coordinator, namespace: /robot4, class: lookout::fleet::Coordinator, process: robot4}
