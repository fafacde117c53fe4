# The same search as sim_search.launch.yaml, split in two processes over loopback DDS: the
# simulated robot in one, planner, vision and search manager in the other. The parameters are
# search.params.yaml's and sim_search.params.yaml's, shared with sim_search.launch.yaml.
executor: {threads: 2}
log_level: info
parameter_files: ["$(dirname)/search.params.yaml", "$(dirname)/sim_search.params.yaml"]
components:
  - {name: sim, class: lookout::sim::Simulator, process: robot}
  - {name: planner, class: lookout::search::Planner, process: search}
  - {name: vision, class: lookout::search::Vision, process: search}
  - {name: search, class: lookout::search::SearchManager, process: search}
