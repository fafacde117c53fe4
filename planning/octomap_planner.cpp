#include "planning/octomap_planner.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <fstream>
#include <map>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>
#include <tuple>

namespace lookout::planning {
namespace {

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// Walks a .bt payload as OctoMap's binary writer lays it out: per inner node two bytes holding
// 2 bits per child (00 none, 01 free leaf, 10 occupied leaf, 11 inner node), then the inner
// children in order. Returns the node count, or nullopt when the data ends early or nests too
// deep.
std::optional<std::size_t> count_binary_nodes(const std::string& data, std::size_t& pos,
                                              unsigned depth, unsigned max_depth) {
  if (pos + 2 > data.size()) return std::nullopt;
  const unsigned char b[2] = {static_cast<unsigned char>(data[pos]),
                              static_cast<unsigned char>(data[pos + 1])};
  pos += 2;
  std::size_t count = 1;
  for (int i = 0; i < 8; ++i) {
    const unsigned bits = (b[i / 4] >> (2 * (i % 4))) & 3u;
    if (bits == 0) continue;
    if (bits != 3) {
      ++count;
      continue;
    }
    if (depth + 1 >= max_depth) return std::nullopt;
    const auto sub = count_binary_nodes(data, pos, depth + 1, max_depth);
    if (!sub) return std::nullopt;
    count += *sub;
  }
  return count;
}

struct Header {
  std::string id;
  std::size_t size = 0;
  double res = 0.0;
  std::size_t data_pos = 0;
};

// OctoMap keys are 16 bits an axis: below a micrometre or above a kilometre nothing fits, and the
// planner's counts of voxels would overflow.
bool valid_resolution(double res) {
  return std::isfinite(res) && res >= 1e-6 && res <= 1e3;
}

Header parse_header(const std::string& text, const std::string& magic, const std::string& file) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || line.rfind(magic, 0) != 0)
    throw OctoMapError(file + ": not an OctoMap file (first line is not '" + magic + "')");
  Header h;
  bool have_size = false, have_res = false;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty() || line[0] == '#') continue;
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "data") {
      // At the end of the text (no newline after "data") tellg() says -1: no data follows.
      const auto pos = in.tellg();
      h.data_pos = pos < 0 ? text.size() : static_cast<std::size_t>(pos);
      if (h.id.empty()) throw OctoMapError(file + ": header has no 'id' line");
      if (!have_size) throw OctoMapError(file + ": header has no 'size' line");
      if (!have_res || !valid_resolution(h.res))
        throw OctoMapError(file + ": header has no 'res' that is a voxel size (1e-6 to 1000 m)");
      return h;
    }
    if (key == "id") {
      words >> h.id;
    } else if (key == "size") {
      have_size = static_cast<bool>(words >> h.size);
    } else if (key == "res") {
      have_res = static_cast<bool>(words >> h.res);
    } else {
      throw OctoMapError(file + ": unknown header line '" + line + "'");
    }
  }
  throw OctoMapError(file + ": header ends before 'data'");
}

double elevation(const Eigen::Vector3d& camera, const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - camera;
  return std::atan2(d.z(), std::hypot(d.x(), d.y()));
}

double clamp_tilt(double t, const PlannerOptions& o) {
  return std::clamp(t, o.tilt_min, o.tilt_max);
}

}  // namespace

void OctoMapPlannerOptions::validate() const {
  auto bad = [](const std::string& key, double v, const std::string& range) {
    throw std::invalid_argument("octomap planner option " + key + " = " + fmt(v) + ": must be " +
                                range);
  };
  if (!(location_cell_size > 0.0) || !std::isfinite(location_cell_size))
    bad("location_cell_size", location_cell_size, "> 0 m");
  if (!(height_band > 0.0) || !std::isfinite(height_band)) bad("height_band", height_band, "> 0 m");
  if (target_height && (!(*target_height >= 0.0) || !std::isfinite(*target_height)))
    bad("target_height", *target_height, ">= 0 m");
  if (!(cell_visible_fraction > 0.0 && cell_visible_fraction <= 1.0))
    bad("cell_visible_fraction", cell_visible_fraction, "in (0, 1]");
}

std::unique_ptr<octomap::OcTree> octree_from_binary_data(const std::string& id, double resolution,
                                                         const std::string& data,
                                                         const std::string& what) {
  if (id != "OcTree") throw OctoMapError(what + ": holds a '" + id + "', not an OcTree");
  if (!valid_resolution(resolution)) {
    throw OctoMapError(what + ": resolution " + std::to_string(resolution) +
                       " is not a voxel size (1e-6 to 1000 m)");
  }
  if (data.size() % 2 != 0) throw OctoMapError(what + ": corrupt data (odd length)");
  auto tree = std::make_unique<octomap::OcTree>(resolution);
  if (data.empty()) return tree;
  std::size_t pos = 0;
  const auto nodes = count_binary_nodes(data, pos, 0, tree->getTreeDepth());
  if (!nodes || pos != data.size()) {
    throw OctoMapError(what + ": corrupt data (ends early, nests too deep or runs on)");
  }
  std::istringstream in(data);
  tree->readBinaryData(in);
  if (tree->size() != *nodes) {
    throw OctoMapError(what + ": read " + std::to_string(tree->size()) + " nodes of " +
                       std::to_string(*nodes));
  }
  return tree;
}

