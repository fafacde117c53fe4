#include "drivers/sim/world_generator.hpp"

#include "drivers/sim/face_view.hpp"
#include "drivers/sim/geometry.hpp"
#include "drivers/sim/options.hpp"
#include "drivers/sim/world.hpp"
#include "vision/objects_file.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <set>
#include <stdexcept>

namespace lookout::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDoorGap = 1.0;    // metres of wall left out for a doorway
constexpr double kDoorWidth = 0.9;  // the door's `width` in the file
constexpr double kMaxViewDistance = 4.0;
constexpr double kMinTiltDeg = -28.0;  // the head reaches -30; two degrees of margin

// std::mt19937 is the same sequence everywhere; the draws on it are integer arithmetic written
// here (the standard's distributions may differ between libraries).
class Rng {
 public:
  explicit Rng(std::uint32_t seed) : g_(seed) {}
  int integer(int lo, int hi) {  // inclusive
    const std::uint32_t span = static_cast<std::uint32_t>(hi - lo) + 1u;
    return lo + static_cast<int>(g_() % span);
  }
  // A length in whole centimetres in [lo, hi].
  double metres(double lo, double hi) {
    return integer(static_cast<int>(std::lround(lo * 100)),
                   static_cast<int>(std::lround(hi * 100))) /
           100.0;
  }
  bool chance(int percent) { return integer(0, 99) < percent; }
  template <class T>
  void shuffle(std::vector<T>& v) {
    for (std::size_t i = v.size(); i > 1; --i)
      std::swap(v[i - 1], v[static_cast<std::size_t>(integer(0, static_cast<int>(i) - 1))]);
  }

 private:
  std::mt19937 g_;
};

struct Photo {
  const char* file;
  int width_px;
  int height_px;
  // The part of the photo the object's face shows, x, y, w, h (w = 0: all of it).
  std::array<int, 4> crop{0, 0, 0, 0};
  int face_width_px() const { return crop[2] > 0 ? crop[2] : width_px; }
  int face_height_px() const { return crop[2] > 0 ? crop[3] : height_px; }
  std::vector<int> crop_list() const {
    return crop[2] > 0 ? std::vector<int>(crop.begin(), crop.end()) : std::vector<int>{};
  }
};

// An object kind of the pool: the photo the world renders and, for an appearance pair, another
// photo of the same scene.
struct Kind {
  const char* name;
  Photo photo;
  std::optional<Photo> partner;
};

// Textured opencv-doc photos, none of them a vision background (graf1, leuvenA, messi5, stuff)
// nor another view of one (graf3, leuvenB).
const std::vector<Kind>& object_kinds() {
  static const std::vector<Kind> kinds = {
      {"starry_night", {"starry_night.jpg", 752, 600}, std::nullopt},
      {"carton", {"box.png", 324, 223}, std::nullopt},
      {"baboon", {"baboon.jpg", 512, 512}, std::nullopt},
      {"fruits", {"fruits.jpg", 512, 480}, std::nullopt},
      {"ml_chart", {"ml.png", 308, 380}, std::nullopt},
      {"board", {"board.jpg", 640, 480}, std::nullopt},
      {"happy_fish", {"HappyFish.jpg", 259, 194}, std::nullopt},
      {"butterfly", {"butterfly.jpg", 493, 356}, std::nullopt},
      {"smarties", {"smarties.png", 413, 356}, std::nullopt},
      {"squirrel", {"squirrel_cls.jpg", 535, 426}, std::nullopt},
      {"cards", {"cards.png", 640, 480}, std::nullopt},
      {"sudoku", {"sudoku.png", 558, 563}, std::nullopt},
      {"chicky", {"chicky_512.png", 512, 512}, std::nullopt},
      // Refused as appearance pairs, so single photos: no homography maps aero1 onto aero3 (5 of
      // 47 SIFT matches on one plane), nor Blender_Suzanne1 onto Blender_Suzanne2 (the head seen
      // from another side, 1.7 times closer), so no crop of the second shows what the first does,
      // and the object's size would not be the trained photo's.
      {"aero", {"aero1.jpg", 640, 480}, std::nullopt},
      {"suzanne", {"Blender_Suzanne1.jpg", 640, 480}, std::nullopt},
      // Appearance pairs: two photos of one scene, each cropped to the extent both show, so the
      // object's width x height is the trained photo's crop as it is the rendered one's. The
      // crops come from a RANSAC homography of SIFT matches from the first photo to the second
      // (the first's part inside the second's frame mapped back, the second's crop the mean
      // edges of the first crop mapped): its corners land within 1-3% of the trained crop's,
      // which tests/sim/world_generator_test.cpp checks by matching the crops again.
      {"rubberwhale",
       {"rubberwhale1.png", 584, 388, {0, 0, 584, 387}},
       Photo{"rubberwhale2.png", 584, 388, {1, 0, 582, 387}}},
      {"aloe",
       {"aloeL.jpg", 1282, 1110, {70, 0, 1212, 1106}},
       Photo{"aloeR.jpg", 1282, 1110, {12, 1, 1217, 1108}}},
      {"basketball",
       {"basketball1.png", 640, 480, {3, 6, 624, 474}},
       Photo{"basketball2.png", 640, 480, {3, 0, 626, 477}}},
  };
  return kinds;
}

// Clutter: posters and shelf fronts. Disjoint from the objects' photos; the backgrounds are
// welcome here (they are what a room looks like without the objects).
const std::vector<Photo>& clutter_photos() {
  static const std::vector<Photo> photos = {{"building.jpg", 868, 600},
                                            {"home.jpg", 512, 384},
                                            {"left.jpg", 612, 459},
                                            {"right.jpg", 612, 459},
                                            {"graf1.png", 800, 640},
                                            {"graf3.png", 800, 640},
                                            {"leuvenA.jpg", 751, 563},
                                            {"leuvenB.jpg", 751, 563},
                                            {"messi5.jpg", 548, 342},
                                            {"stuff.jpg", 640, 480},
                                            {"blox.jpg", 256, 256},
                                            {"text_motion.jpg", 588, 365},
                                            {"licenseplate_motion.jpg", 600, 482}};
  return photos;
}

using Color = std::array<int, 3>;

struct Piece {  // furniture or poster
  std::string id;
  std::string kind;  // table, shelf, counter, cabinet, poster
  Box box;
  int yaw_deg = 0;
  std::string texture;
  Color color{0, 0, 0};
  bool wall_backed = true;
  int room = 0;
  bool support() const { return kind != "poster"; }
};

struct Obj {
  std::string name;
  Box box;
  int yaw_deg = 0;
  std::string texture;
  std::vector<int> texture_crop;  // empty: the whole photo
};

struct WallSeg {
  std::string id;
  Eigen::Vector2d a, b;
  Color color;
};

struct Node {
  int id = 0;
  Eigen::Vector2d p{0, 0};
  bool door = false;
  int room = -1;  // -1 for door nodes
  std::array<int, 2> door_rooms{-1, -1};
};

