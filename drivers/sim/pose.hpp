// Poses the simulator's pieces exchange: the base's pose in the map and the camera head's state.
#pragma once

namespace lookout::sim {

// Robot base pose in the map frame: metres, and heading in radians (counter-clockwise from +x).
struct Pose2D {
  double x = 0.0;
  double y = 0.0;
  double theta = 0.0;
};

// Pan/tilt/zoom head state: pan and tilt in radians (pan positive to the left, tilt positive up,
// REP 103), zoom as magnification (1 = widest).
struct PtzPose {
  double pan = 0.0;
  double tilt = 0.0;
  double zoom = 1.0;
};

}  // namespace lookout::sim