std::string binary_data(const octomap::OcTree& tree) {
  std::ostringstream out;
  tree.writeBinaryData(out);
  return out.str();
}

std::unique_ptr<octomap::OcTree> load_octomap(const std::filesystem::path& path) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw OctoMapError(file + ": no such map file");
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw OctoMapError(file + ": cannot read");
  const std::string ext = path.extension().string();
  if (ext == ".bt") {
    const Header h = parse_header(text, "# Octomap OcTree binary file", file);
    if (h.id != "OcTree") throw OctoMapError(file + ": holds a '" + h.id + "', not an OcTree");
    auto tree = std::make_unique<octomap::OcTree>(h.res);
    if (h.size > 0) {
      std::size_t pos = h.data_pos;
      const auto nodes = count_binary_nodes(text, pos, 0, tree->getTreeDepth());
      if (!nodes)
        throw OctoMapError(file + ": corrupt data (ends early or nests too deep) for " +
                           std::to_string(h.size) + " nodes");
      if (*nodes != h.size)
        throw OctoMapError(file + ": corrupt data: header says " + std::to_string(h.size) +
                           " nodes, data holds " + std::to_string(*nodes));
    }
    std::istringstream s(text);
    if (!tree->readBinary(s)) throw OctoMapError(file + ": OctoMap could not read it");
    if (tree->size() != h.size)
      throw OctoMapError(file + ": read " + std::to_string(tree->size()) + " nodes of " +
                         std::to_string(h.size));
    return tree;
  }
  if (ext == ".ot") {
    const Header h = parse_header(text, "# Octomap OcTree file", file);
    std::istringstream s(text);
    std::unique_ptr<octomap::AbstractOcTree> any(octomap::AbstractOcTree::read(s));
    if (!any) throw OctoMapError(file + ": OctoMap could not read it");
    auto* tree = dynamic_cast<octomap::OcTree*>(any.get());
    if (!tree) throw OctoMapError(file + ": holds a '" + any->getTreeType() + "', not an OcTree");
    if (tree->size() != h.size)
      throw OctoMapError(file + ": corrupt data: read " + std::to_string(tree->size()) +
                         " nodes of " + std::to_string(h.size));
    any.release();
    return std::unique_ptr<octomap::OcTree>(tree);
  }
  throw OctoMapError(file + ": unknown map file type '" + ext + "' (expected .bt or .ot)");
}

std::vector<SupportLocation> support_locations(const octomap::OcTree& tree,
                                               const PlannerOptions& options, double max_clearance,
                                               const std::optional<BoundingBox>& bounds) {
  const double res = tree.getResolution();
  const int steps = std::max(1, static_cast<int>(std::ceil(max_clearance / res - 1e-9)));
  auto occupied = [&](const octomap::OcTreeKey& k) {
    const octomap::OcTreeNode* n = tree.search(k);
    return n && tree.isNodeOccupied(n);
  };
  std::set<std::tuple<int, int, int>> seen;
  std::vector<SupportLocation> out;
  auto consider = [&](const octomap::OcTreeKey& key) {
    if (!seen.insert({key[0], key[1], key[2]}).second) return;
    const double x = tree.keyToCoord(key[0]), y = tree.keyToCoord(key[1]);
    const double top = tree.keyToCoord(key[2]) + res / 2.0;
    if (top < options.object_height_min - res / 2.0 || top > options.object_height_max + 1e-9)
      return;
    if (bounds && !bounds->contains({x, y}, res)) return;
    int free_above = 0;
    for (int k = 1; k <= steps; ++k) {
      if (key[2] + k > 0xffff) break;
      octomap::OcTreeKey up = key;
      up[2] = static_cast<octomap::key_type>(key[2] + k);
      if (occupied(up)) break;
      ++free_above;
    }
    if (free_above == 0) return;
    out.push_back({key, {x, y, top}, std::min(free_above * res, max_clearance)});
  };
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    if (!tree.isNodeOccupied(*it)) continue;
    if (it.getDepth() == tree.getTreeDepth()) {
      consider(it.getKey());
      continue;
    }
    // A pruned block: its top layer of voxels, where objects could stand on it (the height band
    // and the map's bounds); a block as large as the whole tree holds 2^32 of them.
    const double size = it.getSize();
    const octomap::point3d c = it.getCoordinate();
    const double z = c.z() + size / 2.0 - res / 2.0;
    if (z + res / 2.0 < options.object_height_min - res / 2.0 ||
        z + res / 2.0 > options.object_height_max + 1e-9)
      continue;
    double x0 = c.x() - size / 2.0, x1 = c.x() + size / 2.0;
    double y0 = c.y() - size / 2.0, y1 = c.y() + size / 2.0;
    if (bounds) {
      x0 = std::max(x0, bounds->min.x() - res);
      x1 = std::min(x1, bounds->max.x() + res);
      y0 = std::max(y0, bounds->min.y() - res);
      y1 = std::min(y1, bounds->max.y() + res);
    }
    if (x1 <= x0 || y1 <= y0) continue;
    const double cells = std::ceil((x1 - x0) / res) * std::ceil((y1 - y0) / res);
    if (cells > 1 << 24) {
      throw OctoMapError("an occupied block of " + std::to_string(size) +
                         " m holds more than 2^24 candidate locations: not a map to plan on");
    }
    const int ni = static_cast<int>(std::ceil((x1 - x0) / res));
    const int nj = static_cast<int>(std::ceil((y1 - y0) / res));
    for (int i = 0; i < ni; ++i)
      for (int j = 0; j < nj; ++j)
        consider(tree.coordToKey(x0 + (i + 0.5) * res, y0 + (j + 0.5) * res, z));
  }
  std::sort(out.begin(), out.end(), [](const SupportLocation& a, const SupportLocation& b) {
    return std::tie(a.support[0], a.support[1], a.support[2]) <
           std::tie(b.support[0], b.support[1], b.support[2]);
  });
  return out;
}

