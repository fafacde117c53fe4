# The parameters of fleet.launch.yaml (several robots, one search; docs/FLEET.md), read after
# search.params.yaml. A section by name (`sim`) reaches that component in every robot's
# namespace; one by full name (`/robot2/sim`) only that robot's, and wins. `lookout_container
# --set sim.world:=FILE` sets every robot's, `--set /robot2/sim.start_node:=N` one robot's.
sim:
  world: "$(dirname)/worlds/three_rooms.yaml"
  camera_rate: 2.0
  scan_rate: 1.0
  state_rate: 5.0
  # The grid planner needs no OctoMap (building one took 29 s per robot at start).
  octomap_resolution: 0
# The robots start apart (three_rooms: room A, B, C, and B again).
/robot2/sim:
  start_node: 6
/robot3/sim:
  start_node: 14
/robot4/sim:
  start_node: 8
planner:
  objects_file: "$(dirname)/objects/office_room.yaml"
  # The paper's planner: its plan gives every room its modeled search time (room_jobs).
  planner: grid
vision:
  objects_file: "$(dirname)/objects/office_room.yaml"
search:
  objects_file: "$(dirname)/objects/office_room.yaml"
  run_dir: ""
  # A fleet robot searches when its coordinator gives it a room, and never stops the container
  # when a room is done.
  auto_start: false
  shutdown_when_done: false
coordinator:
  objects_file: "$(dirname)/objects/office_room.yaml"
  heartbeat_period: 1.0
  heartbeat_timeout: 5.0
  allocation: auction