struct Layout {
  std::vector<GeneratedRoom> rooms;
  std::vector<WallSeg> walls;
  std::vector<Piece> pieces;
  std::vector<Node> nodes;
  std::vector<std::pair<int, int>> edges;  // indices into nodes
  std::vector<Obj> objects;
  double ceiling = 2.6;
  Color floor{0, 0, 0}, ceiling_color{0, 0, 0};
};

Box make_box(const Eigen::Vector2d& p, double z, int yaw_deg, double width, double depth,
             double height) {
  Box b;
  b.position = {p.x(), p.y(), z};
  b.yaw = yaw_deg * kPi / 180.0;
  b.width = width;
  b.depth = depth;
  b.height = height;
  return b;
}

Box inflated(Box b, double margin) {
  b.width += 2 * margin;
  b.depth += 2 * margin;
  return b;
}

double polygon_distance(const Eigen::Vector2d& p, const std::vector<Eigen::Vector2d>& poly) {
  if (point_in_polygon(p, poly)) return 0.0;
  double d = std::numeric_limits<double>::max();
  for (std::size_t i = 0; i < poly.size(); ++i)
    d = std::min(d, point_segment_distance(p, poly[i], poly[(i + 1) % poly.size()]));
  return d;
}

// Distance between segment ab and a polygon (0 when they meet).
double segment_polygon_distance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                                const std::vector<Eigen::Vector2d>& poly) {
  if (segment_intersects_polygon(a, b, poly)) return 0.0;
  double d = std::min(polygon_distance(a, poly), polygon_distance(b, poly));
  for (const auto& v : poly) d = std::min(d, point_segment_distance(v, a, b));
  return d;
}

bool inside_rect(const std::vector<Eigen::Vector2d>& poly, const GeneratedRoom& r, double inset) {
  for (const auto& v : poly) {
    if (v.x() < r.min.x() + inset || v.x() > r.max.x() - inset || v.y() < r.min.y() + inset ||
        v.y() > r.max.y() - inset)
      return false;
  }
  return true;
}

bool point_in_box(const Eigen::Vector3d& p, const Box& b) {
  if (p.z() < b.position.z() || p.z() > b.position.z() + b.height) return false;
  const Eigen::Vector2d f = b.forward();
  const Eigen::Vector2d l(-f.y(), f.x());
  const Eigen::Vector2d d = p.head<2>() - b.position.head<2>();
  return std::abs(d.dot(f)) <= b.depth / 2 && std::abs(d.dot(l)) <= b.width / 2;
}

bool crosses_wall(const Layout& w, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return std::any_of(w.walls.begin(), w.walls.end(),
                     [&](const WallSeg& s) { return segments_intersect(a, b, s.a, s.b); });
}

// Floor furniture (not posters) clearance of the segment ab.
double furniture_clearance(const Layout& w, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  double d = std::numeric_limits<double>::max();
  for (const auto& p : w.pieces) {
    if (p.support()) d = std::min(d, segment_polygon_distance(a, b, p.box.footprint()));
  }
  return d;
}

bool edge_clear(const Layout& w, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return !crosses_wall(w, a, b) && furniture_clearance(w, a, b) >= 0.3;
}

// Whether a camera at `node` sees the centre of object `index`'s front face: within range, tilt
// and viewing angle, no wall, furniture or other object in between.
bool coverable_from(const Layout& w, std::size_t index, const Eigen::Vector2d& node) {
  const Obj& o = w.objects[index];
  const double cam_h = CameraOptions{}.mount_height;
  const FaceView v = front_face_view(o.box, {node.x(), node.y(), cam_h});
  const double d = v.horizontal_distance;
  if (d < 0.8 || d > kMaxViewDistance) return false;
  if (!v.within_view_angle()) return false;
  if (v.elevation < kMinTiltDeg * kPi / 180.0) return false;
  if (crosses_wall(w, node, v.centre.head<2>())) return false;
  const Eigen::Vector3d from(node.x(), node.y(), cam_h);
  const Eigen::Vector3d& to = v.centre;
  const double len = (to - from).norm();
  for (double t = 0.0; t < len - 0.02; t += 0.02) {
    const Eigen::Vector3d q = from + (to - from) * (t / len);
    for (const auto& p : w.pieces) {
      if (point_in_box(q, p.box)) return false;
    }
    for (std::size_t j = 0; j < w.objects.size(); ++j) {
      if (j != index && point_in_box(q, w.objects[j].box)) return false;
    }
  }
  return true;
}

bool coverable(const Layout& w, std::size_t index) {
  return std::any_of(w.nodes.begin(), w.nodes.end(),
                     [&](const Node& n) { return coverable_from(w, index, n.p); });
}

Color wood(Rng& rng) {
  return {rng.integer(110, 170), rng.integer(80, 120), rng.integer(50, 85)};
}
Color light(Rng& rng) {
  const int g = rng.integer(185, 230);
  return {g + rng.integer(-8, 8), g + rng.integer(-8, 8), g + rng.integer(-8, 8)};
}

// The room's four sides: the inward yaw (degrees) and the point on the wall at `along`.
struct Side {
  int inward_deg;
  Eigen::Vector2d origin, dir;  // the wall runs origin + s * dir, s in [0, length]
  double length;
};
std::array<Side, 4> sides(const GeneratedRoom& r) {
  const double w = r.max.x() - r.min.x(), h = r.max.y() - r.min.y();
  return {Side{90, r.min, {1, 0}, w}, Side{180, {r.max.x(), r.min.y()}, {0, 1}, h},
          Side{-90, {r.min.x(), r.max.y()}, {1, 0}, w}, Side{0, r.min, {0, 1}, h}};
}

Eigen::Vector2d inward(int deg) {
  return {std::round(std::cos(deg * kPi / 180.0)), std::round(std::sin(deg * kPi / 180.0))};
}

bool far_from_doors(const Layout& w, const std::vector<Eigen::Vector2d>& poly, double clearance) {
  for (const auto& n : w.nodes) {
    if (n.door && polygon_distance(n.p, poly) < clearance) return false;
  }
  return true;
}

