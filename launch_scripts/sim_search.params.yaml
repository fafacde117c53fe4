# The parameters of a search in the simulator, shared by sim_search.launch.yaml (one container)
# and sim_search_split.launch.yaml (two processes), read after search.params.yaml (what any
# robot's search shares, robot.launch.yaml's too): each section is a component of those files
# (by name). "$(dirname)" is this file's folder. A launch file's own `parameters` and
# `lookout_container --set` override what is here.
sim:
  world: "$(dirname)/worlds/office_room.yaml"
  camera_rate: 2.0
  scan_rate: 1.0
  state_rate: 5.0
planner:
  # What the robot knows of its objects; the map, graph, OctoMap and camera come from the
  # simulated robot's topics, as from a real robot's stack.
  objects_file: "$(dirname)/objects/office_room.yaml"
  # The OctoMap planner (issue 7): on office_room it found all six objects in every run with a
  # third of the grid planner's images; the grid planner missed the cup once in six
  # (docs/EVALUATION.md). `--set planner.planner:=grid` for the paper's planner.
  planner: octomap
vision:
  objects_file: "$(dirname)/objects/office_room.yaml"
search:
  objects_file: "$(dirname)/objects/office_room.yaml"
  run_dir: ""
  shutdown_when_done: true
