# A whole search in the simulator, every component in one container (frames shared zero-copy):
# the simulated robot, the planner, vision and the search manager. demo.sh runs this. The
# parameters are search.params.yaml's (shared with robot.launch.yaml) and sim_search.params.yaml's,
# both shared with sim_search_split.launch.yaml.
executor: {threads: 2}
log_level: info
parameter_files: ["$(dirname)/search.params.yaml", "$(dirname)/sim_search.params.yaml"]
components:
  - {name: sim, class: lookout::sim::Simulator}
  - {name: planner, class: lookout::search::Planner}
  - {name: vision, class: lookout::search::Vision}
  - {name: search, class: lookout::search::SearchManager}
