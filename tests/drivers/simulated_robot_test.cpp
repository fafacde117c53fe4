// The simulated robot's modeled clock (PTZ settle time, driving time, rejections that leave it
// alone) and the world as messages (stamps, occupancy grid, navigation graph rooms, intrinsics).
#include "drivers/sim/components/simulated_robot.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <numbers>

#include "drivers/sim/components/messages.hpp"

using namespace lookout::sim;

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;

std::filesystem::path world_file(const std::string& name) {
  return std::filesystem::path(LOOKOUT_SOURCE_DIR) / "launch_scripts" / "worlds" / name;
}

// A 4 x 3 m room, a table box in one corner, a 2 m high shelf on a wall, and an L-shaped graph
// (1 -> 2 is 2 m, 2 -> 3 is 1 m) with node 4 unconnected.
World room_world() {
  return parse_world(
      "walls:\n"
      "  - {id: s, from: [0, 0], to: [4, 0]}\n"
      "  - {id: e, from: [4, 0], to: [4, 3]}\n"
      "  - {id: n, from: [4, 3], to: [0, 3]}\n"
      "  - {id: w, from: [0, 3], to: [0, 0]}\n"
      "furniture:\n"
      "  - {id: table, position: [3.5, 2.5, 0], width: 0.6, depth: 0.6, height: 0.7}\n"
      "  - {id: lamp, position: [0.5, 2.5, 1.0], width: 0.2, depth: 0.2, height: 0.3}\n"
      "nodes:\n"
      "  - {id: 1, position: [1, 1]}\n"
      "  - {id: 2, position: [3, 1]}\n"
      "  - {id: 3, position: [3, 2]}\n"
      "  - {id: 4, position: [1, 2]}\n"
      "edges: [[1, 2], [2, 3]]\n"
      "start: {node: 1, yaw_deg: 0}\n",
      "/tmp/room.yaml");
}

int8_t cell(const nav_msgs::msg::OccupancyGrid& g, double x, double y) {
  const int cx = static_cast<int>(std::floor((x - g.info.origin.position.x) / g.info.resolution));
  const int cy = static_cast<int>(std::floor((y - g.info.origin.position.y) / g.info.resolution));
  EXPECT_TRUE(cx >= 0 && cy >= 0 && cx < static_cast<int>(g.info.width) &&
              cy < static_cast<int>(g.info.height))
      << x << ", " << y;
  return g.data[static_cast<std::size_t>(cy) * g.info.width + static_cast<std::size_t>(cx)];
}

}  // namespace

TEST(SimulatedRobotTest, PtzCommandAdvancesTheClockByTheSettleTime) {
  SimulatedRobot robot(room_world());
  EXPECT_EQ(robot.time(), 0.0);
  // 45 deg of pan at 90 deg/s is 0.5 s; zoom 1 -> 7 is half of 2 s for 1..13, i.e. 1 s.
  const PtzOutcome out = robot.command_ptz({45 * kDeg, 10 * kDeg, 7.0}, 42);
  ASSERT_TRUE(out.accepted) << out.error;
  EXPECT_NEAR(out.duration, 1.0, 1e-9);
  EXPECT_NEAR(robot.time(), 1.0, 1e-6);
  const RobotSnapshot s = robot.snapshot();
  EXPECT_TRUE(s.ptz_settled);
  EXPECT_EQ(s.ptz_command_id, 42u);
  EXPECT_DOUBLE_EQ(s.ptz.pan, 45 * kDeg);
  EXPECT_DOUBLE_EQ(s.ptz.tilt, 10 * kDeg);
  EXPECT_DOUBLE_EQ(s.ptz.zoom, 7.0);
  EXPECT_NEAR(s.horizontal_fov, robot.camera().horizontal_fov(7.0), 1e-12);
  EXPECT_LT(s.horizontal_fov, 47.5 * kDeg / 6);
  // Pan back 90 deg: 1 s more, the others do not move.
  ASSERT_TRUE(robot.command_ptz({-45 * kDeg, 10 * kDeg, 7.0}, 43).accepted);
  EXPECT_NEAR(robot.time(), 2.0, 1e-6);
}

TEST(SimulatedRobotTest, RejectedPtzCommandsLeaveHeadAndClockAlone) {
  SimulatedRobot robot(room_world());
  ASSERT_TRUE(robot.command_ptz({10 * kDeg, 0, 2.0}, 1).accepted);
  const RobotSnapshot before = robot.snapshot();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const PtzPose& bad : {PtzPose{nan, 0, 1}, PtzPose{120 * kDeg, 0, 1},
                             PtzPose{0, -40 * kDeg, 1}, PtzPose{0, 0, 14}, PtzPose{0, 0, 0.5}}) {
    const PtzOutcome out = robot.command_ptz(bad, 2);
    EXPECT_FALSE(out.accepted);
    EXPECT_FALSE(out.error.empty());
  }
  EXPECT_NE(robot.command_ptz({120 * kDeg, 0, 1}, 3).error.find("pan"), std::string::npos);
  const RobotSnapshot after = robot.snapshot();
  EXPECT_EQ(after.time, before.time);
  EXPECT_EQ(after.ptz_command_id, 1u);
  EXPECT_EQ(after.ptz.pan, before.ptz.pan);
  EXPECT_EQ(after.ptz.zoom, before.ptz.zoom);
}

