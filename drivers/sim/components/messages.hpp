// The simulated world as ROS-style messages: modeled time as a stamp, the occupancy grid a
// map the laser builds from the nodes, the navigation graph with its rooms, and the camera's
// intrinsics.
#pragma once

#include <octomap/OcTree.h>

#include <cstdint>
#include <string>
#include <vector>

#include "components/runtime/time.hpp"
#include "drivers/sim/camera.hpp"
#include "drivers/sim/world.hpp"
#include "msg/builtin_interfaces.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/octomap_msgs.hpp"
#include "msg/sensor_msgs.hpp"

namespace lookout::sim {

// Modeled seconds since the simulation started, as a stamp (the epoch is the start).
using runtime::to_seconds;
using runtime::to_stamp;

// The map a robot's laser mapping would give (drivers/sim/laser_map.hpp): scans at every
// navigation node around the full circle; beam ends occupied (100), the cells the beams pass free
// (0), the rest unknown (-1), so walls and boxes show only where the laser sees them and space
// behind them stays unknown. Row-major from the origin corner, as ROS.
// Throws std::invalid_argument unless 0 < resolution.
nav_msgs::msg::OccupancyGrid occupancy_grid(const World& world, double resolution,
                                            const std::string& frame_id);

// Room index per node after cutting the graph at door nodes (-1 for doors), in the order of
// world.graph.nodes; rooms are numbered by their first node in that order.
std::vector<int32_t> room_ids(const NavGraph& graph);
lookout_msgs::msg::NavGraph nav_graph(const World& world, const std::string& frame_id);

// The tree as octomap_server publishes it on /octomap_binary (binary data, id "OcTree").
octomap_msgs::msg::Octomap octomap_message(const octomap::OcTree& tree,
                                           const std::string& frame_id);

// Pinhole intrinsics at a zoom (no distortion; principal point at the image centre).
sensor_msgs::msg::CameraInfo camera_info(const CameraRenderer& camera, double zoom);

}  // namespace lookout::sim