std::vector<LocationCell> group_locations(const std::vector<SupportLocation>& locations,
                                          const std::vector<std::size_t>& members, int room,
                                          const OctoMapPlannerOptions& options) {
  std::map<std::tuple<long, long, long>, LocationCell> cells;
  for (std::size_t m : members) {
    const auto& p = locations[m].top;
    const auto key =
        std::make_tuple(static_cast<long>(std::floor(p.x() / options.location_cell_size)),
                        static_cast<long>(std::floor(p.y() / options.location_cell_size)),
                        static_cast<long>(std::floor(p.z() / options.height_band + 1e-6)));
    LocationCell& c = cells[key];
    c.room = room;
    c.locations.push_back(m);
    c.centre += p;
  }
  std::vector<LocationCell> out;
  out.reserve(cells.size());
  for (auto& [key, c] : cells) {
    (void)key;
    std::sort(c.locations.begin(), c.locations.end());
    c.centre /= static_cast<double>(c.locations.size());
    out.push_back(std::move(c));
  }
  return out;
}

namespace {

// Whether no voxel on the segment origin -> target, its end voxel included, blocks (`blocks`:
// key -> bool).
template <class Blocks>
bool segment_free(const octomap::OcTree& tree, const Eigen::Vector3d& origin,
                  const Eigen::Vector3d& target, Blocks&& blocks) {
  const octomap::point3d o(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                           static_cast<float>(origin.z()));
  const octomap::point3d t(static_cast<float>(target.x()), static_cast<float>(target.y()),
                           static_cast<float>(target.z()));
  // A KeyRay holds room for 100,000 keys: made once per thread, not once per ray (millions of
  // rays in a building).
  thread_local octomap::KeyRay ray;
  if (!tree.computeRayKeys(o, t, ray)) return false;  // outside the tree's key range
  for (const octomap::OcTreeKey& k : ray)
    if (blocks(k)) return false;
  // computeRayKeys stops before the voxel holding the end point.
  octomap::OcTreeKey end;
  if (!tree.coordToKeyChecked(t, end)) return false;
  return !blocks(end);
}

}  // namespace

bool ray_visible(const octomap::OcTree& tree, const Eigen::Vector3d& origin,
                 const Eigen::Vector3d& target, const octomap::OcTreeKey& target_voxel,
                 bool unknown_blocks) {
  return segment_free(tree, origin, target, [&](const octomap::OcTreeKey& k) {
    if (k == target_voxel) return false;
    const octomap::OcTreeNode* n = tree.search(k);
    if (!n) return unknown_blocks;
    return tree.isNodeOccupied(n);
  });
}

Eigen::Vector3d to_camera(const Eigen::Vector3d& camera, double pan, double tilt,
                          const Eigen::Vector3d& p) {
  const Eigen::Vector3d d = p - camera;
  const double cp = std::cos(pan), sp = std::sin(pan);
  const double fx = cp * d.x() + sp * d.y();  // along the pan bearing, horizontal
  const double fy = -sp * d.x() + cp * d.y();
  const double ct = std::cos(tilt), st = std::sin(tilt);
  return {ct * fx + st * d.z(), fy, -st * fx + ct * d.z()};
}

bool in_camera_view(const Eigen::Vector3d& camera, double pan, double tilt,
                    const Eigen::Vector3d& p, const PlannerOptions& options) {
  const Eigen::Vector3d c = to_camera(camera, pan, tilt, p);
  if (c.x() <= 0.0) return false;
  const double th = std::tan(options.horizontal_fov / 2.0) + 1e-12;
  const double tv = std::tan(options.vertical_fov() / 2.0) + 1e-12;
  return std::abs(c.y()) <= th * c.x() && std::abs(c.z()) <= tv * c.x();
}

