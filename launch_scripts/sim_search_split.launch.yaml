# The same search as sim_search.launch.yaml, split in two processes over loopback DDS: the
# simulated robot in one, planner, vision and search manager in the other.
executor: {threads: 2}
log_level: info
components:
  - name: sim
    class: lookout::sim::Simulator
    process: robot
    parameters:
      world: "$(dirname)/worlds/office_room.yaml"
      camera_rate: 2.0
      scan_rate: 1.0
      state_rate: 5.0
  - name: planner
    class: lookout::search::Planner
    process: search
    parameters:
      world: "$(dirname)/worlds/office_room.yaml"
      # Each (object, cell) pair from two different nodes: a face is seen from some directions
      # only (paper 5.4); with one view the cup, facing away from the view chosen, was never found.
      views_per_pair: 2
  - name: vision
    class: lookout::search::Vision
    process: search
    parameters:
      object_models: "$(dirname)/worlds/office_room.yaml"
      geometric_check: true
  - name: search
    class: lookout::search::SearchManager
    process: search
    parameters:
      object_models: "$(dirname)/worlds/office_room.yaml"
      run_dir: ""
      shutdown_when_done: true