void furnish_room(Layout& w, int room, Rng& rng, std::size_t& clutter_next,
                  const std::vector<Photo>& clutter) {
  const GeneratedRoom& r = w.rooms[static_cast<std::size_t>(room)];
  const auto room_sides = sides(r);
  const double area = (r.max.x() - r.min.x()) * (r.max.y() - r.min.y());
  const int wall_pieces = rng.integer(2, 3) + (area > 20 ? 1 : 0);
  auto next_clutter = [&]() -> const Photo& { return clutter[clutter_next++ % clutter.size()]; };
  auto overlaps = [&](const Box& b, double margin) {
    for (const auto& p : w.pieces) {
      if (boxes_intersect(inflated(b, margin), inflated(p.box, margin), 0.0)) return true;
    }
    return false;
  };
  int count = 0;
  for (int i = 0; i < wall_pieces; ++i) {
    for (int attempt = 0; attempt < 30; ++attempt) {
      Piece p;
      p.room = room;
      const int type = rng.integer(0, 3);
      double width = 0, depth = 0, height = 0;
      if (type == 0) {
        p.kind = "table";
        width = rng.metres(1.2, 1.8), depth = rng.metres(0.7, 0.9), height = rng.metres(0.72, 0.78);
        p.color = wood(rng);
      } else if (type == 1) {
        p.kind = "shelf";
        width = rng.metres(0.8, 1.4), depth = rng.metres(0.35, 0.45), height = rng.metres(0.9, 1.4);
        p.color = wood(rng);
        if (rng.chance(50)) p.texture = next_clutter().file;
      } else if (type == 2) {
        p.kind = "counter";
        width = rng.metres(1.4, 2.4), depth = rng.metres(0.55, 0.65),
        height = rng.metres(0.88, 0.94);
        p.color = light(rng);
      } else {
        p.kind = "cabinet";
        width = rng.metres(0.5, 0.9), depth = rng.metres(0.45, 0.6), height = rng.metres(0.7, 1.2);
        p.color = rng.chance(50) ? wood(rng) : light(rng);
      }
      const Side& s = room_sides[static_cast<std::size_t>(rng.integer(0, 3))];
      if (s.length < width + 0.2) continue;
      const double along = rng.metres(0.05 + width / 2, s.length - 0.05 - width / 2);
      const Eigen::Vector2d c =
          s.origin + s.dir * along + inward(s.inward_deg) * (0.03 + depth / 2);
      p.yaw_deg = s.inward_deg;
      p.box = make_box(c, 0.0, p.yaw_deg, width, depth, height);
      const auto fp = p.box.footprint();
      if (!inside_rect(fp, r, 0.02) || overlaps(p.box, 0.1) || !far_from_doors(w, fp, 1.1))
        continue;
      p.id = p.kind + std::to_string(w.pieces.size() + 1);
      w.pieces.push_back(p);
      ++count;
      break;
    }
  }
  // A table in the middle of a large enough room.
  if (std::min(r.max.x() - r.min.x(), r.max.y() - r.min.y()) >= 4.2 && rng.chance(60)) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      Piece p;
      p.room = room;
      p.kind = "table";
      p.wall_backed = false;
      const double width = rng.metres(1.0, 1.6), depth = rng.metres(0.6, 0.9);
      const double height = rng.metres(0.72, 0.78);
      p.color = wood(rng);
      p.yaw_deg = rng.integer(0, 11) * 15;
      const Eigen::Vector2d c(rng.metres(r.min.x() + 1.6, r.max.x() - 1.6),
                              rng.metres(r.min.y() + 1.6, r.max.y() - 1.6));
      p.box = make_box(c, 0.0, p.yaw_deg, width, depth, height);
      const auto fp = p.box.footprint();
      if (!inside_rect(fp, r, 1.0) || overlaps(p.box, 0.9) || !far_from_doors(w, fp, 1.2)) continue;
      p.id = "table" + std::to_string(w.pieces.size() + 1);
      w.pieces.push_back(p);
      break;
    }
  }
  // Posters on the walls, above the furniture.
  const int posters = rng.integer(0, 2);
  for (int i = 0; i < posters; ++i) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      const Photo& photo = next_clutter();
      Piece p;
      p.room = room;
      p.kind = "poster";
      p.texture = photo.file;
      const double width = rng.metres(0.5, 0.9);
      const double height = std::round(width * photo.height_px / photo.width_px * 1000) / 1000;
      const double z = rng.metres(1.0, 1.4);
      const Side& s = room_sides[static_cast<std::size_t>(rng.integer(0, 3))];
      if (s.length < width + 0.4) continue;
      const double along = rng.metres(0.2 + width / 2, s.length - 0.2 - width / 2);
      const Eigen::Vector2d c = s.origin + s.dir * along + inward(s.inward_deg) * 0.01;
      p.yaw_deg = s.inward_deg;
      p.box = make_box(c, z, p.yaw_deg, width, 0.01, height);
      if (z + height > w.ceiling - 0.1 || overlaps(p.box, 0.05)) continue;
      bool near_door = false;
      for (const auto& n : w.nodes) {
        if (n.door && (n.p - c).norm() < width / 2 + kDoorGap / 2 + 0.15) near_door = true;
      }
      if (near_door) continue;
      p.id = "poster" + std::to_string(w.pieces.size() + 1);
      w.pieces.push_back(p);
      break;
    }
  }
  (void)count;
}

// The rooms' nodes on a lattice, nudged away from the furniture.
void place_nodes(Layout& w, int room, Rng& rng) {
  const GeneratedRoom& r = w.rooms[static_cast<std::size_t>(room)];
  const double spacing = rng.metres(1.3, 1.7);
  const double wx = r.max.x() - r.min.x(), wy = r.max.y() - r.min.y();
  const int nx = std::max(1, static_cast<int>(std::lround(wx / spacing)));
  const int ny = std::max(1, static_cast<int>(std::lround(wy / spacing)));
  const std::array<Eigen::Vector2d, 9> nudges = {
      Eigen::Vector2d{0, 0}, {0.35, 0},     {-0.35, 0},    {0, 0.35},     {0, -0.35},
      {0.35, 0.35},          {-0.35, 0.35}, {0.35, -0.35}, {-0.35, -0.35}};
  for (int j = 0; j < ny; ++j) {
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector2d base(r.min.x() + wx * (i + 0.5) / nx, r.min.y() + wy * (j + 0.5) / ny);
      for (const auto& d : nudges) {
        const Eigen::Vector2d p = base + d;
        if (p.x() < r.min.x() + 0.5 || p.x() > r.max.x() - 0.5 || p.y() < r.min.y() + 0.5 ||
            p.y() > r.max.y() - 0.5)
          continue;
        bool ok = true;
        for (const auto& piece : w.pieces) {
          if (piece.support() && polygon_distance(p, piece.box.footprint()) < 0.5) ok = false;
        }
        for (const auto& n : w.nodes) {
          if ((n.p - p).norm() < 0.6) ok = false;
        }
        if (!ok) continue;
        Node n;
        n.p = p;
        n.room = room;
        w.nodes.push_back(n);
        break;
      }
    }
  }
}

int find_set(std::vector<int>& parent, int i) {
  while (parent[static_cast<std::size_t>(i)] != i) i = parent[static_cast<std::size_t>(i)];
  return i;
}

