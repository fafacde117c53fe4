# The vision oracle's parameters in fleet_oracle.launch.yaml (read after search.params.yaml and
# fleet.params.yaml): its ground truth is the simulator's default world (fleet.params.yaml's
# sim.world); `--set vision.world:=FILE` with `--set sim.world:=FILE` for another.
vision:
  world: "$(dirname)/../../../launch_scripts/worlds/three_rooms.yaml"