std::vector<double> select_tilts_for(const Eigen::Vector3d& camera, double pan,
                                     const std::vector<Eigen::Vector3d>& points,
                                     const PlannerOptions& options, std::vector<int>* covered_by) {
  std::vector<std::size_t> order(points.size());
  std::vector<double> elev(points.size());
  for (std::size_t k = 0; k < points.size(); ++k) {
    order[k] = k;
    elev[k] = elevation(camera, points[k]);
  }
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    return elev[a] != elev[b] ? elev[a] < elev[b] : a < b;
  });
  std::vector<int> by(points.size(), -1);
  std::vector<bool> tried(points.size(), false);
  std::vector<double> tilts;
  const double half_v = options.vertical_fov() / 2.0;
  for (std::size_t lowest : order) {
    if (by[lowest] >= 0 || tried[lowest]) continue;
    tried[lowest] = true;
    double tilt = clamp_tilt(elev[lowest] + half_v - 1e-3, options);
    if (!in_camera_view(camera, pan, tilt, points[lowest], options)) {
      tilt = clamp_tilt(elev[lowest], options);
      if (!in_camera_view(camera, pan, tilt, points[lowest], options)) continue;
    }
    const int index = static_cast<int>(tilts.size());
    tilts.push_back(tilt);
    for (std::size_t k : order)
      if (by[k] < 0 && in_camera_view(camera, pan, tilt, points[k], options)) by[k] = index;
  }
  if (covered_by) *covered_by = std::move(by);
  return tilts;
}

namespace {

// What the OctoMap planner knows of the whole map, for every room's sight.
struct OctoMapScene {
  const octomap::OcTree& tree;
  const std::vector<ObjectModel>& objects;
  const PlannerOptions& options;
  const OctoMapPlannerOptions& octomap_options;
  OctoMapPlan& out;                                 // locations, constraints, cells, ray counts
  std::vector<Eigen::Vector3d> cameras;             // per GraphIndex position
  std::vector<Eigen::Vector3d> targets;             // per location: where the ray aims
  std::vector<std::vector<std::size_t>> locations;  // per room, indices into out.locations
};

// The OctoMap's state of every voxel in a box of keys, read once from its leaves: what
// tree.search says of a voxel (no node: unknown) at an index instead of a 16-level descent. A
// room's rays, from its nodes' cameras to its locations, stay inside the box of their end voxels.
class VoxelStates {
 public:
  enum State : unsigned char { kUnknown, kFree, kOccupied };
  VoxelStates(const octomap::OcTree& tree, const octomap::OcTreeKey& lo,
              const octomap::OcTreeKey& hi)
      : lo_(lo) {
    for (int i = 0; i < 3; ++i) n_[i] = static_cast<std::size_t>(hi[i] - lo[i]) + 1;
    states_.assign(n_[0] * n_[1] * n_[2], kUnknown);
    const unsigned depth = tree.getTreeDepth();
    for (auto it = tree.begin_leafs_bbx(lo, hi), end = tree.end_leafs_bbx(); it != end; ++it) {
      const State st = tree.isNodeOccupied(*it) ? kOccupied : kFree;
      const octomap::OcTreeKey first = it.getIndexKey();  // the leaf's lowest key
      const unsigned span = 1u << (depth - it.getDepth());
      unsigned from[3], to[3];  // the leaf's keys inside the box
      for (int i = 0; i < 3; ++i) {
        from[i] = std::max<unsigned>(first[i], lo[i]);
        to[i] = std::min<unsigned>(first[i] + span - 1u, hi[i]);
      }
      for (unsigned z = from[2]; z <= to[2]; ++z)
        for (unsigned y = from[1]; y <= to[1]; ++y)
          for (unsigned x = from[0]; x <= to[0]; ++x) states_[index(x, y, z)] = st;
    }
  }
  bool contains(const octomap::OcTreeKey& k) const {
    for (int i = 0; i < 3; ++i)
      if (k[i] < lo_[i] || static_cast<std::size_t>(k[i] - lo_[i]) >= n_[i]) return false;
    return true;
  }
  State at(const octomap::OcTreeKey& k) const { return states_[index(k[0], k[1], k[2])]; }