// Edges between near nodes of a room, door nodes to the nearest node on each side, then the
// shortest clear edges that join what is still apart. False when the graph cannot be connected.
bool connect_graph(Layout& w) {
  const int n = static_cast<int>(w.nodes.size());
  auto has_edge = [&](int a, int b) {
    return std::any_of(w.edges.begin(), w.edges.end(), [&](const auto& e) {
      return (e.first == a && e.second == b) || (e.first == b && e.second == a);
    });
  };
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      const Node &na = w.nodes[static_cast<std::size_t>(a)],
                 &nb = w.nodes[static_cast<std::size_t>(b)];
      if (na.door || nb.door || na.room != nb.room) continue;
      if ((na.p - nb.p).norm() <= 1.95 && edge_clear(w, na.p, nb.p)) w.edges.emplace_back(a, b);
    }
  }
  for (int d = 0; d < n; ++d) {
    const Node& door = w.nodes[static_cast<std::size_t>(d)];
    if (!door.door) continue;
    for (int room : door.door_rooms) {
      int best = -1;
      double best_d = std::numeric_limits<double>::max();
      for (int b = 0; b < n; ++b) {
        const Node& nb = w.nodes[static_cast<std::size_t>(b)];
        if (nb.door || nb.room != room) continue;
        const double dist = (nb.p - door.p).norm();
        if (dist < best_d && edge_clear(w, door.p, nb.p)) best = b, best_d = dist;
      }
      if (best < 0) return false;
      w.edges.emplace_back(d, best);
    }
  }
  std::vector<int> parent(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) parent[static_cast<std::size_t>(i)] = i;
  for (const auto& [a, b] : w.edges)
    parent[static_cast<std::size_t>(find_set(parent, a))] = find_set(parent, b);
  for (;;) {
    int best_a = -1, best_b = -1;
    double best_d = std::numeric_limits<double>::max();
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        if (find_set(parent, a) == find_set(parent, b) || has_edge(a, b)) continue;
        const Node &na = w.nodes[static_cast<std::size_t>(a)],
                   &nb = w.nodes[static_cast<std::size_t>(b)];
        if (na.door || nb.door || na.room != nb.room) continue;  // rooms meet at doors only
        const double dist = (na.p - nb.p).norm();
        if (dist < best_d && edge_clear(w, na.p, nb.p)) best_a = a, best_b = b, best_d = dist;
      }
    }
    if (best_a < 0) break;
    w.edges.emplace_back(best_a, best_b);
    parent[static_cast<std::size_t>(find_set(parent, best_a))] = find_set(parent, best_b);
  }
  for (int i = 1; i < n; ++i) {
    if (find_set(parent, i) != find_set(parent, 0)) return false;
  }
  return true;
}

struct Chosen {
  const Kind* kind;
  bool trained_from_partner;
};

// Places object `o` in `room`, on the floor or on a piece of furniture; false when it did not fit.
bool place_object(Layout& w, Obj o, const Photo& photo, int room, Rng& rng) {
  const GeneratedRoom& r = w.rooms[static_cast<std::size_t>(room)];
  std::vector<std::size_t> supports;
  for (std::size_t i = 0; i < w.pieces.size(); ++i) {
    if (w.pieces[i].support() && w.pieces[i].room == room) supports.push_back(i);
  }
  const bool on_floor = supports.empty() || rng.chance(40);
  const double aspect = static_cast<double>(photo.face_width_px()) / photo.face_height_px();
  const double longest = on_floor ? rng.metres(0.30, 0.60) : rng.metres(0.12, 0.32);
  const double width = std::round((aspect >= 1 ? longest : longest * aspect) * 1000) / 1000;
  const double height = std::round((aspect >= 1 ? longest / aspect : longest) * 1000) / 1000;
  double depth = on_floor ? rng.metres(0.10, 0.40) : rng.metres(0.02, 0.18);
  const double radius = 0.5 * std::hypot(width, depth);
  auto collides = [&](const Box& b) {
    for (const auto& p : w.pieces) {
      if (boxes_intersect(inflated(b, 0.03), p.box, 0.001)) return true;
    }
    for (const auto& other : w.objects) {
      if (boxes_intersect(inflated(b, 0.03), inflated(other.box, 0.03), 0.0)) return true;
    }
    return false;
  };
  if (on_floor) {
    bool fits = false;
    for (int tries = 0; tries < 8 && !fits; ++tries) {
      const auto room_sides = sides(r);
      const Side& s = room_sides[static_cast<std::size_t>(rng.integer(0, 3))];
      const double along = rng.metres(0.4, s.length - 0.4);
      const double off = radius + rng.metres(0.05, 0.30);
      const Eigen::Vector2d c = s.origin + s.dir * along + inward(s.inward_deg) * off;
      o.yaw_deg = s.inward_deg + rng.integer(-45, 45);
      o.box = make_box(c, 0.0, o.yaw_deg, width, depth, height);
      const auto fp = o.box.footprint();
      if (!inside_rect(fp, r, 0.03) || collides(o.box) || !far_from_doors(w, fp, 1.0)) continue;
      const bool near_node = std::any_of(w.nodes.begin(), w.nodes.end(), [&](const Node& n) {
        return polygon_distance(n.p, fp) < 0.5;
      });
      const bool near_edge = std::any_of(w.edges.begin(), w.edges.end(), [&](const auto& e) {
        return segment_polygon_distance(w.nodes[static_cast<std::size_t>(e.first)].p,
                                        w.nodes[static_cast<std::size_t>(e.second)].p, fp) < 0.3;
      });
      if (near_node || near_edge) continue;
      fits = true;
    }
    if (!fits) return false;
  } else {
    const Piece& p = w.pieces[supports[static_cast<std::size_t>(
        rng.integer(0, static_cast<int>(supports.size()) - 1))]];
    depth = std::min(depth, std::max(0.02, p.box.depth - 0.1));
    o.yaw_deg = p.wall_backed ? p.yaw_deg + rng.integer(-60, 60) : rng.integer(0, 71) * 5;
    const double rad = 0.5 * std::hypot(width, depth);
    const double du = p.box.width / 2 - rad - 0.02, dv = p.box.depth / 2 - rad - 0.02;
    if (du < 0 || dv < 0) return false;
    const Eigen::Vector2d f = p.box.forward();
    const Eigen::Vector2d l(-f.y(), f.x());
    const Eigen::Vector2d c =
        p.box.position.head<2>() + l * rng.metres(-du, du) + f * rng.metres(-dv, dv);
    o.box = make_box(c, p.box.height, o.yaw_deg, width, depth, height);
    if (o.box.position.z() + height > w.ceiling - 0.05 || collides(o.box)) return false;
  }
  o.texture = photo.file;
  o.texture_crop = photo.crop_list();
  w.objects.push_back(o);
  if (!coverable(w, w.objects.size() - 1)) {
    w.objects.pop_back();
    return false;
  }
  return true;
}

std::string num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  std::string s = buf;
  while (!s.empty() && s.back() == '0') s.pop_back();
  if (!s.empty() && s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}

void emit_color(YAML::Emitter& out, const Color& c) {
  out << YAML::Key << "color" << YAML::Value << YAML::Flow << YAML::BeginSeq << c[0] << c[1] << c[2]
      << YAML::EndSeq;
}

void emit_box(YAML::Emitter& out, const Box& b, int yaw_deg) {
  out << YAML::Key << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq
      << num(b.position.x()) << num(b.position.y()) << num(b.position.z()) << YAML::EndSeq;
  out << YAML::Key << "yaw_deg" << YAML::Value << yaw_deg;
  out << YAML::Key << "width" << YAML::Value << num(b.width);
  out << YAML::Key << "depth" << YAML::Value << num(b.depth);
  out << YAML::Key << "height" << YAML::Value << num(b.height);
}

