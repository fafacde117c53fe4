# Several robots, one search (issue 27, docs/FLEET.md): up to four simulated robots in one world,
# each in its own namespace (/robot1 ... /robot4) and its own process (robot1 ... robot4): the
# simulator, planner, vision, search manager and the coordinator that shares the rooms out over
# /fleet/report and /fleet/share. `lookout search` asks the fleet on /search/request and follows
# it on /search/status and /search/found, as with one robot. Run the robots you want, one
# container each (demo.sh --robots N does):
#   lookout_container launch_scripts/fleet.launch.yaml --process robot1
#   lookout_container launch_scripts/fleet.launch.yaml --process robot2
# (the whole file at once runs all four). `--set sim.world:=...` reaches every robot's sim.
# The parameters are search.params.yaml's and fleet.params.yaml's.
executor: {threads: 2}
log_level: info
parameter_files: ["$(dirname)/search.params.yaml", "$(dirname)/fleet.params.yaml"]
components:
  - {name: sim, namespace: /robot1, class: lookout::sim::Simulator, process: robot1}
  - {name: planner, namespace: /robot1, class: lookout::search::Planner, process: robot1}
  - {name: vision, namespace: /robot1, class: lookout::search::Vision, process: robot1}
  - {name: search, namespace: /robot1, class: lookout::search::SearchManager, process: robot1}
  - {name: coordinator, namespace: /robot1, class: lookout::fleet::Coordinator, process: robot1}
  - {name: sim, namespace: /robot2, class: lookout::sim::Simulator, process: robot2}
  - {name: planner, namespace: /robot2, class: lookout::search::Planner, process: robot2}
  - {name: vision, namespace: /robot2, class: lookout::search::Vision, process: robot2}
  - {name: search, namespace: /robot2, class: lookout::search::SearchManager, process: robot2}
  - {name: coordinator, namespace: /robot2, class: lookout::fleet::Coordinator, process: robot2}
  - {name: sim, namespace: /robot3, class: lookout::sim::Simulator, process: robot3}
  - {name: planner, namespace: /robot3, class: lookout::search::Planner, process: robot3}
  - {name: vision, namespace: /robot3, class: lookout::search::Vision, process: robot3}
  - {name: search, namespace: /robot3, class: lookout::search::SearchManager, process: robot3}
  - {name: coordinator, namespace: /robot3, class: lookout::fleet::Coordinator, process: robot3}
  - {name: sim, namespace: /robot4, class: lookout::sim::Simulator, process: robot4}
  - {name: planner, namespace: /robot4, class: lookout::search::Planner, process: robot4}
  - {name: vision, namespace: /robot4, class: lookout::search::Vision, process: robot4}
  - {name: search, namespace: /robot4, class: lookout::search::SearchManager, process: robot4}
  - {name: coordinator, namespace: /robot4, class: lookout::fleet::Coordinator, process: robot4}
