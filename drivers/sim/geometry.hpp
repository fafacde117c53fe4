// 2D geometry the world validation, the laser and the renderer share.
#pragma once

#include <Eigen/Core>

#include <optional>
#include <vector>

namespace lookout::sim {

struct Box;

double point_segment_distance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                              const Eigen::Vector2d& b);
// Proper or touching intersection of segments ab and cd.
bool segments_intersect(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                        const Eigen::Vector2d& c, const Eigen::Vector2d& d);
bool point_in_polygon(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& polygon);
// True when segment ab crosses the polygon's outline or lies inside it.
bool segment_intersects_polygon(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                const std::vector<Eigen::Vector2d>& polygon);
// True when two oriented boxes overlap by more than `tolerance` metres (touching is not).
bool boxes_intersect(const Box& p, const Box& q, double tolerance);
// Distance along the ray origin + t * dir (dir unit) to segment ab, if it hits.
std::optional<double> ray_segment(const Eigen::Vector2d& origin, const Eigen::Vector2d& dir,
                                  const Eigen::Vector2d& a, const Eigen::Vector2d& b);

}  // namespace lookout::sim
