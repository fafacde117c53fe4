// The OctoMap planner's pieces on small hand-made maps: ray visibility and the target-voxel
// rule, support surfaces on a table and a shelf, tilts from heights, the ViewPlanner interface
// shared with the grid planner, and map file errors.
#include "planning/octomap_planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>

#include "planning/view_planner.hpp"
#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

constexpr double kRes = 0.05;

octomap::point3d pt(double x, double y, double z) {
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

// Marks every voxel whose centre lies in [lo, hi] (per axis) occupied or free.
void fill(octomap::OcTree& t, Eigen::Vector3d lo, Eigen::Vector3d hi, bool occupied) {
  for (double x = lo.x() + kRes / 2; x < hi.x(); x += kRes)
    for (double y = lo.y() + kRes / 2; y < hi.y(); y += kRes)
      for (double z = lo.z() + kRes / 2; z < hi.z(); z += kRes) t.updateNode(pt(x, y, z), occupied);
}

octomap::OcTreeKey key(const octomap::OcTree& t, const Eigen::Vector3d& p) {
  return t.coordToKey(pt(p.x(), p.y(), p.z()));
}

TEST(OctoMapVisibilityTest, FreeRayIsVisibleAndAWallBetweenBlocksIt) {
  octomap::OcTree t(kRes);
  fill(t, {-0.5, -0.5, -0.05}, {3.0, 0.5, 0.0}, true);  // floor
  fill(t, {-0.5, -0.5, 0.0}, {3.0, 0.5, 1.5}, false);   // free room above it
  const Eigen::Vector3d cam(0, 0, 1.0), target(2.0, 0.0, 0.05);
  const auto support = key(t, {2.0, 0.0, -0.025});
  EXPECT_TRUE(ray_visible(t, cam, target, support));
  fill(t, {1.0, -0.5, 0.0}, {1.05, 0.5, 1.5}, true);  // a wall between node and location
  EXPECT_FALSE(ray_visible(t, cam, target, support));
  // The wall does not block a location on the camera's side of it.
  EXPECT_TRUE(ray_visible(t, cam, {0.8, 0.0, 0.05}, key(t, {0.8, 0.0, -0.025})));
}

TEST(OctoMapVisibilityTest, TargetVoxelDoesNotBlockItself) {
  octomap::OcTree t(kRes);
  fill(t, {-0.5, -0.5, 0.0}, {3.0, 0.5, 1.5}, false);
  fill(t, {1.95, -0.05, 0.70}, {2.05, 0.05, 0.75}, true);  // a small table top
  const Eigen::Vector3d cam(0, 0, 1.0);
  // Aiming at the centre of an occupied voxel: it is the target, so the ray is free...
  const Eigen::Vector3d centre(t.keyToCoord(key(t, {1.975, 0.025, 0.725})[0]),
                               t.keyToCoord(key(t, {1.975, 0.025, 0.725})[1]),
                               t.keyToCoord(key(t, {1.975, 0.025, 0.725})[2]));
  EXPECT_TRUE(ray_visible(t, cam, centre, key(t, centre)));
  // ...and the same ray is blocked when the voxel is not the target.
  EXPECT_FALSE(ray_visible(t, cam, centre, key(t, {1.0, 1.0, 1.0})));
  // Unknown space blocks only when asked to.
  octomap::OcTree empty(kRes);
  empty.updateNode(pt(0, 0, 1.0), false);
  EXPECT_TRUE(ray_visible(empty, cam, {1, 0, 1}, key(empty, {1, 0, 1})));
  EXPECT_FALSE(ray_visible(empty, cam, {1, 0, 1}, key(empty, {1, 0, 1}), true));
}

TEST(OctoMapSupportTest, TableTopAndFloorAreSupportsWallsAreNot) {
  octomap::OcTree t(kRes);
  fill(t, {0.0, 0.0, -0.05}, {2.0, 2.0, 0.0}, true);  // floor, 40 x 40 voxels
  fill(t, {0.5, 0.5, 0.70}, {1.0, 1.0, 0.75}, true);  // table top, 10 x 10 voxels at 0.75 m
  fill(t, {1.9, 0.0, 0.0}, {1.95, 2.0, 2.5}, true);   // a wall, 2.5 m high
  PlannerOptions o;                                   // objects between 0 and 2 m
  const auto locs = support_locations(t, o, 0.3);
  std::size_t floor = 0, table = 0;
  for (const auto& l : locs) {
    if (std::abs(l.top.z() - 0.75) < 1e-6) {
      ++table;
      EXPECT_GE(l.top.x(), 0.5);
      EXPECT_LE(l.top.x(), 1.0);
      EXPECT_NEAR(l.clearance, 0.3, 1e-9);
    } else {
      ASSERT_NEAR(l.top.z(), 0.0, 1e-6) << "only the floor and the table top support";
      ++floor;
      // Under the table the floor supports objects up to the table's underside.
      if (l.top.x() > 0.5 && l.top.x() < 1.0 && l.top.y() > 0.5 && l.top.y() < 1.0) {
        EXPECT_NEAR(l.clearance, 0.3, 1e-9);
      }
    }
  }
  EXPECT_EQ(table, 100u);
  EXPECT_EQ(floor, 40u * 40u - 40u);  // the wall stands on one row of floor voxels
  // Height bounds: above 0.5 m only the table top.
  o.object_height_min = 0.5;
  EXPECT_EQ(support_locations(t, o, 0.3).size(), 100u);
  o.object_height_max = 0.7;
  EXPECT_TRUE(support_locations(t, o, 0.3).empty());
}

TEST(OctoMapSupportTest, ShelfBoardClearanceIsTheGapToTheBoardAbove) {
  octomap::OcTree t(kRes);
  fill(t, {0.0, 0.0, 1.15}, {0.4, 0.2, 1.2}, true);  // board at 1.2 m
  fill(t, {0.0, 0.0, 1.4}, {0.4, 0.2, 1.45}, true);  // board above, underside at 1.4 m
  const auto locs = support_locations(t, PlannerOptions{}, 0.5);
  std::size_t lower = 0;
  for (const auto& l : locs) {
    if (std::abs(l.top.z() - 1.2) < 1e-6) {
      ++lower;
      EXPECT_NEAR(l.clearance, 0.2, 1e-9);
    } else {
      EXPECT_NEAR(l.top.z(), 1.45, 1e-6);
    }
  }
  EXPECT_EQ(lower, 8u * 4u);
}

TEST(OctoMapTiltTest, TiltsFollowTheHeightsOfTheCoveredLocations) {
  PlannerOptions o;
  const Eigen::Vector3d cam(0, 0, 1.0);
  // Locations at camera height 3 m away: one view, level.
  std::vector<int> by;
  auto tilts = select_tilts_for(cam, 0.0, {{3, 0, 0.95}, {3, 0.2, 1.05}}, o, &by);
  ASSERT_EQ(tilts.size(), 1u);
  EXPECT_LT(std::abs(tilts[0]), o.vertical_fov() / 2);
  // The floor 1 m away (45 degrees down) and a table top 2 m away: two views, the lower one
  // pointing down at the floor, each location inside the view that covers it.
  const std::vector<Eigen::Vector3d> pts = {{1, 0, 0.0}, {2, 0, 0.8}, {2, 0.3, 0.8}};
  tilts = select_tilts_for(cam, 0.0, pts, o, &by);
  ASSERT_EQ(tilts.size(), 2u);
  EXPECT_LT(tilts[0], -std::numbers::pi / 4 + o.vertical_fov() / 2 + 1e-9);
  EXPECT_GT(tilts[1], tilts[0]);
  for (std::size_t k = 0; k < pts.size(); ++k) {
    ASSERT_GE(by[k], 0);
    EXPECT_TRUE(in_camera_view(cam, 0.0, tilts[by[k]], pts[k], o));
  }
  // Out of the mechanical range: not coverable.
  o.tilt_min = -0.1;
  tilts = select_tilts_for(cam, 0.0, {{0.5, 0, 0.0}}, o, &by);
  EXPECT_TRUE(tilts.empty());
  EXPECT_EQ(by[0], -1);
}

// A 4 x 4 m room: floor, four walls, a table in one corner; one node in the middle.
std::shared_ptr<octomap::OcTree> square_room_tree() {
  auto t = std::make_shared<octomap::OcTree>(kRes);
  fill(*t, {0, 0, 0}, {4, 4, 2.5}, false);
  fill(*t, {0, 0, -0.05}, {4, 4, 0}, true);
  fill(*t, {0, 0, 0}, {0.05, 4, 2.5}, true);
  fill(*t, {3.95, 0, 0}, {4, 4, 2.5}, true);
  fill(*t, {0, 0, 0}, {4, 0.05, 2.5}, true);
  fill(*t, {0, 3.95, 0}, {4, 4, 2.5}, true);
  fill(*t, {3.0, 3.0, 0.70}, {3.6, 3.6, 0.75}, true);
  return t;
}

PlanningProblem square_room_problem() {
  PlanningProblem p;
  p.map = testing::polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  p.graph.nodes = {testing::node(1, 2, 2), testing::node(2, 1, 1)};
  p.graph.edges = {{1, 2}};
  p.objects = {testing::object_in("book", 0.5, 6.0), testing::object_in("cup", 0.5, 6.0)};
  p.objects[1].height = 0.1;
  return p;
}

TEST(ViewPlannerTest, GridAndOctoMapPlannersAreInterchangeable) {
  const PlanningProblem problem = square_room_problem();
  const GridViewPlanner grid;
  const OctoMapViewPlanner octo(square_room_tree());
  for (const ViewPlanner* planner :
       {static_cast<const ViewPlanner*>(&grid), static_cast<const ViewPlanner*>(&octo)}) {
    SCOPED_TRACE(planner->name());
    ViewPlan plan = planner->plan(problem);
    EXPECT_EQ(plan.object_names(), (std::vector<std::string>{"book", "cup"}));
    ASSERT_GT(plan.active_view_count(), 0u);
    EXPECT_FALSE(plan.node_order().empty());
    EXPECT_EQ(plan.room_order, (std::vector<int>{0}));
    // Unique-object removal works the same: every view holding the book loses it.
    const auto holding = plan.views_with(0);
    const RemovalResult r = plan.remove_object("book");
    EXPECT_EQ(r.touched, holding);
    for (std::size_t v : plan.active_views())
      EXPECT_EQ(plan.views()[v].objects, std::vector<int>{1});
    plan.remove_object("cup");
    EXPECT_EQ(plan.active_view_count(), 0u);
  }
  EXPECT_EQ(grid.name(), "grid");
  EXPECT_EQ(octo.name(), "octomap");
  // The grid planner behind the interface is plan_views itself.
  EXPECT_EQ(grid.plan(problem).views().size(), plan_views(problem).plan.views().size());
  EXPECT_THROW(OctoMapViewPlanner(nullptr), std::invalid_argument);
}

TEST(OctoMapPlannerTest, RequestedRoomsAreTheOnlyOnesPlanned) {
  // A door node between the two nodes splits the square room in two rooms of the graph.
  PlanningProblem p = square_room_problem();
  p.graph.nodes = {testing::node(1, 3, 3), testing::node(2, 1, 1), testing::node(3, 2, 2, true)};
  p.graph.edges = {{1, 3}, {3, 2}};
  p.start_node = 1;
  const OctoMapViewPlanner octo(square_room_tree());
  p.rooms = {1};
  const ViewPlan plan = octo.plan(p);
  ASSERT_GT(plan.active_view_count(), 0u);
  EXPECT_EQ(plan.room_order, (std::vector<int>{1}));
  for (const View& v : plan.views()) EXPECT_EQ(v.node_id, 2);
  p.rooms.clear();
  EXPECT_EQ(octo.plan(p).room_order, (std::vector<int>{0, 1}));
  p.rooms = {-1};
  EXPECT_THROW(octo.plan(p), std::invalid_argument);
}

TEST(OctoMapPlannerTest, EveryPlannedLocationIsSeenByItsViewAtItsChosenTilt) {
  const PlanningProblem problem = square_room_problem();
  const auto tree = square_room_tree();
  const PlannerOptions o;
  const OctoMapPlan op = plan_views_octomap(problem, *tree, o);
  ASSERT_FALSE(op.cells.empty());
  bool table_seen = false;
  std::map<int, Eigen::Vector3d> cam = {{1, {2, 2, 1}}, {2, {1, 1, 1}}};
  // Every planned (object, cell) pair has each of its locations in the frustum of a view with
  // that pair at the same node and pan: tilts come from the locations' real heights.
  std::map<std::tuple<int, double, int, std::size_t>, std::vector<double>> tilts_of;
  for (const View& v : op.plan.views())
    for (const auto& p : v.pairs) tilts_of[{v.node_id, v.pan, p.object, p.cell}].push_back(v.tilt);
  for (const auto& [k, tilts] : tilts_of) {
    const auto& [node, pan, object, cell] = k;
    for (std::size_t m : op.cells[cell].locations) {
      const auto& loc = op.locations[m];
      if (loc.clearance + 1e-9 < problem.objects[object].height) continue;
      const Eigen::Vector3d target = loc.top + Eigen::Vector3d(0, 0, op.target_height);
      table_seen |= std::abs(loc.top.z() - 0.75) < 1e-6;
      EXPECT_TRUE(std::any_of(tilts.begin(), tilts.end(), [&](double t) {
        return in_camera_view(cam.at(node), pan, t, target, o);
      }));
    }
  }
  EXPECT_TRUE(table_seen);
  EXPECT_GT(op.rays_cast, 0u);
}

TEST(OctoMapPlannerTest, TiltAtFinalZoomDropsLocationsTheHeadCannotHoldInTheFrame) {
  const PlanningProblem problem = square_room_problem();
  const auto tree = square_room_tree();
  PlannerOptions o;
  o.tilt_min = -30.0 * std::numbers::pi / 180.0;
  std::map<int, Eigen::Vector3d> cam = {{1, {2, 2, 1}}, {2, {1, 1, 1}}};
  // Pairs planned at a location whose object centre the head cannot hold at the final zoom.
  auto steep_pairs = [&](const OctoMapPlan& op) {
    const auto constraints = compute_constraints(problem.objects, o);
    int steep = 0;
    for (const View& v : op.plan.views())
      for (const auto& p : v.pairs)
        for (std::size_t m : op.cells[p.cell].locations) {
          const auto& loc = op.locations[m];
          if (loc.clearance + 1e-9 < problem.objects[p.object].height) continue;
          const Eigen::Vector3d c =
              loc.top + Eigen::Vector3d(0, 0, problem.objects[p.object].height / 2.0);
          const Eigen::Vector3d d = c - cam.at(v.node_id);
          const double elevation = std::atan2(d.z(), d.head<2>().norm());
          if (!constraints[p.object].tilt_reachable(elevation, d.norm(), o)) ++steep;
        }
    return steep;
  };
  const OctoMapPlan paper = plan_views_octomap(problem, *tree, o);
  EXPECT_GT(steep_pairs(paper), 0);  // the floor around a node is planned from that node
  o.tilt_at_final_zoom = true;
  const OctoMapPlan held = plan_views_octomap(problem, *tree, o);
  EXPECT_EQ(steep_pairs(held), 0);
  EXPECT_GE(held.plan.uncovered.size(), paper.plan.uncovered.size());
}

std::filesystem::path temp_file(const std::string& name) {
  return std::filesystem::temp_directory_path() /
         ("lookout_octomap_test_" +
          std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" + name);
}

TEST(OctoMapFileTest, LoadsWhatItWroteAndRejectsCorruptOrMissingFiles) {
  const auto tree = square_room_tree();
  const auto good = temp_file("room.bt");
  ASSERT_TRUE(tree->writeBinary(good.string()));
  const auto loaded = load_octomap(good);
  EXPECT_EQ(loaded->size(), tree->size());
  EXPECT_DOUBLE_EQ(loaded->getResolution(), kRes);

  auto expect_error = [](const std::filesystem::path& p, const std::string& words) {
    try {
      load_octomap(p);
      ADD_FAILURE() << p << " loaded";
    } catch (const OctoMapError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p.string()), std::string::npos) << what;
      EXPECT_NE(what.find(words), std::string::npos) << what;
    }
  };
  expect_error(temp_file("missing.bt"), "no such map file");
  // Truncated data.
  std::ifstream in(good, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto cut = temp_file("cut.bt");
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expect_error(cut, "corrupt");
  // Garbage in place of the header.
  const auto junk = temp_file("junk.bt");
  std::ofstream(junk, std::ios::binary) << "PK\x03\x04 this is a zip file\n";
  expect_error(junk, "not an OctoMap file");
  // A header that lies about the node count.
  std::string lying = bytes;
  const auto at = lying.find("size ");
  lying.replace(at, lying.find('\n', at) - at, "size 12");
  const auto lie = temp_file("lie.bt");
  std::ofstream(lie, std::ios::binary) << lying;
  expect_error(lie, "corrupt");
  // Unknown file type.
  const auto txt = temp_file("room.txt");
  std::filesystem::copy_file(good, txt, std::filesystem::copy_options::overwrite_existing);
  expect_error(txt, "expected .bt or .ot");
  // The full .ot format loads too.
  const auto ot = temp_file("room.ot");
  ASSERT_TRUE(tree->write(ot.string()));
  EXPECT_EQ(load_octomap(ot)->size(), tree->size());
  for (const auto& p : {good, cut, junk, lie, txt, ot}) std::filesystem::remove(p);
}

// What a first fuzzing run found in .bt files (issue 21), each now an OctoMapError or a plan: a
// "data" line at the very end (tellg() said -1 and the node count read past the text), a
// resolution that overflowed the planner's counts, and a consistent file whose root is pruned
// into eight occupied blocks (planning looped 2^30 times a block).
TEST(OctoMapFileTest, FuzzFindingsAreErrors) {
  const std::string header = "# Octomap OcTree binary file\nid OcTree\n";
  auto error_of = [](const std::string& name, const std::string& text) {
    const auto p = temp_file(name);
    std::ofstream(p, std::ios::binary) << text;
    std::string what;
    try {
      load_octomap(p);
    } catch (const OctoMapError& e) {
      what = e.what();
    }
    std::filesystem::remove(p);
    return what;
  };
  EXPECT_NE(error_of("eof.bt", header + "size 3\nres 0.1\ndata").find("corrupt"),
            std::string::npos);
  EXPECT_NE(error_of("tiny.bt", header + "size 0\nres 1e-300\ndata\n").find("voxel size"),
            std::string::npos);
  // Eight occupied leaves under the root: blocks of 2^15 voxels a side.
  const auto p = temp_file("pruned.bt");
  std::ofstream(p, std::ios::binary) << header + "size 9\nres 0.1\ndata\n\xaa\xaa";
  const auto tree = load_octomap(p);
  std::filesystem::remove(p);
  EXPECT_EQ(tree->size(), 9u);
  PlannerOptions o;
  EXPECT_THROW(support_locations(*tree, o, 0.3, std::nullopt), OctoMapError);
  // Within a map's bounds the blocks are looked at cell by cell, at once: solid space, with no
  // room above for an object.
  EXPECT_TRUE(support_locations(*tree, o, 0.3, BoundingBox{{0.0, 0.0}, {1.0, 1.0}}).empty());
}

TEST(OctoMapPlannerTest, RejectsBadOptions) {
  OctoMapPlannerOptions bad;
  bad.location_cell_size = 0.0;
  EXPECT_THROW(bad.validate(), std::invalid_argument);
  bad = {};
  bad.cell_visible_fraction = 1.5;
  EXPECT_THROW(plan_views_octomap(square_room_problem(), *square_room_tree(), {}, bad),
               std::invalid_argument);
}

}  // namespace
}  // namespace lookout::planning