std::string emit_world(const Layout& w, std::uint32_t seed, const GeneratorOptions& options) {
  YAML::Emitter out;
  out << YAML::BeginMap;
  out << YAML::Key << "name" << YAML::Value << "generated_" + std::to_string(seed);
  out << YAML::Key << "texture_dir" << YAML::Value << options.photo_dir;
  out << YAML::Key << "objects_file" << YAML::Value << options.objects_file;
  out << YAML::Key << "floor" << YAML::Value << YAML::Flow << YAML::BeginMap;
  emit_color(out, w.floor);
  out << YAML::EndMap;
  out << YAML::Key << "ceiling" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key
      << "height" << YAML::Value << num(w.ceiling);
  emit_color(out, w.ceiling_color);
  out << YAML::EndMap;
  out << YAML::Key << "walls" << YAML::Value << YAML::BeginSeq;
  for (const auto& s : w.walls) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << s.id;
    out << YAML::Key << "from" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(s.a.x())
        << num(s.a.y()) << YAML::EndSeq;
    out << YAML::Key << "to" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(s.b.x())
        << num(s.b.y()) << YAML::EndSeq;
    out << YAML::Key << "height" << YAML::Value << num(w.ceiling);
    emit_color(out, s.color);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "furniture" << YAML::Value << YAML::BeginSeq;
  for (const auto& p : w.pieces) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << p.id;
    emit_box(out, p.box, p.yaw_deg);
    if (!p.texture.empty()) out << YAML::Key << "texture" << YAML::Value << p.texture;
    if (p.kind != "poster") emit_color(out, p.color);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "doors" << YAML::Value << YAML::BeginSeq;
  for (const auto& n : w.nodes) {
    if (!n.door) continue;
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value
        << "door" + std::to_string(n.id) << YAML::Key << "node" << YAML::Value << n.id << YAML::Key
        << "width" << YAML::Value << num(kDoorWidth) << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "nodes" << YAML::Value << YAML::BeginSeq;
  for (const auto& n : w.nodes) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "id" << YAML::Value << n.id << YAML::Key
        << "position" << YAML::Value << YAML::Flow << YAML::BeginSeq << num(n.p.x()) << num(n.p.y())
        << YAML::EndSeq;
    if (n.door) out << YAML::Key << "door" << YAML::Value << true;
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "edges" << YAML::Value << YAML::Flow << YAML::BeginSeq;
  for (const auto& [a, b] : w.edges) {
    out << YAML::Flow << YAML::BeginSeq << w.nodes[static_cast<std::size_t>(a)].id
        << w.nodes[static_cast<std::size_t>(b)].id << YAML::EndSeq;
  }
  out << YAML::EndSeq;
  out << YAML::Key << "objects" << YAML::Value << YAML::BeginSeq;
  for (const auto& o : w.objects) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "name" << YAML::Value << o.name << YAML::Key
        << "texture" << YAML::Value << o.texture;
    if (!o.texture_crop.empty()) {
      out << YAML::Key << "texture_crop" << YAML::Value << YAML::Flow << o.texture_crop;
    }
    emit_box(out, o.box, o.yaw_deg);
    out << YAML::EndMap;
  }
  out << YAML::EndSeq;
  int start = 0;
  for (const auto& n : w.nodes) {
    if (!n.door) {
      start = n.id;
      break;
    }
  }
  out << YAML::Key << "start" << YAML::Value << YAML::Flow << YAML::BeginMap << YAML::Key << "node"
      << YAML::Value << start << YAML::Key << "yaw_deg" << YAML::Value << 0 << YAML::EndMap;
  out << YAML::EndMap;
  if (!out.good()) throw std::logic_error("world generator: " + out.GetLastError());
  return out.c_str();
}

