# The parameters of a search in the simulator, shared by sim_search.launch.yaml (one container)
# and sim_search_split.launch.yaml (two processes): each section is a component of those files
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
  # Each (object, cell) pair from two different nodes: a face is seen from some directions
  # only (paper 5.4); with one view the cup, facing away from the view chosen, was never found.
  views_per_pair: 2
  # Plan views only where this robot's vision is reliable: the object's smaller side at least
  # two 15 px vote cells (paper 3.2: one). RFCH before 9c88dc5 detected the trackball to about
  # 1.8 m and the cup to 1.2 m (two cells); since then it detects to about 1.15 cells head-on,
  # but views planned that far (1.2 cells) localized the robot 0.36 m off and cost the OctoMap
  # planner 180 views instead of 103 on office_room (docs/EVALUATION.md).
  detection_vote_cells: 2
  # The head tilts down to -30 degrees only: with the octomap planner, a floor location 37
  # degrees below the camera does not count as seen (its final zoom's frame misses it).
  tilt_at_final_zoom: true
  # Grid planner: objects lie on open floor too (office_room's trackball, 0.5 m from any
  # wall), so cover free cells as well, not only the paper's occupied ones.
  cover_free_cells: true
vision:
  objects_file: "$(dirname)/objects/office_room.yaml"
  geometric_check: true
search:
  objects_file: "$(dirname)/objects/office_room.yaml"
  run_dir: ""
  shutdown_when_done: true
