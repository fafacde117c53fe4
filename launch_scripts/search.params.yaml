# The search components' parameters that hold for any robot, the simulated one and a real one:
# sim_search.launch.yaml, sim_search_split.launch.yaml and robot.launch.yaml all read this file
# first (parameter_files), then their own (sim_search.params.yaml: the simulated world's objects
# and planner; robot.launch.yaml: the lab's files). Each section is a component (by name).
# A launch file's own `parameters` and `lookout_container --set` override what is here.
planner:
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
  geometric_check: true