// One attempt at the whole world; nullopt when some part did not fit (the caller draws again).
std::optional<Layout> try_layout(Rng& rng, int rooms, const std::vector<Chosen>& placed) {
  Layout w;
  w.ceiling = rng.metres(2.5, 2.8);
  w.floor = {rng.integer(100, 150), rng.integer(90, 130), rng.integer(70, 110)};
  w.ceiling_color = light(rng);
  // The grid: `cols` columns, rooms filled row by row.
  std::vector<int> layouts;
  for (int c = 1; c <= rooms; ++c) {
    const int rows = (rooms + c - 1) / c;
    if (c <= 4 && rows <= 3 && c * rows - rooms < c) layouts.push_back(c);
  }
  const int cols =
      layouts[static_cast<std::size_t>(rng.integer(0, static_cast<int>(layouts.size()) - 1))];
  const int rows = (rooms + cols - 1) / cols;
  std::vector<double> xs{0.0}, ys{0.0};
  for (int c = 0; c < cols; ++c) xs.push_back(xs.back() + rng.metres(3.5, 6.0));
  for (int r = 0; r < rows; ++r) ys.push_back(ys.back() + rng.metres(3.2, 5.5));
  auto in = [&](int c, int r) {
    return c >= 0 && r >= 0 && c < cols && r < rows && r * cols + c < rooms;
  };
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!in(c, r)) continue;
      w.rooms.push_back(
          {"room" + std::to_string(w.rooms.size() + 1),
           {xs[static_cast<std::size_t>(c)], ys[static_cast<std::size_t>(r)]},
           {xs[static_cast<std::size_t>(c) + 1], ys[static_cast<std::size_t>(r) + 1]}});
    }
  }
  // Doors: along the first row, up from every room above it, and now and then sideways above.
  struct DoorAt {
    int c, r;       // the room right of / above the shared wall
    bool vertical;  // the wall is x = xs[c] (between (c-1, r) and (c, r)); else y = ys[r]
    double at;      // coordinate along the wall
  };
  std::vector<DoorAt> doors;
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!in(c, r)) continue;
      const double h = ys[static_cast<std::size_t>(r) + 1] - ys[static_cast<std::size_t>(r)];
      const double wd = xs[static_cast<std::size_t>(c) + 1] - xs[static_cast<std::size_t>(c)];
      if (in(c - 1, r) && (r == 0 || rng.chance(40)))
        doors.push_back({c, r, true,
                         rng.metres(ys[static_cast<std::size_t>(r)] + 0.9,
                                    ys[static_cast<std::size_t>(r)] + h - 0.9)});
      if (in(c, r - 1))
        doors.push_back({c, r, false,
                         rng.metres(xs[static_cast<std::size_t>(c)] + 0.9,
                                    xs[static_cast<std::size_t>(c)] + wd - 0.9)});
    }
  }
  auto room_index = [&](int c, int r) { return r * cols + c; };  // rooms fill row by row
  int next_id = 1;
  for (const auto& d : doors) {
    Node n;
    n.id = next_id++;
    n.door = true;
    n.p = d.vertical ? Eigen::Vector2d(xs[static_cast<std::size_t>(d.c)], d.at)
                     : Eigen::Vector2d(d.at, ys[static_cast<std::size_t>(d.r)]);
    n.door_rooms = {room_index(d.c, d.r),
                    d.vertical ? room_index(d.c - 1, d.r) : room_index(d.c, d.r - 1)};
    w.nodes.push_back(n);
  }
  // Walls: every grid line piece with a room on at least one side, split at its doorway.
  auto add_wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    w.walls.push_back({"wall" + std::to_string(w.walls.size() + 1), a, b, light(rng)});
  };
  for (int c = 0; c <= cols; ++c) {
    for (int r = 0; r < rows; ++r) {
      if (!in(c - 1, r) && !in(c, r)) continue;
      const Eigen::Vector2d a(xs[static_cast<std::size_t>(c)], ys[static_cast<std::size_t>(r)]);
      const Eigen::Vector2d b(xs[static_cast<std::size_t>(c)], ys[static_cast<std::size_t>(r) + 1]);
      const auto door = std::find_if(doors.begin(), doors.end(), [&](const DoorAt& d) {
        return d.vertical && d.c == c && d.r == r;
      });
      if (door == doors.end()) {
        add_wall(a, b);
      } else {
        add_wall(a, {a.x(), door->at - kDoorGap / 2});
        add_wall({a.x(), door->at + kDoorGap / 2}, b);
      }
    }
  }
  for (int r = 0; r <= rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!in(c, r - 1) && !in(c, r)) continue;
      const Eigen::Vector2d a(xs[static_cast<std::size_t>(c)], ys[static_cast<std::size_t>(r)]);
      const Eigen::Vector2d b(xs[static_cast<std::size_t>(c) + 1], ys[static_cast<std::size_t>(r)]);
      const auto door = std::find_if(doors.begin(), doors.end(), [&](const DoorAt& d) {
        return !d.vertical && d.c == c && d.r == r;
      });
      if (door == doors.end()) {
        add_wall(a, b);
      } else {
        add_wall(a, {door->at - kDoorGap / 2, a.y()});
        add_wall({door->at + kDoorGap / 2, a.y()}, b);
      }
    }
  }
  std::vector<Photo> clutter = clutter_photos();
  rng.shuffle(clutter);
  std::size_t clutter_next = 0;
  for (int room = 0; room < rooms; ++room) furnish_room(w, room, rng, clutter_next, clutter);
  for (int room = 0; room < rooms; ++room) place_nodes(w, room, rng);
  for (int room = 0; room < rooms; ++room) {
    if (std::none_of(w.nodes.begin(), w.nodes.end(),
                     [&](const Node& n) { return !n.door && n.room == room; }))
      return std::nullopt;
  }
  // Room nodes after the door nodes, numbered in order.
  for (auto& n : w.nodes) {
    if (!n.door) n.id = next_id++;
  }
  if (!connect_graph(w)) return std::nullopt;
  // Objects, spread over the rooms in turn.
  std::vector<int> order(static_cast<std::size_t>(rooms));
  for (int i = 0; i < rooms; ++i) order[static_cast<std::size_t>(i)] = i;
  rng.shuffle(order);
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Kind& k = *placed[i].kind;
    Obj o;
    o.name = k.name;
    bool ok = false;
    for (int attempt = 0; attempt < 60 && !ok; ++attempt) {
      const int room = attempt < 30 ? order[i % order.size()] : rng.integer(0, rooms - 1);
      ok = place_object(w, o, k.photo, room, rng);
    }
    if (!ok) return std::nullopt;
  }
  // Objects placed later may hide earlier ones.
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    if (!coverable(w, i)) return std::nullopt;
  }
  return w;
}

