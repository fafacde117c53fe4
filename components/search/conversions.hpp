// What a robot's stack publishes, as the planning library's types: the map, the navigation
// graph, the OctoMap, the camera and the head; and a ROS map_server map file as the /map message.
#pragma once

#include <octomap/OcTree.h>
#include <opencv2/core.hpp>

#include <filesystem>
#include <memory>

#include "common/camera.hpp"
#include "localization/scan_matcher.hpp"
#include "msg/lookout_msgs.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/octomap_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "planning/map.hpp"
#include "planning/occupancy_grid.hpp"
#include "planning/options.hpp"

namespace lookout::search {

// The map as the planner's grid at `cell_size`: a cell is occupied when any map cell whose centre
// lies in it is, else free when any is free, else unknown. Throws std::invalid_argument on a map
// the planner cannot use.
planning::OccupancyGrid to_planning_grid(const nav_msgs::msg::OccupancyGrid& map, double cell_size);

// The map on its own raster, cell for cell (no resampling: the navigation graph builder measures
// clearance to the map's resolution): occupied (>= 50), free, or unknown (-1). Throws
// std::invalid_argument as to_planning_grid does.
planning::OccupancyGrid to_native_grid(const nav_msgs::msg::OccupancyGrid& map);

// The map's occupied cells on its own raster (no resampling: scan matching is to the centimetre).
// Throws std::invalid_argument as to_planning_grid does.
localization::OccupiedCells to_occupied_cells(const nav_msgs::msg::OccupancyGrid& map);

// Nodes and edges as they are; planning::validate checks them.
planning::NavigationGraph to_planning_graph(const lookout_msgs::msg::NavGraph& graph);

// An octomap_msgs/Octomap (binary, id "OcTree", as octomap_server publishes /octomap_binary) as a
// tree. Throws planning::OctoMapError on a full (non-binary) map, another tree type or bad data.
std::unique_ptr<octomap::OcTree> to_octree(const octomap_msgs::msg::Octomap& map);

// `camera` with the head's zoom range and pan and tilt limits from its PTZ state. Throws
// std::invalid_argument naming what is wrong.
CameraDescription with_head(CameraDescription camera, const lookout_msgs::msg::PtzState& head);

// The live camera: image size and the field of view at 1x from the camera info (its focal length
// scaled back from the zoom `frame.ptz` reports), the camera's height from the frame info and the
// head from its PTZ state (with_head). Throws std::invalid_argument naming what is wrong.
CameraDescription camera_description(const sensor_msgs::msg::CameraInfo& camera,
                                     const lookout_msgs::msg::CameraFrameInfo& frame);

// The camera and head in `base` (planning::with_camera of camera_description): image size, the
// field of view at the widest zoom, the camera's height, zoom range and tilt limits (clamped to
// +-90 degrees). Throws std::invalid_argument naming what is wrong.
planning::PlannerOptions with_camera(planning::PlannerOptions base,
                                     const sensor_msgs::msg::CameraInfo& camera,
                                     const lookout_msgs::msg::CameraFrameInfo& frame);

// A ROS map_server map (map.yaml: image, resolution, origin, negate, occupied_thresh,
// free_thresh, optional mode) as the OccupancyGrid map_server would publish: the image's bottom
// row is the map's first. Mode trinary (the default): each pixel occupied (100), free (0) or
// unknown (-1); scale: between the thresholds a cell is 1..99 in proportion; raw: the pixel's
// value is the cell's (0..100; above is unknown), thresholds and negate unused. Throws
// common::YamlError naming the file, line and key.
nav_msgs::msg::OccupancyGrid load_map_file(const std::filesystem::path& map_yaml);

// The image as vision reads it, BGR: a bgr8 image is wrapped without a copy (the result shares
// the message's buffer and lives no longer than it), rgb8, mono8, bgra8 and rgba8 are converted.
// The message is checked first as a remote sample is (idl::validate: step x height against the
// data, the encoding's pixel size), so a frame from this process is held to the same rule.
// Throws std::invalid_argument saying what is wrong.
cv::Mat to_bgr(const sensor_msgs::msg::Image& image);

}  // namespace lookout::search
