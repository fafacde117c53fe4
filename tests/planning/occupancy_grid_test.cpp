#include "planning/occupancy_grid.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::polygon;

TEST(OccupancyGridTest, CellCentresFallOnMultiplesOfTheResolution) {
  OccupancyGrid g(BoundingBox{{0, 0}, {4, 4}}, 0.5, CellState::kFree);
  const auto c = g.cell_at({0.1, -0.2});
  ASSERT_TRUE(c);
  EXPECT_NEAR(g.centre(*c).x(), 0.0, 1e-12);
  EXPECT_NEAR(g.centre(*c).y(), 0.0, 1e-12);
  EXPECT_TRUE(g.cell_at({4.2, 4.2}));
  EXPECT_FALSE(g.cell_at({40, 0}));
}

TEST(OccupancyGridTest, NonPositiveCellSizeIsAnError) {
  EXPECT_THROW(OccupancyGrid(BoundingBox{{0, 0}, {1, 1}}, 0.0, CellState::kFree),
               std::invalid_argument);
  EXPECT_THROW(rasterize(polygon({{0, 0}, {1, 0}, {1, 1}}), -1.0), std::invalid_argument);
}

TEST(OccupancyGridTest, SquareRoomRasterizesToARingOfCells) {
  // 4 m walls on cell centres: 9 cells per side, 32 distinct, interior 7 x 7 free.
  const OccupancyGrid g = rasterize(polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}}), 0.5);
  const auto occ = g.occupied_cells();
  EXPECT_EQ(occ.size(), 32u);
  for (std::size_t c : occ) {
    const Eigen::Vector2d p = g.centre(c);
    const bool on_wall = std::abs(p.x()) < 1e-9 || std::abs(p.x() - 4) < 1e-9 ||
                         std::abs(p.y()) < 1e-9 || std::abs(p.y() - 4) < 1e-9;
    EXPECT_TRUE(on_wall) << p.transpose();
  }
  EXPECT_FALSE(g.occupied(*g.cell_at({2, 2})));
}

TEST(OccupancyGridTest, DiagonalSegmentMarksAConnectedChain) {
  OccupancyGrid g(BoundingBox{{0, 0}, {5, 5}}, 0.5, CellState::kFree);
  const auto cells = g.traverse({0.1, 0.3}, {4.7, 3.1});
  ASSERT_FALSE(cells.empty());
  EXPECT_EQ(cells.front(), *g.cell_at({0.1, 0.3}));
  EXPECT_EQ(cells.back(), *g.cell_at({4.7, 3.1}));
  for (std::size_t k = 1; k < cells.size(); ++k) {
    const int di = std::abs(g.column(cells[k]) - g.column(cells[k - 1]));
    const int dj = std::abs(g.row(cells[k]) - g.row(cells[k - 1]));
    EXPECT_EQ(di + dj, 1);  // 4-connected: no wall gap a cell could slip through
  }
}

// Range from p along angle a to the walls of the axis-aligned box [0, s]^2 (p inside).
double range_in_square(const Eigen::Vector2d& p, double a, double s) {
  const double dx = std::cos(a), dy = std::sin(a);
  double t = 1e9;
  if (dx > 1e-12) t = std::min(t, (s - p.x()) / dx);
  if (dx < -1e-12) t = std::min(t, -p.x() / dx);
  if (dy > 1e-12) t = std::min(t, (s - p.y()) / dy);
  if (dy < -1e-12) t = std::min(t, -p.y() / dy);
  return t;
}

TEST(OccupancyGridTest, LaserScansAtKnownPosesMatchTheWalls) {
  const double s = 4.0;
  std::vector<LaserScan> scans;
  for (const Eigen::Vector2d& pose : {Eigen::Vector2d(2, 2), Eigen::Vector2d(1, 3)}) {
    LaserScan scan;
    scan.position = pose;
    scan.yaw = 0.3;
    scan.angle_min = -std::numbers::pi;
    scan.angle_increment = 2 * std::numbers::pi / 720;
    scan.range_max = 8.0;
    for (int k = 0; k < 720; ++k)
      scan.ranges.push_back(
          range_in_square(pose, scan.yaw + scan.angle_min + k * scan.angle_increment, s));
    scans.push_back(scan);
  }
  const BoundingBox box{{0, 0}, {s, s}};
  const OccupancyGrid g = from_laser_scans(scans, box, 0.5);
  const OccupancyGrid truth = rasterize(polygon({{0, 0}, {s, 0}, {s, s}, {0, s}}), 0.5);
  ASSERT_EQ(g.size(), truth.size());
  const auto occ = g.occupied_cells();
  std::set<std::size_t> truth_occ;
  for (std::size_t c : truth.occupied_cells()) truth_occ.insert(c);
  for (std::size_t c : occ) EXPECT_TRUE(truth_occ.count(c)) << g.centre(c).transpose();
  EXPECT_GE(occ.size(), 28u);
  EXPECT_EQ(g.state(*g.cell_at({2, 2})), CellState::kFree);
  EXPECT_EQ(g.state(*g.cell_at({3.5, 0.5})), CellState::kFree);
  // Outside the walls nothing was seen.
  EXPECT_EQ(g.state(*g.cell_at({4.5, 2})), CellState::kUnknown);
}

TEST(OccupancyGridTest, MissesClearButDoNotMark) {
  LaserScan scan;
  scan.position = {1, 1};
  scan.angle_min = 0.0;
  scan.angle_increment = 0.0;
  scan.range_max = 2.0;
  scan.ranges = {std::numeric_limits<double>::infinity()};
  const OccupancyGrid g = from_laser_scans({scan}, BoundingBox{{0, 0}, {4, 4}}, 0.5);
  EXPECT_TRUE(g.occupied_cells().empty());
  EXPECT_EQ(g.state(*g.cell_at({2.5, 1})), CellState::kFree);
  EXPECT_EQ(g.state(*g.cell_at({3.6, 1})), CellState::kUnknown);
}

}  // namespace
}  // namespace lookout::planning