// A building (issue 25): branch corridors off a spine corridor, offices on both sides of each
// branch, a doorway from each office to its corridor, corridors cut into segments by doorways
// (fire doors) so each segment is a room of the graph. Each office is furnished and given its
// nodes on its own (with only its own doors), so the work grows linearly with the rooms.
// Pair heights are shared by all branches so back-to-back offices share their walls exactly.
std::optional<Layout> try_building(Rng& rng, int offices, const std::vector<Chosen>& placed) {
  constexpr double kCorridor = 2.0;
  constexpr int kPairsPerSegment = 3;
  Layout w;
  w.ceiling = rng.metres(2.6, 2.9);
  w.floor = {rng.integer(100, 150), rng.integer(90, 130), rng.integer(70, 110)};
  w.ceiling_color = light(rng);
  // Branches of `pairs` office pairs each: about square for any size.
  const int pairs = std::max(1, static_cast<int>(std::lround(std::sqrt(offices) / 2.0)));
  const int branches = (offices + 2 * pairs - 1) / (2 * pairs);
  std::vector<double> ys{kCorridor};
  for (int j = 0; j < pairs; ++j) ys.push_back(ys.back() + rng.metres(4.0, 6.0));
  struct Slot {
    GeneratedRoom rect;
    bool left;  // the corridor is on its +x side
    bool office;
  };
  std::vector<Slot> slots;
  std::vector<double> x0s{0.0};
  std::vector<GeneratedRoom> corridors;  // branch segments, then spine segments
  struct Branch {
    double xc;  // the corridor's -x side
    int segments;
  };
  std::vector<Branch> branch_list;
  int office_count = 0;
  for (int b = 0; b < branches; ++b) {
    const double x0 = x0s.back();
    const double dl = rng.metres(5.0, 6.5), dr = rng.metres(5.0, 6.5);
    const double xc = x0 + dl;
    x0s.push_back(xc + kCorridor + dr);
    int used_pairs = 0;
    for (int j = 0; j < pairs && office_count < offices; ++j) {
      ++used_pairs;
      for (int side = 0; side < 2; ++side) {
        const bool left = side == 0;
        const bool office = office_count < offices;
        if (office) ++office_count;
        const Eigen::Vector2d mn(left ? x0 : xc + kCorridor, ys[static_cast<std::size_t>(j)]);
        const Eigen::Vector2d mx(left ? xc : x0s.back(), ys[static_cast<std::size_t>(j) + 1]);
        slots.push_back({{"", mn, mx}, left, office});
      }
    }
    const int segments = (used_pairs + kPairsPerSegment - 1) / kPairsPerSegment;
    for (int s = 0; s < segments; ++s) {
      const int j1 = std::min(used_pairs, (s + 1) * kPairsPerSegment);
      corridors.push_back({"corridor" + std::to_string(corridors.size() + 1),
                           {xc, ys[static_cast<std::size_t>(s * kPairsPerSegment)]},
                           {xc + kCorridor, ys[static_cast<std::size_t>(j1)]}});
    }
    branch_list.push_back({xc, segments});
  }
  for (int b = 0; b < branches; ++b) {
    corridors.push_back({"corridor" + std::to_string(corridors.size() + 1),
                         {x0s[static_cast<std::size_t>(b)], 0.0},
                         {x0s[static_cast<std::size_t>(b) + 1], kCorridor}});
  }
  for (const auto& s : slots) {
    if (s.office)
      w.rooms.push_back({"room" + std::to_string(w.rooms.size() + 1), s.rect.min, s.rect.max});
  }
  const int first_corridor = static_cast<int>(w.rooms.size());
  for (const auto& c : corridors) w.rooms.push_back(c);
  // Walls, each once (shared walls are drawn by both sides, so keyed by their end points).
  std::set<std::array<long, 4>> drawn;
  auto add_wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    if (b.x() < a.x() || (b.x() == a.x() && b.y() < a.y())) std::swap(a, b);
    const std::array<long, 4> key{std::lround(a.x() * 1000), std::lround(a.y() * 1000),
                                  std::lround(b.x() * 1000), std::lround(b.y() * 1000)};
    if (!drawn.insert(key).second) return;
    w.walls.push_back({"wall" + std::to_string(w.walls.size() + 1), a, b, light(rng)});
  };
  // A wall from a to b with a doorway centred at `at` along it (a door node there).
  std::vector<std::array<int, 2>> door_rooms;  // per door node, the rooms it joins
  auto add_door = [&](const Eigen::Vector2d& p, int room_a, int room_b) {
    Node n;
    n.door = true;
    n.p = p;
    n.door_rooms = {room_a, room_b};
    w.nodes.push_back(n);
  };
  auto wall_with_door = [&](const Eigen::Vector2d& a, const Eigen::Vector2d& b, double at) {
    const Eigen::Vector2d dir = (b - a).normalized();
    add_wall(a, a + dir * (at - kDoorGap / 2));
    add_wall(a + dir * (at + kDoorGap / 2), b);
    return Eigen::Vector2d(a + dir * at);
  };
  auto corridor_of = [&](int branch, double y) {
    int index = 0;
    for (int b = 0; b < branch; ++b) index += branch_list[static_cast<std::size_t>(b)].segments;
    int s = 0;
    while (s + 1 < branch_list[static_cast<std::size_t>(branch)].segments &&
           y > ys[static_cast<std::size_t>((s + 1) * kPairsPerSegment)])
      ++s;
    return first_corridor + index + s;
  };
  int office = 0;
  const int slots_per_branch = 2 * pairs;
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const Slot& s = slots[i];
    const int branch = static_cast<int>(i) / slots_per_branch;
    const Eigen::Vector2d mn = s.rect.min, mx = s.rect.max;
    add_wall(mn, {mx.x(), mn.y()});
    add_wall({mn.x(), mx.y()}, mx);
    const double xs = s.left ? mn.x() : mx.x();  // the back wall
    const double xd = s.left ? mx.x() : mn.x();  // the corridor's wall
    add_wall({xs, mn.y()}, {xs, mx.y()});
    if (!s.office) {
      add_wall({xd, mn.y()}, {xd, mx.y()});
      continue;
    }
    const double at = rng.metres(0.9, (mx.y() - mn.y()) - 0.9);
    const auto p = wall_with_door({xd, mn.y()}, {xd, mx.y()}, at);
    add_door(p, office, corridor_of(branch, p.y()));
    ++office;
  }
  // Corridor segments: fire doors between them, an open end wall, the spine doorway below.
  int corridor = first_corridor;
  for (int b = 0; b < branches; ++b) {
    const Branch& br = branch_list[static_cast<std::size_t>(b)];
    for (int s = 0; s < br.segments; ++s, ++corridor) {
      const GeneratedRoom& c = w.rooms[static_cast<std::size_t>(corridor)];
      if (s + 1 < br.segments) {
        const auto p = wall_with_door({br.xc, c.max.y()}, {br.xc + kCorridor, c.max.y()}, 1.0);
        add_door(p, corridor, corridor + 1);
      } else {
        add_wall({br.xc, c.max.y()}, {br.xc + kCorridor, c.max.y()});
      }
    }
  }
  const int first_spine = corridor;
  corridor = first_corridor;
  for (int b = 0; b < branches; ++b) {
    const Branch& br = branch_list[static_cast<std::size_t>(b)];
    const double x0 = x0s[static_cast<std::size_t>(b)], x1 = x0s[static_cast<std::size_t>(b) + 1];
    const int spine = first_spine + b;
    add_wall({x0, 0.0}, {x1, 0.0});
    add_wall({x0, kCorridor}, {br.xc, kCorridor});
    add_wall({br.xc + kCorridor, kCorridor}, {x1, kCorridor});
    const auto p = wall_with_door({br.xc, kCorridor}, {br.xc + kCorridor, kCorridor}, 1.0);
    add_door(p, spine, corridor);
    corridor += br.segments;
    if (b == 0) add_wall({x0, 0.0}, {x0, kCorridor});
    if (b + 1 == branches) {
      add_wall({x1, 0.0}, {x1, kCorridor});
    } else {
      add_door(wall_with_door({x1, 0.0}, {x1, kCorridor}, 1.0), spine, spine + 1);
    }
  }
  int next_id = 1;
  for (auto& n : w.nodes) n.id = next_id++;
  const std::size_t doors = w.nodes.size();
  std::vector<std::vector<std::size_t>> doors_of(w.rooms.size());
  for (std::size_t d = 0; d < doors; ++d) {
    for (int r : w.nodes[d].door_rooms) doors_of[static_cast<std::size_t>(r)].push_back(d);
  }
  // Each room on its own: a layout of the room and its doors only, furnished, given nodes and
  // edges, then merged (indices mapped back).
  std::vector<Photo> clutter = clutter_photos();
  rng.shuffle(clutter);
  std::size_t clutter_next = 0;
  for (std::size_t r = 0; r < w.rooms.size(); ++r) {
    Layout local;
    local.ceiling = w.ceiling;
    local.rooms = {w.rooms[r]};
    std::vector<std::size_t> global;  // local node index -> w.nodes index
    for (std::size_t d : doors_of[r]) {
      Node n = w.nodes[d];
      n.door_rooms = {0, 0};
      local.nodes.push_back(n);
      global.push_back(d);
    }
    for (const auto& s : w.walls) {  // the room's own walls, for edge_clear
      const auto& q = w.rooms[r];
      auto inside = [&](const Eigen::Vector2d& p) {
        return p.x() >= q.min.x() - 0.01 && p.x() <= q.max.x() + 0.01 &&
               p.y() >= q.min.y() - 0.01 && p.y() <= q.max.y() + 0.01;
      };
      if (inside(s.a) && inside(s.b)) local.walls.push_back(s);
    }
    if (static_cast<int>(r) < first_corridor) furnish_room(local, 0, rng, clutter_next, clutter);
    place_nodes(local, 0, rng);
    if (local.nodes.size() == doors_of[r].size()) return std::nullopt;
    if (!connect_graph(local)) return std::nullopt;
    for (auto& p : local.pieces) {
      p.room = static_cast<int>(r);
      p.id = p.kind + std::to_string(w.pieces.size() + 1);
      w.pieces.push_back(p);
    }
    for (std::size_t i = doors_of[r].size(); i < local.nodes.size(); ++i) {
      Node n = local.nodes[i];
      n.room = static_cast<int>(r);
      global.push_back(w.nodes.size());
      w.nodes.push_back(n);
    }
    std::set<std::pair<std::size_t, std::size_t>> seen;
    for (const auto& [a, b] : local.edges) {
      auto e =
          std::minmax(global[static_cast<std::size_t>(a)], global[static_cast<std::size_t>(b)]);
      if (seen.insert(e).second)
        w.edges.emplace_back(static_cast<int>(e.first), static_cast<int>(e.second));
    }
  }
  for (auto& n : w.nodes) {
    if (!n.door) n.id = next_id++;
  }
  // Objects in offices drawn at random (a building has more rooms than objects).
  for (std::size_t i = 0; i < placed.size(); ++i) {
    const Kind& k = *placed[i].kind;
    Obj o;
    o.name = k.name;
    bool ok = false;
    for (int attempt = 0; attempt < 60 && !ok; ++attempt)
      ok = place_object(w, o, k.photo, rng.integer(0, offices - 1), rng);
    if (!ok) return std::nullopt;
  }
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    if (!coverable(w, i)) return std::nullopt;
  }
  return w;
}

}  // namespace

