#include "drivers/sim/octomap_builder.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <exception>
#include <limits>
#include <mutex>
#include <numbers>
#include <stdexcept>
#include <thread>
#include <unordered_map>
#include <vector>

namespace lookout::sim {
namespace {

// Ray against an axis-aligned box in the box's frame (slab method); entry distance if > 0.
std::optional<double> ray_box(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                              const Eigen::Vector3d& half) {
  double t0 = -std::numeric_limits<double>::infinity();
  double t1 = std::numeric_limits<double>::infinity();
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < -half[i] || o[i] > half[i]) return std::nullopt;
      continue;
    }
    double a = (-half[i] - o[i]) / d[i], b = (half[i] - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
    if (t0 > t1) return std::nullopt;
  }
  if (t1 <= 0.0) return std::nullopt;
  return t0 > 0.0 ? t0 : 0.0;
}

// What one sweep changes in the tree, in the order insertPointCloud(scan, origin, -1, lazy,
// discretize) changes it: a miss for each free voxel, then a hit for each hit voxel.
struct SweepVoxels {
  std::vector<octomap::OcTreeKey> free, hits;
  std::size_t points = 0;
};

void apply(octomap::OcTree& tree, const SweepVoxels& v) {
  for (const octomap::OcTreeKey& f : v.free) tree.updateNode(f, false, true);
  for (const octomap::OcTreeKey& h : v.hits) tree.updateNode(h, true, true);
}

// One sweep's voxels as insertPointCloud(scan, origin, -1, lazy, discretize) finds them: each
// hit's voxel once, the ray from the origin to that voxel's centre free, a voxel both hit and
// passed through occupied. The same sets and so the same tree, but kept in a flat array over the
// sweep's box of keys instead of OctoMap's hash sets (which took about half of a building's
// OctoMap). `keys` only does the key arithmetic (its nodes are never read), so sweeps can be
// found in threads while another one updates the tree.
class SweepFinder {
 public:
  void find(const octomap::OcTree& keys, const octomap::Pointcloud& scan,
            const octomap::point3d& origin, SweepVoxels& out) {
    out.free.clear();
    out.hits.clear();
    out.points = scan.size();
    free_.clear();
    outside_free_.clear();
    outside_hit_.clear();
    if (scan.size() == 0) return;
    // The box: every ray runs between the origin's voxel and its end's.
    octomap::OcTreeKey lo = keys.coordToKey(origin), hi = lo;
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const octomap::OcTreeKey k = keys.coordToKey(scan[i]);
      for (int a = 0; a < 3; ++a) {
        lo[a] = std::min(lo[a], k[a]);
        hi[a] = std::max(hi[a], k[a]);
      }
    }
    lo_ = lo;
    for (int a = 0; a < 3; ++a) n_[a] = static_cast<std::size_t>(hi[a] - lo[a]) + 1;
    state_.assign(n_[0] * n_[1] * n_[2], kNone);
    for (std::size_t i = 0; i < scan.size(); ++i) {
      const octomap::OcTreeKey k = keys.coordToKey(scan[i]);
      auto& st = state_[index(k)];  // k is inside the box: it made the box
      if (st & kEnd) continue;
      st |= kEnd;
      const octomap::point3d centre = keys.keyToCoord(k);
      if (keys.computeRayKeys(origin, centre, ray_)) {
        for (const octomap::OcTreeKey& f : ray_) {
          if (!inside(f)) {  // not expected (a ray stays between its ends' voxels), but exact
            if (outside_free_.insert(f).second) free_.push_back(f);
            continue;
          }
          auto& fs = state_[index(f)];
          if (fs & kFree) continue;
          fs |= kFree;
          free_.push_back(f);
        }
      }
      octomap::OcTreeKey e;
      if (keys.coordToKeyChecked(centre, e)) {
        if (!inside(e)) {
          if (outside_hit_.insert(e).second) out.hits.push_back(e);
          continue;
        }
        auto& es = state_[index(e)];
        if (!(es & kHit)) {
          es |= kHit;
          out.hits.push_back(e);
        }
      }
    }
    for (const octomap::OcTreeKey& f : free_) {
      const bool hit = inside(f) ? (state_[index(f)] & kHit) != 0 : outside_hit_.count(f) > 0;
      if (!hit) out.free.push_back(f);
    }
  }

 private:
  enum : unsigned char { kNone = 0, kEnd = 1, kFree = 2, kHit = 4 };
  bool inside(const octomap::OcTreeKey& k) const {
    for (int a = 0; a < 3; ++a)
      if (k[a] < lo_[a] || static_cast<std::size_t>(k[a] - lo_[a]) >= n_[a]) return false;
    return true;
  }
  std::size_t index(const octomap::OcTreeKey& k) const {
    return (static_cast<std::size_t>(k[2] - lo_[2]) * n_[1] + (k[1] - lo_[1])) * n_[0] +
           (k[0] - lo_[0]);
  }
  octomap::OcTreeKey lo_;
  std::size_t n_[3] = {0, 0, 0};
  std::vector<unsigned char> state_;
  std::vector<octomap::OcTreeKey> free_;
  octomap::KeySet outside_free_, outside_hit_;
  octomap::KeyRay ray_;
};

}  // namespace

