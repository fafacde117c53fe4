# Lookout on a real robot, beside its ROS 2 stack (docs/robot.md says step by step): one container
# with the camera driver, the VISCA pan/tilt/zoom head, the Nav2 bridge, the planner, vision and
# the search manager. The robot gives /map (map_server), /scan, /amcl_pose and Nav2's
# navigate_to_pose; no ROS 2 is needed on this side.
#
#   lookout_container launch_scripts/robot.launch.yaml --check     # files and parameters
#   lookout_container launch_scripts/robot.launch.yaml             # then: lookout search
#
# WHAT A LAB EDITS is marked "EDIT" below: the first three components (camera, head, planner) and
# the objects file, which the planner, vision and the search manager each read (the same path in
# all three: the launch format has no variables). Everything else is shared with the simulated
# search (search.params.yaml) or the drivers' defaults. Any value can be overridden on the command line without editing:
#   --set camera.source:=rtsp://192.168.0.90/stream --set head.address:=192.168.0.100
# "$(dirname)" is this file's folder. The DDS domain is --domain N, else $LOOKOUT_DOMAIN_ID, else
# $ROS_DOMAIN_ID (the robot's), else 0.
executor: {threads: 2}
log_level: info
parameter_files: ["$(dirname)/search.params.yaml"]
components:
  - name: camera
    class: lookout::drivers::camera::CameraDriver
    parameters:
      # EDIT: a V4L2 device (/dev/video0), rtsp://... or http://... of an IP camera, or a file.
      source: /dev/video0
      # EDIT: the ROS camera_calibration YAML (ost.yaml), taken at the widest zoom; empty: an
      # ideal pinhole of width x height and hfov_deg (the EVI-D70's 48.8 degrees).
      calibration_file: ""
      width: 640
      height: 480
      hfov_deg: 48.8
      # EDIT: the horizontal field of view at each zoom the head reports (magnification),
      # measured (docs/robot.md); these two ends are the EVI-D70's data sheet, linear between.
      zoom_table: {zoom: [1.0, 18.0], hfov_deg: [48.8, 2.7]}
      # EDIT: the camera's optical centre above the floor, metres.
      camera_height: 1.2
      settle_delay: 0.2
  - name: head
    class: lookout::visca::ViscaHead
    parameters:
      # EDIT: serial (device) or udp (VISCA over IP: address, port 52381).
      transport: serial
      device: /dev/ttyUSB0
      baud: 9600
      address: 192.168.0.100
      port: 52381
      camera_address: 1
      reply_timeout: 0.5
      poll_period: 0.1
      state_rate: 10.0
      # EDIT: the head (the EVI-D70's: 0.075 degrees a unit, pan -170..170, tilt -30..90; VISCA
      # pans right for positive units, Lookout left) and its zoom table (CAM_Zoom position,
      # magnification), from the camera's technical manual or measured.
      pan_deg_per_unit: 0.075
      tilt_deg_per_unit: 0.075
      invert_pan: true
      pan_min_deg: -170.0
      pan_max_deg: 170.0
      tilt_min_deg: -30.0
      tilt_max_deg: 90.0
      zoom_positions: [0, 16384]
      zoom_magnifications: [1.0, 18.0]
      hfov_deg: 48.8
      vfov_deg: 37.6
  - name: planner
    class: lookout::search::Planner
    parameters:
      # EDIT: the objects the robot looks for (docs/objects_format.md; `lookout objects`).
      objects_file: "$(dirname)/objects/office_room.yaml"
      # EDIT: the map: empty takes /map from map_server; or the map.yaml slam_toolbox saved.
      map_file: ""
      # EDIT: a navigation graph file (`lookout graph --map map.yaml --out graph.yaml`), or
      # empty to build one from the map at start (build_graph_from_map, graph_spacing,
      # robot_radius, door_width: your robot's clearance and your doors).
      graph_file: ""
      build_graph_from_map: true
      graph_spacing: 1.0
      robot_radius: 0.3
      door_width: 1.2
      # EDIT (optional): an OctoMap of the rooms (.bt/.ot) and `planner: octomap` for the 3D
      # planner; the grid planner (the paper's) needs none.
      planner: grid
      octomap: ""
  - name: base
    class: lookout::drivers::nav2::Nav2Bridge
    parameters:
      goal_pose_topic: /goal_pose
      amcl_pose_topic: /amcl_pose
      status_topic: /navigate_to_pose/_action/status
      map_frame: map
      goal_timeout: 120.0
      arrival_tolerance: 0.3
  - name: vision
    class: lookout::search::Vision
    parameters:
      objects_file: "$(dirname)/objects/office_room.yaml"  # EDIT: as the planner's
      # A real robot's time is the wall clock: nothing models vision's processing time.
      processing_time_per_object: 0.0
  - name: search
    class: lookout::search::SearchManager
    parameters:
      objects_file: "$(dirname)/objects/office_room.yaml"  # EDIT: as the planner's
      # A search starts on request (lookout search), results in run_dir.
      auto_start: false
      run_dir: ""
      shutdown_when_done: false
      # A real base is slower than the simulated one: wait for Nav2's own timeout first.
      goal_timeout: 180.0
      # Metres the laser sits ahead of the base centre (the scan at each stop refines the pose).
      laser_mount_forward: 0.0