TEST(SimulatedRobotTest, DrivingTakesPathLengthOverSpeed) {
  SimulatedRobot robot(room_world());
  ASSERT_TRUE(robot.command_ptz({90 * kDeg, 0, 1}, 1).accepted);  // 1 s
  const GoalOutcome out = robot.drive_to(3);
  ASSERT_TRUE(out.accepted) << out.error;
  EXPECT_EQ(out.path, (std::vector<int>{1, 2, 3}));
  EXPECT_NEAR(out.length, 3.0, 1e-12);
  EXPECT_NEAR(out.duration, 3.0 / 0.5, 1e-12);
  EXPECT_NEAR(out.start_time, 1.0, 1e-6);
  EXPECT_NEAR(robot.time(), 7.0, 1e-6);
  const RobotSnapshot s = robot.snapshot();
  EXPECT_EQ(s.node, 3);
  EXPECT_NEAR(s.base.x, 3.0, 1e-9);
  EXPECT_NEAR(s.base.y, 2.0, 1e-9);
  EXPECT_NEAR(s.base.theta, std::numbers::pi / 2, 1e-9);
  EXPECT_NEAR(s.distance_travelled, 3.0, 1e-9);
  // The head kept its pan while driving.
  EXPECT_DOUBLE_EQ(s.ptz.pan, 90 * kDeg);
}

TEST(SimulatedRobotTest, UnreachableAndUnknownGoalsAreRejected) {
  SimulatedRobot robot(room_world());
  const GoalOutcome unreachable = robot.drive_to(4);
  EXPECT_FALSE(unreachable.accepted);
  EXPECT_NE(unreachable.error.find("not reachable"), std::string::npos);
  const GoalOutcome unknown = robot.drive_to(99);
  EXPECT_FALSE(unknown.accepted);
  EXPECT_NE(unknown.error.find("99"), std::string::npos);
  EXPECT_EQ(robot.time(), 0.0);
  EXPECT_EQ(robot.snapshot().node, 1);
}

TEST(SimulatedRobotTest, WaitingAdvancesTimeWithoutMotion) {
  SimulatedRobot robot(room_world());
  robot.wait(2.5);
  EXPECT_DOUBLE_EQ(robot.time(), 2.5);
  EXPECT_EQ(robot.snapshot().node, 1);
  EXPECT_THROW(robot.wait(-1), std::invalid_argument);
  EXPECT_THROW(robot.wait(std::numeric_limits<double>::infinity()), std::invalid_argument);
}