 private:
  std::size_t index(unsigned x, unsigned y, unsigned z) const {
    return ((z - lo_[2]) * n_[1] + (y - lo_[1])) * n_[0] + (x - lo_[0]);
  }
  octomap::OcTreeKey lo_;
  std::size_t n_[3] = {0, 0, 0};
  std::vector<State> states_;
};

// The OctoMap planner's visibility (issue 7): a room's locations grouped into cells, a cell seen
// from a node in a pan direction when (cell_visible_fraction of) its locations with room for the
// object are: the ray from the camera free, inside the frustum at a reachable tilt and at a
// distance the object admits. A chosen view's tilts come from the real heights it covers.
class OctoMapSight final : public RoomSight {
 public:
  OctoMapSight(OctoMapScene& scene, const Room& room)
      : s_(scene),
        members_(scene.locations[static_cast<std::size_t>(room.id)]),
        local_(scene.cameras.size(), 0) {
    const auto& locations = s_.out.locations;
    std::set<std::pair<int, int>> columns;
    for (std::size_t m : members_)
      columns.insert({locations[m].support[0], locations[m].support[1]});
    const double res = s_.tree.getResolution();
    area_ = static_cast<double>(columns.size()) * res * res;
    for (std::size_t a = 0; a < room.nodes.size(); ++a) local_[room.nodes[a]] = a;
    for (int dir = 0; dir < s_.options.pan_directions; ++dir)
      pans_.push_back(candidate_pan(dir, s_.options.pan_directions));

    // Per room node and location: whether the object could be seen there at all (ray free, in
    // the frustum at the tilt that looks straight at it), its distance and its bearing.
    double max_reach = 0.0;
    for (const auto& c : s_.out.constraints) max_reach = std::max(max_reach, c.max_distance());
    sight_.assign(room.nodes.size(), std::vector<Sight>(members_.size()));
    const auto rt0 = std::chrono::steady_clock::now();
    const std::optional<VoxelStates> voxels = room_voxels(room);
    const bool unknown_blocks = s_.octomap_options.unknown_blocks;
    for (std::size_t a = 0; a < room.nodes.size(); ++a) {
      const Eigen::Vector3d& cam = s_.cameras[room.nodes[a]];
      for (std::size_t b = 0; b < members_.size(); ++b) {
        const Eigen::Vector3d& t = s_.targets[members_[b]];
        const Eigen::Vector3d d = t - cam;
        const double dist = d.norm();
        Sight& sg = sight_[a][b];
        sg.distance = static_cast<float>(dist);
        sg.bearing = static_cast<float>(std::atan2(d.y(), d.x()));
        sg.horizontal = static_cast<float>(d.head<2>().norm());
        sg.rise = static_cast<float>(locations[members_[b]].top.z() - cam.z());
        if (dist == 0.0 || dist > max_reach) continue;
        const double tilt = clamp_tilt(elevation(cam, t), s_.options);
        if (!in_camera_view(cam, sg.bearing, tilt, t, s_.options)) continue;
        ++rays_;
        const octomap::OcTreeKey& target_voxel = locations[members_[b]].support;
        if (!voxels) {
          sg.visible = ray_visible(s_.tree, cam, t, target_voxel, unknown_blocks);
          continue;
        }
        // ray_visible's test, each voxel's state from the room's box.
        sg.visible = segment_free(s_.tree, cam, t, [&](const octomap::OcTreeKey& k) {
          if (k == target_voxel) return false;
          if (!voxels->contains(k)) {
            const octomap::OcTreeNode* n = s_.tree.search(k);
            return n ? s_.tree.isNodeOccupied(n) : unknown_blocks;
          }
          const auto st = voxels->at(k);
          return st == VoxelStates::kUnknown ? unknown_blocks : st == VoxelStates::kOccupied;
        });
      }
    }
    ray_seconds_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - rt0).count();
    // What does not depend on the cell, once per (node, location): the pan directions whose
    // field of view holds its bearing, and per object whether it can be seen there at all (a
    // free ray, a distance the object admits, a tilt the head reaches). The cells' tests only
    // count them (they asked the same per cell, object and direction: most of the plan).
    const std::size_t n_obj = s_.objects.size();
    const int n_dir = s_.options.pan_directions;
    const double half_fov = s_.options.horizontal_fov / 2.0 + 1e-12;
    if (n_dir <= 64) dirs_.assign(room.nodes.size() * members_.size(), 0);
    passes_.assign(room.nodes.size() * members_.size() * n_obj, 0);
    for (std::size_t a = 0; a < room.nodes.size(); ++a) {
      for (std::size_t b = 0; b < members_.size(); ++b) {
        const Sight& sg = sight_[a][b];
        if (!sg.visible) continue;
        const std::size_t ab = a * members_.size() + b;
        if (!dirs_.empty())
          for (int dir = 0; dir < n_dir; ++dir)
            if (std::abs(wrap_angle(sg.bearing - pans_[static_cast<std::size_t>(dir)])) <= half_fov)
              dirs_[ab] |= std::uint64_t{1} << dir;
        for (std::size_t o = 0; o < n_obj; ++o) {
          // Only a location with room for the object is ever asked about.
          if (locations[members_[b]].clearance + 1e-9 < s_.objects[o].height) continue;
          const ObjectConstraints& oc = s_.out.constraints[o];
          if (!oc.admits(sg.distance)) continue;
          if (s_.options.tilt_at_final_zoom &&
              !oc.tilt_reachable(std::atan2(sg.rise + s_.objects[o].height / 2.0, sg.horizontal),
                                 sg.distance, s_.options))
            continue;
          passes_[ab * n_obj + o] = 1;
        }
      }
    }