int default_generated_objects(int rooms) {
  return std::clamp(3 * rooms, kMinGeneratedObjects, kMaxGeneratedObjects);
}

std::vector<std::string> generator_object_photos() {
  std::vector<std::string> out;
  for (const auto& k : object_kinds()) {
    out.push_back(k.photo.file);
    if (k.partner) out.push_back(k.partner->file);
  }
  return out;
}

std::vector<std::string> vision_background_photos() {
  return {"graf1.png", "leuvenA.jpg", "messi5.jpg", "stuff.jpg"};
}

GeneratedWorld generate_world(std::uint32_t seed, int rooms, int objects,
                              const GeneratorOptions& options) {
  if (rooms < kMinGeneratedRooms || rooms > kMaxGeneratedRooms)
    throw std::invalid_argument("rooms: " + std::to_string(rooms) + " is not in [" +
                                std::to_string(kMinGeneratedRooms) + ", " +
                                std::to_string(kMaxGeneratedRooms) + "]");
  if (objects < kMinGeneratedObjects || objects > kMaxGeneratedObjects)
    throw std::invalid_argument("objects: " + std::to_string(objects) + " is not in [" +
                                std::to_string(kMinGeneratedObjects) + ", " +
                                std::to_string(kMaxGeneratedObjects) + "]");
  Rng rng(seed);
  // The objects: about a third from appearance pairs, the rest single photos, then one or two
  // absent ones from what is left.
  std::vector<const Kind*> singles, pairs;
  for (const auto& k : object_kinds()) (k.partner ? pairs : singles).push_back(&k);
  rng.shuffle(singles);
  rng.shuffle(pairs);
  const std::size_t n_pairs = std::min(pairs.size(), static_cast<std::size_t>((objects + 2) / 3));
  const std::size_t n_singles = static_cast<std::size_t>(objects) - n_pairs;
  std::vector<Chosen> placed;
  for (std::size_t i = 0; i < n_pairs; ++i) placed.push_back({pairs[i], true});
  for (std::size_t i = 0; i < n_singles; ++i) placed.push_back({singles[i], false});
  rng.shuffle(placed);
  std::vector<const Kind*> rest(singles.begin() + static_cast<std::ptrdiff_t>(n_singles),
                                singles.end());
  rest.insert(rest.end(), pairs.begin() + static_cast<std::ptrdiff_t>(n_pairs), pairs.end());
  rng.shuffle(rest);
  const std::size_t n_absent = std::min(rest.size(), static_cast<std::size_t>(rng.integer(1, 2)));

  const bool building = options.building || rooms > kMaxGridRooms;
  std::optional<Layout> layout;
  for (int attempt = 0; attempt < 200 && !layout; ++attempt)
    layout = building ? try_building(rng, rooms, placed) : try_layout(rng, rooms, placed);
  if (!layout)
    throw std::runtime_error("world generator: seed " + std::to_string(seed) +
                             " found no layout that fits");

  GeneratedWorld out;
  out.rooms.assign(layout->rooms.begin(), layout->rooms.begin() + rooms);
  out.corridors.assign(layout->rooms.begin() + rooms, layout->rooms.end());
  const bool flag = options.building && rooms <= kMaxGridRooms;
  out.world_yaml = "# Generated by `lookout world generate --seed " + std::to_string(seed) +
                   " --rooms " + std::to_string(rooms) + " --objects " + std::to_string(objects) +
                   (flag ? " --building" : "") + "` (docs/world_format.md, Generated worlds).\n" +
                   emit_world(*layout, seed, options) + "\n";
  std::vector<vision::ObjectEntry> entries;
  const std::string dir = options.photo_dir + "/";
  for (const auto& o : layout->objects) {
    const auto c = std::find_if(placed.begin(), placed.end(),
                                [&](const Chosen& ch) { return o.name == ch.kind->name; });
    const Photo& train = c->trained_from_partner ? *c->kind->partner : c->kind->photo;
    out.placed.push_back(o.name);
    if (c->trained_from_partner) out.appearance_changed.push_back(o.name);
    entries.push_back({o.name,
                       o.box.width,
                       o.box.height,
                       o.box.depth,
                       true,
                       {{dir + train.file, train.crop_list()}}});
  }
  for (std::size_t i = 0; i < n_absent; ++i) {
    const Kind& k = *rest[i];
    const double aspect = static_cast<double>(k.photo.face_width_px()) / k.photo.face_height_px();
    const double longest = rng.metres(0.15, 0.35);
    const double width = std::round((aspect >= 1 ? longest : longest * aspect) * 1000) / 1000;
    const double height = std::round((aspect >= 1 ? longest / aspect : longest) * 1000) / 1000;
    out.absent.push_back(k.name);
    entries.push_back({k.name,
                       width,
                       height,
                       rng.metres(0.03, 0.15),
                       true,
                       {{dir + k.photo.file, k.photo.crop_list()}}});
  }
  std::string header = "# The objects file of generated world " + std::to_string(seed) +
                       " (lookout world generate). Absent (in no room; never to be reported):";
  for (const auto& a : out.absent) header += " " + a;
  header += ".\n# Trained from another photo than the world renders:";
  for (const auto& a : out.appearance_changed) header += " " + a;
  out.objects_yaml = header + ".\n" + vision::write_objects_file(entries);
  return out;
}

std::filesystem::path write_generated_world(const GeneratedWorld& world,
                                            const std::filesystem::path& world_file,
                                            const GeneratorOptions& options) {
  const std::filesystem::path objects_file = world_file.parent_path() / options.objects_file;
  for (const auto& [path, text] :
       {std::pair{world_file, &world.world_yaml}, std::pair{objects_file, &world.objects_yaml}}) {
    std::ofstream out(path);
    out << *text;
    if (!out.flush()) throw std::runtime_error("cannot write " + path.string());
  }
  return objects_file;
}

}  // namespace lookout::sim