WorldRayCaster::WorldRayCaster(const World& world, bool include_objects, bool spatial_index)
    : walls_(world.walls), ceiling_(world.ceiling_height) {
  auto add = [&](const Box& b) {
    boxes_.push_back({b.position + Eigen::Vector3d(0, 0, b.height / 2.0), b.forward(),
                      Eigen::Vector3d(b.depth / 2.0, b.width / 2.0, b.height / 2.0)});
  };
  for (const auto& f : world.furniture) add(f.box);
  if (include_objects)
    for (const auto& o : world.objects) add(o.box);
  if (!spatial_index) return;
  std::vector<RayGrid::Bounds> items;
  for (const Wall& w : walls_) items.push_back({w.a.cwiseMin(w.b), w.a.cwiseMax(w.b)});
  for (const Slab& b : boxes_) {
    const Eigen::Vector2d f = b.forward, l(-f.y(), f.x());
    const Eigen::Vector2d c = b.centre.head<2>();
    const Eigen::Vector2d reach = (f * b.half.x()).cwiseAbs() + (l * b.half.y()).cwiseAbs();
    items.push_back({c - reach, c + reach});
  }
  grid_.emplace(items);
}

std::optional<double> WorldRayCaster::hit_structures(const Eigen::Vector3d& origin,
                                                     const Eigen::Vector3d& dir,
                                                     double max_range) const {
  double best = max_range;
  bool hit = false;
  auto test_wall = [&](const Wall& w) {
    // origin.xy + t dir.xy = a + s (b - a)
    const Eigen::Vector2d e = w.b - w.a;
    const double den = dir.x() * (-e.y()) - dir.y() * (-e.x());
    if (std::abs(den) < 1e-15) return;
    const Eigen::Vector2d r = w.a - origin.head<2>();
    const double t = (r.x() * (-e.y()) - r.y() * (-e.x())) / den;
    const double s = (dir.x() * r.y() - dir.y() * r.x()) / den;
    if (t <= 0.0 || t >= best || s < 0.0 || s > 1.0) return;
    const double z = origin.z() + t * dir.z();
    if (z < 0.0 || z > w.height) return;
    best = t;
    hit = true;
  };
  auto test_box = [&](const Slab& b) {
    const Eigen::Vector2d f = b.forward, l(-f.y(), f.x());
    const Eigen::Vector3d r = origin - b.centre;
    const Eigen::Vector3d o(f.dot(r.head<2>()), l.dot(r.head<2>()), r.z());
    const Eigen::Vector3d d(f.dot(dir.head<2>()), l.dot(dir.head<2>()), dir.z());
    const auto t = ray_box(o, d, b.half);
    if (t && *t < best) {
      best = *t;
      hit = true;
    }
  };
  if (grid_) {
    grid_->cast(origin.head<2>(), dir.head<2>(), best, [&](std::uint32_t i) {
      if (i < walls_.size()) {
        test_wall(walls_[i]);
      } else {
        test_box(boxes_[i - walls_.size()]);
      }
    });
  } else {
    for (const Wall& w : walls_) test_wall(w);
    for (const Slab& b : boxes_) test_box(b);
  }
  if (!hit) return std::nullopt;
  return best;
}