    std::vector<LocationCell> cells =
        group_locations(locations, members_, room.id, s_.octomap_options);
    if (s_.octomap_options.split_unseen_cells) {
      // Cells that no single candidate view sees whole are split into their locations, so what
      // can be seen of them is still planned for.
      std::vector<LocationCell> refined;
      for (LocationCell& c : cells) {
        bool whole = true;
        for (std::size_t o = 0; o < n_obj && whole; ++o) {
          const auto e = eligible(c, o);
          if (e.empty()) continue;
          bool any = false;
          for (std::size_t a = 0; a < room.nodes.size() && !any; ++a)
            any = directions_seen(a, e, o, [](int) { return true; });
          whole = any;
        }
        if (whole || c.locations.size() == 1) {
          refined.push_back(std::move(c));
          continue;
        }
        for (std::size_t m : c.locations) refined.push_back({room.id, {m}, locations[m].top});
      }
      cells = std::move(refined);
    }
    // Pairs no location of which has room for the object do not exist.
    elig_.resize(cells.size());
    for (std::size_t c = 0; c < cells.size(); ++c)
      for (std::size_t o = 0; o < n_obj; ++o) elig_[c].push_back(eligible(cells[c], o));
    cells_ = std::move(cells);
  }

  // The room's cells into the plan's, numbered after those of the rooms placed before it. A
  // sight can be made in any thread; rooms are placed in the order they are planned.
  void place(OctoMapPlan& out) {
    cell_base_ = out.cells.size();
    for (LocationCell& c : cells_) out.cells.push_back(std::move(c));
    cells_.clear();
    out.rays_cast += rays_;
    out.ray_seconds += ray_seconds_;
  }

  std::size_t cells() const override { return elig_.size(); }
  std::size_t cell_id(std::size_t c) const override { return cell_base_ + c; }
  double area() const override { return area_; }
  bool exists(std::size_t object, std::size_t c) const override {
    return !elig_[c][object].empty();
  }
  // The cell's locations with room for the object: support locations stay between plans.
  void locations(std::size_t object, std::size_t c, std::vector<std::size_t>& out) const override {
    for (std::size_t b : elig_[c][object]) out.push_back(members_[b]);
  }

  void seen_in(std::size_t node, std::size_t object, std::size_t c, std::vector<int>& directions,
               std::optional<double>& /*bearing*/) const override {
    directions_seen(local_[node], elig_[c][object], object, [&](int dir) {
      directions.push_back(dir);
      return false;
    });
  }

  // The farthest of the cell's locations with room for the object, from the node's camera.
  double reach(std::size_t node, std::size_t object, std::size_t c) const override {
    const std::size_t a = local_[node];
    double r = 0.0;
    for (std::size_t b : elig_[c][object])
      r = std::max(r, static_cast<double>(sight_[a][b].distance));
    return r;
  }

  // Tilts from the covered locations' real heights; each pair goes to every tilt seeing part of
  // it, and the tilt seeing the most pairs is the view's level one.
  std::vector<Shot> shots(std::size_t node, double pan,
                          const std::vector<ObjectCellPair>& pairs) const override {
    std::vector<Eigen::Vector3d> points;
    std::vector<std::size_t> point_pair;  // index into pairs
    for (std::size_t q = 0; q < pairs.size(); ++q) {
      for (std::size_t b : elig_[pairs[q].cell][static_cast<std::size_t>(pairs[q].object)]) {
        points.push_back(s_.targets[members_[b]]);
        point_pair.push_back(q);
      }
    }
    std::vector<int> by;
    const std::vector<double> tilts =
        select_tilts_for(s_.cameras[node], pan, points, s_.options, &by);
    // point_pair ascends, so each tilt's pairs come ascending: unique by their last.
    std::vector<std::vector<std::size_t>> pairs_in(tilts.size());
    for (std::size_t i = 0; i < points.size(); ++i) {
      if (by[i] < 0) continue;
      auto& in = pairs_in[static_cast<std::size_t>(by[i])];
      if (in.empty() || in.back() != point_pair[i]) in.push_back(point_pair[i]);
    }
    std::size_t level = 0;
    for (std::size_t t = 0; t < tilts.size(); ++t)
      if (pairs_in[t].size() > pairs_in[level].size()) level = t;
    std::vector<Shot> out;
    for (std::size_t t = 0; t < tilts.size(); ++t)
      out.push_back({tilts[t], t != level, std::move(pairs_in[t])});
    return out;
  }

 private:
  struct Sight {
    bool visible = false;
    float distance = 0.0f;
    float bearing = 0.0f;
    float horizontal = 0.0f;  // horizontal distance to the location
    float rise = 0.0f;        // height of the location's top above the camera
  };

  // Member positions (into members_) of a cell's locations with room for object o.
  std::vector<std::size_t> eligible(const LocationCell& c, std::size_t o) const {
    std::vector<std::size_t> e;
    for (std::size_t m : c.locations)
      if (s_.out.locations[m].clearance + 1e-9 >= s_.objects[o].height) e.push_back(position(m));
    return e;
  }

