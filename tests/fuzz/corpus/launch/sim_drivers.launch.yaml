# The simulated robot's drivers on the default world: camera, PTZ head, laser, base, map and
# navigation graph, on modeled time (docs/simulator.md). Other launch files add the planner,
# vision and search manager beside it.
executor: {threads: 2}
log_level: info
components:
  - name: sim
    class: lookout::sim::Simulator
    parameters:
      world: "$(dirname)/worlds/office_room.yaml"
      camera_rate: 10.0
      scan_rate: 5.0
      state_rate: 5.0
      frame_on_motion: true
      noise_seed: 1
      map_resolution: 0.05
      publish_ground_truth: true
