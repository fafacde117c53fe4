#include "planning/map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "tests/planning/test_maps.hpp"

namespace lookout::planning {
namespace {

using testing::node;
using testing::polygon;

std::string error_of(const NavigationGraph& g, const LineMap& m) {
  try {
    validate(g, m);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "";
}

TEST(MapTest, EmptyGraphIsAnError) {
  EXPECT_NE(error_of({}, polygon({{0, 0}, {4, 0}, {4, 4}})).find("no nodes"), std::string::npos);
}

TEST(MapTest, EdgeToMissingNodeNamesTheNode) {
  NavigationGraph g{{node(1, 1, 1), node(2, 2, 2)}, {{1, 2}, {2, 7}}};
  const std::string msg = error_of(g, polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  EXPECT_NE(msg.find("missing node 7"), std::string::npos) << msg;
}

TEST(MapTest, NodeOutsideMapNamesTheNode) {
  NavigationGraph g{{node(1, 1, 1), node(5, 9, 1)}, {{1, 5}}};
  const std::string msg = error_of(g, polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}}));
  EXPECT_NE(msg.find("node 5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("outside the map"), std::string::npos) << msg;
}

TEST(MapTest, DuplicateIdAndSelfLoopAreErrors) {
  const LineMap m = polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  EXPECT_NE(error_of({{node(1, 1, 1), node(1, 2, 2)}, {}}, m).find("duplicate node id 1"),
            std::string::npos);
  EXPECT_NE(error_of({{node(1, 1, 1)}, {{1, 1}}}, m).find("self loop"), std::string::npos);
}

TEST(MapTest, ValidGraphPasses) {
  NavigationGraph g{{node(1, 1, 1), node(2, 3, 3)}, {{1, 2}}};
  EXPECT_EQ(error_of(g, polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}})), "");
}

TEST(MapTest, BoundsOfSegments) {
  const BoundingBox b = polygon({{-1, 2}, {3, 2}, {3, 5}}).bounds();
  EXPECT_EQ(b.min, Eigen::Vector2d(-1, 2));
  EXPECT_EQ(b.max, Eigen::Vector2d(3, 5));
  EXPECT_THROW(LineMap{}.bounds(), std::invalid_argument);
}

TEST(MapTest, DistanceToSegment) {
  LineSegment s{{0, 0}, {4, 0}};
  EXPECT_DOUBLE_EQ(distance_to_segment({2, 3}, s), 3.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({7, 4}, s), 5.0);
  EXPECT_DOUBLE_EQ(distance_to_segment({1, 1}, LineSegment{{0, 0}, {0, 0}}), std::sqrt(2.0));
}

TEST(MapTest, PathDistancesFollowEdges) {
  // A square path 1-2-3-4 without the 1-4 edge: going to 4 means walking three sides.
  NavigationGraph g{{node(1, 0, 0), node(2, 1, 0), node(3, 1, 1), node(4, 0, 1), node(9, 5, 5)},
                    {{1, 2}, {2, 3}, {3, 4}}};
  GraphIndex index(g);
  const auto d = index.path_distances(index.index_of(1));
  EXPECT_DOUBLE_EQ(d[index.index_of(2)], 1.0);
  EXPECT_DOUBLE_EQ(d[index.index_of(4)], 3.0);
  EXPECT_TRUE(std::isinf(d[index.index_of(9)]));
  EXPECT_THROW(index.index_of(42), std::out_of_range);
  // The path itself, by node ids.
  auto ids = [&](const std::vector<std::size_t>& path) {
    std::vector<int> out;
    for (std::size_t i : path) out.push_back(index.node(i).id);
    return out;
  };
  EXPECT_EQ(ids(index.shortest_path(index.index_of(1), index.index_of(4))),
            (std::vector<int>{1, 2, 3, 4}));
  EXPECT_EQ(ids(index.shortest_path(index.index_of(3), index.index_of(3))), std::vector<int>{3});
  EXPECT_TRUE(index.shortest_path(index.index_of(1), index.index_of(9)).empty());
}

TEST(MapTest, NearestNodeCanSkipDoors) {
  NavigationGraph g{{node(1, 0, 0), node(2, 2, 0, true)}, {{1, 2}}};
  GraphIndex index(g);
  EXPECT_EQ(index.node(index.nearest_node({1.9, 0}, false)).id, 2);
  EXPECT_EQ(index.node(index.nearest_node({1.9, 0}, true)).id, 1);
}

}  // namespace
}  // namespace lookout::planning
