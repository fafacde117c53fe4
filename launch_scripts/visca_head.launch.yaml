# The pan/tilt/zoom head of a real robot: a Sony VISCA camera (EVI-D70 or a clone) through the
# ViscaHead driver (drivers/ptz_visca/components/visca_head.hpp). It takes ptz/command and
# publishes ptz/state and ptz/error as the simulator does, so vision and the planner run on it
# unchanged. Over VISCA over IP: transport: udp, address: the camera's host, port: 52381.
# Without a camera: tests/ptz_visca's visca_emulator --serial prints a pty path for `device`.
executor: {threads: 2}
log_level: info
components:
  - name: head
    class: lookout::visca::ViscaHead
    parameters:
      transport: serial
      device: /dev/ttyUSB0
      baud: 9600
      camera_address: 1
      reply_timeout: 0.5
      poll_period: 0.1
      state_rate: 10.0
      # The EVI-D70: 0.075 degrees a unit, pan -170..170, tilt -30..90; VISCA pans right for
      # positive units, Lookout left.
      pan_deg_per_unit: 0.075
      tilt_deg_per_unit: 0.075
      invert_pan: true
      pan_min_deg: -170.0
      pan_max_deg: 170.0
      tilt_min_deg: -30.0
      tilt_max_deg: 90.0
      # The zoom table (CAM_Zoom position, magnification); enter your camera's, measured or from
      # its technical manual: the optical ends alone assume a linear lens.
      zoom_positions: [0, 16384]
      zoom_magnifications: [1.0, 18.0]
      hfov_deg: 48.8
      vfov_deg: 37.6
