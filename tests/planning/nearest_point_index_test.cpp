// planning/nearest_point_index.hpp and GraphIndex::nearest_node (issue 25): the bucket grid
// gives the linear scan's answer, ties to the lowest index, for points inside, on and far
// outside the nodes' extent, duplicates, a line of nodes and a single node.
#include "planning/nearest_point_index.hpp"

#include "planning/map.hpp"

#include <gtest/gtest.h>

#include <limits>
#include <random>
#include <vector>

using lookout::planning::GraphIndex;
using lookout::planning::NavigationGraph;
using lookout::planning::NearestPointIndex;

namespace {

std::size_t linear_nearest(const std::vector<Eigen::Vector2d>& points, const Eigen::Vector2d& p) {
  std::size_t best = points.size();
  double best_d = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double d = (points[i] - p).squaredNorm();
    if (d < best_d) best_d = d, best = i;
  }
  return best;
}

void expect_linear(const std::vector<Eigen::Vector2d>& points, std::mt19937& rng, int queries) {
  const NearestPointIndex index(points);
  std::uniform_real_distribution<double> u(-60.0, 160.0);
  for (int q = 0; q < queries; ++q) {
    // Queries on the points themselves and on a 0.5 m lattice make exact ties.
    Eigen::Vector2d p(u(rng), u(rng));
    if (q % 3 == 0) p = points[rng() % points.size()];
    if (q % 3 == 1) p = (p * 2.0).array().round() / 2.0;
    ASSERT_EQ(index.nearest(p), linear_nearest(points, p)) << p.transpose();
  }
}

}  // namespace

TEST(NearestPointIndex, SameAnswerAsTheLinearScan) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 100.0);
  std::vector<Eigen::Vector2d> points;
  for (int i = 0; i < 2000; ++i) points.emplace_back(u(rng), u(rng) * 0.3);
  for (int i = 0; i < 200; ++i) points.push_back(points[rng() % points.size()]);  // duplicates
  for (int i = 0; i < 300; ++i)  // a lattice: many equally near points
    points.emplace_back(10 + (i % 20) * 0.5, 40 + (i / 20) * 0.5);
  expect_linear(points, rng, 6000);
}

TEST(NearestPointIndex, DegenerateSets) {
  std::mt19937 rng(6);
  expect_linear({{3, 4}}, rng, 200);
  std::vector<Eigen::Vector2d> line;
  for (int i = 0; i < 500; ++i) line.emplace_back(i * 0.25, 7.0);
  expect_linear(line, rng, 2000);
  expect_linear({{1, 1}, {1, 1}, {1, 1}}, rng, 50);
  EXPECT_EQ(NearestPointIndex(std::vector<Eigen::Vector2d>{}).nearest({0, 0}), 0u);  // none
}

TEST(GraphIndex, NearestNodeSkipsDoorsAndTiesToTheLowestIndex) {
  NavigationGraph g;
  g.nodes = {{1, 0.0, 0.0, false},
             {2, 2.0, 0.0, true},
             {3, 4.0, 0.0, false},
             {4, 4.0, 0.0, false},
             {5, 1.0, 5.0, true}};
  const GraphIndex index(g);
  EXPECT_EQ(index.nearest_node({2.1, 0.0}, false), 1u);  // the door
  EXPECT_EQ(index.nearest_node({2.1, 0.0}, true), 2u);   // node 3 before its twin node 4
  EXPECT_EQ(index.nearest_node({1.9, 0.0}, true), 0u);
  EXPECT_EQ(index.nearest_node({1.0, 100.0}, false), 4u);
  EXPECT_EQ(index.nearest_node({1.0, 100.0}, true), 0u);
  NavigationGraph doors;
  doors.nodes = {{1, 0.0, 0.0, true}};
  EXPECT_THROW(GraphIndex(doors).nearest_node({0, 0}, true), std::invalid_argument);
}