TEST(SimulatedRobotTest, MalformedWorldFileNamesFileLineAndKey) {
  const auto path = std::filesystem::temp_directory_path() / "sim_robot_bad_world.yaml";
  {
    std::ofstream out(path);
    out << "walls:\n  - {from: [0, 0], to: [1, 0]}\nnodes:\n  - {id: 1, position: [0.5, 1]}\n"
           "  - {id: 1, position: [0.5, 2]}\nstart: {node: 1}\n";
  }
  try {
    SimulatedRobot robot(path);
    FAIL() << "a duplicate node id was accepted";
  } catch (const WorldError& e) {
    EXPECT_EQ(e.line(), 5);
    EXPECT_NE(std::string(e.what()).find(path.string() + ":5:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("nodes[1].id"), std::string::npos) << e.what();
  }
}

TEST(SimulatedRobotTest, RendersAndScansTheSnapshotState) {
  SimulatedRobot robot(world_file("office_room.yaml"));
  const RobotSnapshot s = robot.snapshot();
  const cv::Mat frame = robot.render(s, 7);
  EXPECT_EQ(frame.cols, 320);
  EXPECT_EQ(frame.rows, 240);
  EXPECT_EQ(frame.type(), CV_8UC3);
  const auto ranges = robot.scan(s, 7);
  EXPECT_EQ(ranges.size(), 361u);
  // Node 1 (1.0, 1.8) faces +x; straight ahead, the east wall is 5 m away.
  EXPECT_NEAR(ranges[180], 5.0, 0.03);
}

TEST(SimMessagesTest, StampsRoundTrip) {
  EXPECT_EQ(to_stamp(0).sec, 0);
  EXPECT_EQ(to_stamp(0).nanosec, 0u);
  const auto t = to_stamp(12.25);
  EXPECT_EQ(t.sec, 12);
  EXPECT_EQ(t.nanosec, 250000000u);
  EXPECT_EQ(to_stamp(1.9999999999).sec, 2);
  EXPECT_EQ(to_stamp(1.9999999999).nanosec, 0u);
  EXPECT_NEAR(to_seconds(to_stamp(3601.123456789)), 3601.123456789, 1e-9);
}

TEST(SimMessagesTest, OccupancyGridMarksWallsVisibleBoxesFreeAndUnknownSpace) {
  const World w = room_world();
  const auto g = occupancy_grid(w, 0.05, "map");
  EXPECT_EQ(g.header.frame_id, "map");
  EXPECT_FLOAT_EQ(g.info.resolution, 0.05f);
  EXPECT_EQ(g.data.size(), static_cast<std::size_t>(g.info.width) * g.info.height);
  EXPECT_GE(g.info.width * 0.05, 4.0);
  EXPECT_GE(g.info.height * 0.05, 3.0);
  EXPECT_LE(g.info.origin.position.x, 0.0);
  EXPECT_DOUBLE_EQ(g.info.origin.orientation.w, 1.0);
  EXPECT_EQ(cell(g, 2.0, 0.0), 100);   // south wall
  EXPECT_EQ(cell(g, 4.0, 1.5), 100);   // east wall
  EXPECT_EQ(cell(g, 3.5, 2.21), 100);  // the table's south face, which the laser sees
  EXPECT_EQ(cell(g, 3.5, 2.5), -1);    // inside the table: no beam gets there
  EXPECT_EQ(cell(g, 0.5, 2.5), 0);     // the lamp floats above the laser: free floor
  EXPECT_EQ(cell(g, 1.0, 2.0), 0);     // node 4, unconnected but in the room
  EXPECT_EQ(cell(g, 2.0, 1.5), 0);     // open floor
  EXPECT_EQ(cell(g, -0.07, 1.5), -1);  // outside the walls
  EXPECT_THROW(occupancy_grid(w, 0.0, "map"), std::invalid_argument);
}

TEST(SimMessagesTest, OccupancyGridOfTheOfficeHasNoLeakOutside) {
  const World w = load_world(world_file("office_room.yaml"));
  const auto g = occupancy_grid(w, 0.05, "map");
  std::size_t free = 0;
  for (int8_t v : g.data) free += v == 0;
  // The room is 6 x 5.5 m; the free floor is that minus furniture and the robot's box.
  const double free_area = free * 0.05 * 0.05;
  EXPECT_GT(free_area, 28.0);
  EXPECT_LT(free_area, 33.0);
}

TEST(SimMessagesTest, RoomsAreCutAtDoorNodes) {
  const World w = load_world(world_file("three_rooms.yaml"));
  const auto rooms = room_ids(w.graph);
  ASSERT_EQ(rooms.size(), w.graph.nodes.size());
  int max_room = -1;
  for (std::size_t i = 0; i < rooms.size(); ++i) {
    if (w.graph.nodes[i].door) {
      EXPECT_EQ(rooms[i], -1);
    } else {
      EXPECT_GE(rooms[i], 0);
    }
    max_room = std::max(max_room, rooms[i]);
  }
  EXPECT_EQ(max_room, 2);  // three rooms
  // Neighbours that are not doors share a room.
  std::map<int, int> room_of;
  for (std::size_t i = 0; i < rooms.size(); ++i) room_of[w.graph.nodes[i].id] = rooms[i];
  for (const auto& e : w.graph.edges) {
    if (room_of[e.a] >= 0 && room_of[e.b] >= 0) {
      EXPECT_EQ(room_of[e.a], room_of[e.b]);
    }
  }
  const auto msg = nav_graph(w, "map");
  ASSERT_EQ(msg.nodes.size(), w.graph.nodes.size());
  EXPECT_EQ(msg.edges.size(), w.graph.edges.size());
  EXPECT_EQ(msg.nodes[0].id, w.graph.nodes[0].id);
  EXPECT_EQ(msg.nodes[0].room_id, rooms[0]);
}

TEST(SimMessagesTest, CameraInfoMatchesTheRenderersProjection) {
  const World w = room_world();
  CameraRenderer camera(w, w.camera);
  const auto info = camera_info(camera, 4.0);
  EXPECT_EQ(info.width, 320u);
  EXPECT_EQ(info.height, 240u);
  const Pose2D robot{1, 1, 0};
  const PtzPose ptz{0, 0, 4.0};
  const Eigen::Vector3d c = camera.optical_centre(robot);
  // A point 3 m ahead, 0.1 m left and 0.05 m up: K in ROS pixel coordinates (centre of pixel i
  // at i) against the renderer's projection (centre at i + 0.5).
  const Eigen::Vector3d p = c + Eigen::Vector3d(3.0, 0.1, 0.05);
  const auto px = camera.project(p, robot, ptz);
  ASSERT_TRUE(px);
  const double u = info.k[0] * (-0.1 / 3.0) + info.k[2];
  const double v = info.k[4] * (-0.05 / 3.0) + info.k[5];
  EXPECT_NEAR(u, px->x() - 0.5, 1e-6);
  EXPECT_NEAR(v, px->y() - 0.5, 1e-6);
}