  // The voxel states of the box of the room's cameras and targets (its rays' end voxels), or
  // nothing when a ray end is outside the tree's keys (ray_visible then says not visible).
  std::optional<VoxelStates> room_voxels(const Room& room) const {
    octomap::OcTreeKey lo(0xffff, 0xffff, 0xffff), hi(0, 0, 0);
    bool any = false;
    auto add = [&](const Eigen::Vector3d& p) {
      octomap::OcTreeKey k;
      if (!s_.tree.coordToKeyChecked(static_cast<float>(p.x()), static_cast<float>(p.y()),
                                     static_cast<float>(p.z()), k))
        return false;
      for (int i = 0; i < 3; ++i) {
        lo[i] = std::min(lo[i], k[i]);
        hi[i] = std::max(hi[i], k[i]);
      }
      any = true;
      return true;
    };
    for (std::size_t n : room.nodes)
      if (!add(s_.cameras[n])) return std::nullopt;
    for (std::size_t m : members_)
      if (!add(s_.targets[m])) return std::nullopt;
    if (!any) return std::nullopt;
    return VoxelStates(s_.tree, lo, hi);
  }

  // Index into members_ (ascending) of location m: a per-room table over every location of the
  // building made planning quadratic in rooms.
  std::size_t position(std::size_t m) const {
    return static_cast<std::size_t>(std::lower_bound(members_.begin(), members_.end(), m) -
                                    members_.begin());
  }

  // Calls found(dir), ascending, for each pan direction from which room node a sees enough of
  // the members `e` for object o, until found returns true; returns whether it did. One pass
  // over the members for all directions: what does not depend on the pan (a free ray, a distance
  // the object admits, a tilt the head reaches) is tested once, not once per direction.
  template <class Found>
  bool directions_seen(std::size_t a, const std::vector<std::size_t>& e, std::size_t o,
                       Found&& found) const {
    if (e.empty()) return false;
    const PlannerOptions& opt = s_.options;
    const int n_dir = opt.pan_directions;
    const double half_fov = opt.horizontal_fov / 2.0 + 1e-12;
    const std::size_t n_obj = s_.objects.size();
    thread_local std::vector<std::size_t> ok;
    ok.assign(static_cast<std::size_t>(n_dir), 0);
    for (std::size_t b : e) {
      const std::size_t ab = a * members_.size() + b;
      if (!passes_[ab * n_obj + o]) continue;
      if (!dirs_.empty()) {
        for (std::uint64_t m = dirs_[ab]; m != 0; m &= m - 1) ++ok[std::countr_zero(m)];
        continue;
      }
      const Sight& sg = sight_[a][b];
      for (int dir = 0; dir < n_dir; ++dir)
        if (std::abs(wrap_angle(sg.bearing - pans_[static_cast<std::size_t>(dir)])) <= half_fov)
          ++ok[static_cast<std::size_t>(dir)];
    }
    const double need = s_.octomap_options.cell_visible_fraction * e.size() - 1e-9;
    for (int dir = 0; dir < n_dir; ++dir)
      if (static_cast<double>(ok[static_cast<std::size_t>(dir)]) >= need && found(dir)) return true;
    return false;
  }

  OctoMapScene& s_;
  const std::vector<std::size_t>& members_;
  std::vector<std::size_t> local_;  // GraphIndex position -> index into room.nodes
  std::vector<double> pans_;        // candidate_pan of each direction
  std::vector<std::vector<Sight>> sight_;
  // Per (node, member): the directions holding its bearing (bit per direction, when at most 64);
  // per (node, member, object): whether the object can be seen there at all.
  std::vector<std::uint64_t> dirs_;
  std::vector<unsigned char> passes_;
  std::vector<std::vector<std::vector<std::size_t>>> elig_;  // per room cell and object
  std::vector<LocationCell> cells_;                          // until placed
  std::size_t cell_base_ = 0;
  std::size_t rays_ = 0;
  double ray_seconds_ = 0.0;
  double area_ = 0.0;
};

// Rooms' sights made ahead in worker threads (a room's rays and tests read only the map and the
// scene) and handed out in the order the planning core asks for them; at most `window` wait,
// which bounds the memory. A room not among `rooms`, or asked out of their order, is made by the
// caller.
class SightsAhead {
 public:
  SightsAhead(OctoMapScene& scene, std::vector<const Room*> rooms, unsigned threads)
      : scene_(scene), rooms_(std::move(rooms)), slots_(rooms_.size()), window_(threads + 1) {
    for (unsigned t = 0; t < threads; ++t) workers_.emplace_back([this] { work(); });
  }
  ~SightsAhead() {
    {
      std::lock_guard lock(mutex_);
      stop_ = true;
    }
    taken_one_.notify_all();
    for (auto& w : workers_) w.join();
  }
  SightsAhead(const SightsAhead&) = delete;
  SightsAhead& operator=(const SightsAhead&) = delete;

  std::unique_ptr<OctoMapSight> take(const Room& room) {
    if (taken_ >= rooms_.size() || rooms_[taken_]->id != room.id)
      return std::make_unique<OctoMapSight>(scene_, room);
    Slot slot;
    {
      std::unique_lock lock(mutex_);
      made_one_.wait(lock, [&] { return slots_[taken_].ready; });
      slot = std::move(slots_[taken_]);
      ++taken_;
    }
    taken_one_.notify_all();
    if (slot.error) std::rethrow_exception(slot.error);
    return std::move(slot.sight);
  }