std::optional<double> WorldRayCaster::first_hit(const Eigen::Vector3d& origin,
                                                const Eigen::Vector3d& dir,
                                                double max_range) const {
  double best = max_range;
  bool hit = false;
  if (dir.z() < 0.0 && origin.z() > 0.0) {
    best = std::min(best, -origin.z() / dir.z());
    hit = best < max_range;
  } else if (dir.z() > 0.0 && origin.z() < ceiling_) {
    const double t = (ceiling_ - origin.z()) / dir.z();
    if (t < best) {
      best = t;
      hit = true;
    }
  }
  if (const auto t = hit_structures(origin, dir, best)) return t;
  if (!hit) return std::nullopt;
  return best;
}

bool WorldRayCaster::segment_blocked(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                                     double margin) const {
  const Eigen::Vector3d d = b - a;
  const double len = d.norm();
  if (len <= 2.0 * margin) return false;
  const Eigen::Vector3d u = d / len;
  return hit_structures(a + margin * u, u, len - 2.0 * margin).has_value();
}

std::unique_ptr<octomap::OcTree> build_octomap(const World& world,
                                               const OctoMapBuildOptions& options,
                                               OctoMapBuildStats* stats) {
  if (!(options.resolution > 0.0) || !std::isfinite(options.resolution))
    throw std::invalid_argument("octomap builder: resolution must be > 0 m");
  if (!(options.angular_step_deg > 0.0) || options.angular_step_deg > 45.0)
    throw std::invalid_argument("octomap builder: angular step must be in (0, 45] degrees");
  if (!(options.max_range > 0.0)) throw std::invalid_argument("octomap builder: max range <= 0");
  if (!(options.sweep_spacing >= 0.0) || !std::isfinite(options.sweep_spacing))
    throw std::invalid_argument("octomap builder: sweep spacing must be >= 0 m");
  const auto t0 = std::chrono::steady_clock::now();
  const WorldRayCaster caster(world, options.include_objects);
  auto tree = std::make_unique<octomap::OcTree>(options.resolution);
  const double height = options.sensor_height.value_or(world.camera.mount_height);
  const double step = options.angular_step_deg * std::numbers::pi / 180.0;
  const int n_az = static_cast<int>(std::lround(2.0 * std::numbers::pi / step));
  const int n_el = static_cast<int>(std::lround(std::numbers::pi / step));
  // A hit point is moved a little past the surface so it lands in the surface's voxel.
  const double inside = std::min(1e-4, options.resolution / 100.0);
  OctoMapBuildStats st;
  // The swept nodes by cell of sweep_spacing, so a node looks only at its 3 x 3 cells.
  const double spacing = options.sweep_spacing;
  std::unordered_map<std::uint64_t, std::vector<Eigen::Vector3d>> swept;
  auto cell_key = [&](const Eigen::Vector3d& p, int dx, int dy) {
    const auto cx = static_cast<std::int64_t>(std::floor(p.x() / spacing)) + dx;
    const auto cy = static_cast<std::int64_t>(std::floor(p.y() / spacing)) + dy;
    return (static_cast<std::uint64_t>(cx) << 32) ^ static_cast<std::uint32_t>(cy);
  };
  auto seen_from_a_sweep = [&](const Eigen::Vector3d& p) {
    for (int dx = -1; dx <= 1; ++dx) {
      for (int dy = -1; dy <= 1; ++dy) {
        const auto it = swept.find(cell_key(p, dx, dy));
        if (it == swept.end()) continue;
        for (const auto& q : it->second) {
          if ((q - p).norm() <= spacing && !caster.segment_blocked(q, p)) return true;
        }
      }
    }
    return false;
  };
  // Every sweep casts the same rays: their directions once, not a sine and cosine per ray.
  std::vector<Eigen::Vector3d> directions;
  directions.reserve(static_cast<std::size_t>(n_az) * static_cast<std::size_t>(n_el));
  for (int i = 0; i < n_el; ++i) {
    const double el = -std::numbers::pi / 2.0 + (i + 0.5) * std::numbers::pi / n_el;
    for (int j = 0; j < n_az; ++j) {
      const double az = 2.0 * std::numbers::pi * j / n_az;
      directions.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az),
                              std::sin(el));
    }
  }
  // The sweeps' origins first: whether a node is swept depends on the sweeps before it.
  struct Origin {
    Eigen::Vector3d at;  // where the rays start
    octomap::point3d o;  // the sweep's origin for the tree, as insertPointCloud takes it
  };
  std::vector<Origin> origins;
  for (const NavNode& node : world.graph.nodes) {
    const Eigen::Vector3d origin(node.position.x(), node.position.y(), height);
    if (spacing > 0) {
      if (seen_from_a_sweep(origin)) continue;
      swept[cell_key(origin, 0, 0)].push_back(origin);
    }
    origins.push_back(
        {origin, octomap::point3d(static_cast<float>(origin.x()), static_cast<float>(origin.y()),
                                  static_cast<float>(origin.z()))});
  }
  // One sweep's points: each ray's first hit, moved a little past the surface.
  auto scan = [&](const Eigen::Vector3d& origin, octomap::Pointcloud& cloud) {
    cloud.clear();
    cloud.reserve(directions.size());
    for (const Eigen::Vector3d& dir : directions) {
      const auto t = caster.first_hit(origin, dir, options.max_range);
      if (!t) continue;
      const Eigen::Vector3d p = origin + (*t + inside) * dir;
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                      static_cast<float>(p.z()));
    }
  };
  // Lazy: inner nodes are brought up to date once at the end instead of after every voxel
  // update (the same map; the build took about a third less).
  const std::size_t threads =
      options.threads > 0 ? options.threads : std::max(1u, std::thread::hardware_concurrency());
  if (!options.flat_update || threads == 1 || origins.size() < 2) {
    SweepFinder finder;
    SweepVoxels voxels;
    octomap::Pointcloud cloud;
    for (const Origin& o : origins) {
      scan(o.at, cloud);
      st.points += cloud.size();
      ++st.sweeps;
      if (options.flat_update) {
        finder.find(*tree, cloud, o.o, voxels);
        apply(*tree, voxels);
      } else {
        tree->insertPointCloud(cloud, o.o, -1.0, true, true);
      }
    }
  } else {
    // Sweeps are independent until they reach the tree: `threads` workers cast each sweep's
    // rays and find its voxels, and this thread updates the tree with them in sweep order, so
    // the map is the one thread's. At most `window` sweeps wait, which bounds the memory.
    const std::size_t n = origins.size(), window = 2 * threads;
    std::vector<SweepVoxels> found(n);
    std::vector<char> ready(n, 0);
    std::mutex mutex;
    std::condition_variable found_one, applied_one;
    std::size_t next = 0, applied = 0;
    bool stop = false;
    std::exception_ptr error;
    auto work = [&] {
      SweepFinder finder;
      const octomap::OcTree keys(options.resolution);
      octomap::Pointcloud cloud;
      for (;;) {
        std::size_t s = 0;
        {
          std::unique_lock lock(mutex);
          applied_one.wait(lock, [&] { return stop || next >= n || next < applied + window; });
          if (stop || next >= n) return;
          s = next++;
        }
        SweepVoxels v;
        try {
          scan(origins[s].at, cloud);
          finder.find(keys, cloud, origins[s].o, v);
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!error) error = std::current_exception();
          stop = true;
          found_one.notify_all();
          applied_one.notify_all();
          return;
        }
        std::lock_guard lock(mutex);
        found[s] = std::move(v);
        ready[s] = 1;
        found_one.notify_all();
      }
    };
    std::vector<std::thread> workers;
    auto finish = [&] {
      {
        std::lock_guard lock(mutex);
        stop = true;
      }
      applied_one.notify_all();
      for (auto& w : workers) w.join();
      workers.clear();
    };
    try {
      for (std::size_t w = 0; w < threads; ++w) workers.emplace_back(work);
      for (std::size_t s = 0; s < n; ++s) {
        SweepVoxels v;
        {
          std::unique_lock lock(mutex);
          found_one.wait(lock, [&] { return stop || ready[s]; });
          if (!ready[s]) break;  // a worker failed
          v = std::move(found[s]);
        }
        apply(*tree, v);
        st.points += v.points;
        ++st.sweeps;
        {
          std::lock_guard lock(mutex);
          applied = s + 1;
        }
        applied_one.notify_all();
      }
    } catch (...) {
      finish();
      throw;
    }
    finish();
    if (error) std::rethrow_exception(error);
  }
  tree->updateInnerOccupancy();
  tree->prune();
  st.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (stats) *stats = st;
  return tree;
}

}  // namespace lookout::sim