 private:
  struct Slot {
    std::unique_ptr<OctoMapSight> sight;
    std::exception_ptr error;
    bool ready = false;
  };
  void work() {
    for (;;) {
      std::size_t k = 0;
      {
        std::unique_lock lock(mutex_);
        taken_one_.wait(
            lock, [&] { return stop_ || next_ >= rooms_.size() || next_ < taken_ + window_; });
        if (stop_ || next_ >= rooms_.size()) return;
        k = next_++;
      }
      Slot slot;
      try {
        slot.sight = std::make_unique<OctoMapSight>(scene_, *rooms_[k]);
      } catch (...) {
        slot.error = std::current_exception();
      }
      slot.ready = true;
      {
        std::lock_guard lock(mutex_);
        slots_[k] = std::move(slot);
      }
      made_one_.notify_all();
    }
  }

  OctoMapScene& scene_;
  const std::vector<const Room*> rooms_;
  std::vector<Slot> slots_;
  const std::size_t window_;
  std::mutex mutex_;
  std::condition_variable made_one_, taken_one_;
  std::size_t next_ = 0, taken_ = 0;  // taken_: read by take() alone without the mutex
  bool stop_ = false;
  std::vector<std::thread> workers_;
};

}  // namespace

OctoMapPlan plan_views_octomap(const PlanningProblem& problem, const octomap::OcTree& tree,
                               const PlannerOptions& options,
                               const OctoMapPlannerOptions& octomap_options,
                               const SetCoverSolver& solver) {
  octomap_options.validate();
  OctoMapPlan out;
  const PlanSetup setup = begin_cover_plan(problem, options, out);
  OctoMapScene scene{tree, problem.objects, options, octomap_options, out, {}, {}, {}};
  for (std::size_t n = 0; n < setup.graph.size(); ++n) {
    const Eigen::Vector2d p = setup.graph.node(n).position();
    scene.cameras.emplace_back(p.x(), p.y(), options.camera_height);
  }
  double max_height = 0.0, min_height = 0.0;
  for (std::size_t o = 0; o < problem.objects.size(); ++o) {
    max_height = std::max(max_height, problem.objects[o].height);
    min_height =
        o == 0 ? problem.objects[o].height : std::min(min_height, problem.objects[o].height);
  }
  out.target_height = octomap_options.target_height.value_or(min_height / 2.0);
  std::optional<BoundingBox> bounds;
  if (!problem.map.segments.empty()) bounds = problem.map.bounds();
  out.locations =
      support_locations(tree, options, std::max(max_height, tree.getResolution()), bounds);
  for (const auto& l : out.locations)
    scene.targets.push_back(l.top + Eigen::Vector3d(0, 0, out.target_height));
  scene.locations.resize(out.rooms.rooms.size());
  for (std::size_t k = 0; k < out.locations.size(); ++k) {
    const int room = room_of_point(setup.graph, out.rooms, out.locations[k].top.head<2>());
    scene.locations[static_cast<std::size_t>(room)].push_back(k);
  }
  // The grid planner's loop, cover and execution order, with 3D visibility. The sights of the
  // rooms the loop plans first (those to search, not finished) are made ahead in threads while
  // it covers the rooms before them: the same plan as in one thread, the cells placed in order.
  const unsigned threads = octomap_options.threads > 0
                               ? octomap_options.threads
                               : std::max(1u, std::thread::hardware_concurrency());
  std::optional<SightsAhead> ahead;
  if (threads > 1) {
    std::vector<const Room*> rooms;
    for (const Room& room : setup.rooms.rooms) {
      const auto r = static_cast<std::size_t>(room.id);
      if (setup.searched[r] && !setup.finished[r]) rooms.push_back(&room);
    }
    ahead.emplace(scene, std::move(rooms), threads);
  }
  out.plan = plan_rooms(setup, problem.objects, options, solver, [&](const Room& room) {
    std::unique_ptr<OctoMapSight> sight =
        ahead ? ahead->take(room) : std::make_unique<OctoMapSight>(scene, room);
    sight->place(out);
    return sight;
  });
  for (const LocationCell& c : out.cells) out.plan.cell_locations.push_back(c.locations);
  return out;
}

OctoMapViewPlanner::OctoMapViewPlanner(std::shared_ptr<const octomap::OcTree> tree,
                                       PlannerOptions options,
                                       OctoMapPlannerOptions octomap_options, SetCoverSolver solver)
    : tree_(std::move(tree)),
      options_(options),
      octomap_options_(std::move(octomap_options)),
      solver_(std::move(solver)) {
  if (!tree_) throw std::invalid_argument("octomap planner: no OctoMap given");
}

ViewPlan OctoMapViewPlanner::plan(const PlanningProblem& problem) const {
  return plan_views_octomap(problem, *tree_, options_, octomap_options_, solver_).plan;
}

}  // namespace lookout::planning
