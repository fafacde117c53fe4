// Generated worlds (issue 23, drivers/sim/world_generator.hpp): for many seeds and room counts the
// world and its objects file load and validate; the same seed gives the same bytes; every object
// stands in a room, clear of furniture, in sight of a navigation node; the absent objects are in
// the objects file only; no object is made of a vision background photo; a share of the objects
// is trained from the other photo of an appearance pair, cropped to show what the rendered one
// shows.
#include "drivers/sim/world_generator.hpp"

#include "drivers/sim/geometry.hpp"
#include "drivers/sim/world.hpp"
#include "vision/objects_file.hpp"
#include "vision/recognition.hpp"
#include "vision/sift.hpp"

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace fs = std::filesystem;
namespace sim = lookout::sim;

namespace {

fs::path work_dir() {
  return fs::path(LOOKOUT_TEST_WORK_DIR);
}

struct Loaded {
  sim::GeneratedWorld generated;
  sim::World world;
  std::vector<lookout::vision::KnownObject> known;
};

Loaded generate_and_load(std::uint32_t seed, int rooms, int objects) {
  const fs::path dir = work_dir() / ("seed" + std::to_string(seed));
  fs::create_directories(dir);
  sim::GeneratorOptions options;
  options.objects_file = "world.objects.yaml";
  Loaded l;
  l.generated = sim::generate_world(seed, rooms, objects, options);
  const fs::path objects_path =
      sim::write_generated_world(l.generated, dir / "world.yaml", options);
  l.world = sim::load_world(dir / "world.yaml");
  EXPECT_EQ(fs::path(l.world.objects_file), objects_path);
  l.known = lookout::vision::load_objects_file(l.world.objects_file);
  return l;
}

bool inside(const Eigen::Vector3d& p, const sim::Box& b) {
  if (p.z() < b.position.z() || p.z() > b.position.z() + b.height) return false;
  const Eigen::Vector2d f = b.forward(), l(-f.y(), f.x());
  const Eigen::Vector2d d = p.head<2>() - b.position.head<2>();
  return std::abs(d.dot(f)) < b.depth / 2 && std::abs(d.dot(l)) < b.width / 2;
}

// A free line from the camera at `node` to the centre of the object's front face: no wall
// between, no furniture or other object on the way (sampled every centimetre).
bool line_of_sight(const sim::World& w, const sim::NavNode& node, const sim::SimObject& o) {
  const Eigen::Vector2d face = o.box.position.head<2>() + o.box.forward() * (o.box.depth / 2);
  for (const auto& wall : w.walls) {
    if (sim::segments_intersect(node.position, face, wall.a, wall.b)) return false;
  }
  const Eigen::Vector3d from(node.position.x(), node.position.y(), w.camera.mount_height);
  const Eigen::Vector3d to(face.x(), face.y(), o.box.position.z() + o.box.height / 2);
  const double len = (to - from).norm();
  for (double t = 0; t < len - 0.02; t += 0.01) {
    const Eigen::Vector3d q = from + (to - from) * (t / len);
    for (const auto& f : w.furniture) {
      if (inside(q, f.box)) return false;
    }
    for (const auto& other : w.objects) {
      if (&other != &o && inside(q, other.box)) return false;
    }
  }
  return true;
}

std::string file_name(const std::string& path) {
  return fs::path(path).filename().string();
}

bool connected(const sim::NavGraph& g) {
  std::map<int, std::vector<int>> adj;
  for (const auto& e : g.edges) {
    adj[e.a].push_back(e.b);
    adj[e.b].push_back(e.a);
  }
  std::set<int> seen{g.nodes.front().id};
  std::vector<int> todo{g.nodes.front().id};
  while (!todo.empty()) {
    const int n = todo.back();
    todo.pop_back();
    for (int m : adj[n]) {
      if (seen.insert(m).second) todo.push_back(m);
    }
  }
  return seen.size() == g.nodes.size();
}

}  // namespace

TEST(WorldGenerator, ThePhotoPoolLeavesOutTheVisionBackgrounds) {
  const auto pool = sim::generator_object_photos();
  EXPECT_GE(pool.size(), 20u);
  for (const auto& background : sim::vision_background_photos()) {
    EXPECT_EQ(std::count(pool.begin(), pool.end(), background), 0) << background;
  }
  // The vision component's defaults (components/search/vision.cpp) are these four.
  EXPECT_EQ(sim::vision_background_photos(),
            (std::vector<std::string>{"graf1.png", "leuvenA.jpg", "messi5.jpg", "stuff.jpg"}));
  for (const auto& p : pool) {
    EXPECT_TRUE(fs::exists(sim::GeneratorOptions{}.photo_dir + "/" + p)) << p;
  }
}

TEST(WorldGenerator, SeedsZeroToTwentyNineLoadAndHoldUp) {
  const auto backgrounds = sim::vision_background_photos();
  std::set<std::string> furniture_kinds;
  std::set<int> yaws;
  int on_floor = 0, raised = 0, changed = 0, placed = 0;
  for (std::uint32_t seed = 0; seed < 30; ++seed) {
    const int rooms = 1 + static_cast<int>(seed % 4);
    SCOPED_TRACE("seed " + std::to_string(seed) + ", " + std::to_string(rooms) + " rooms");
    Loaded l;
    ASSERT_NO_THROW(l = generate_and_load(seed, rooms, sim::default_generated_objects(rooms)));
    const auto& w = l.world;
    const auto& g = l.generated;
    ASSERT_EQ(static_cast<int>(g.rooms.size()), rooms);
    ASSERT_EQ(w.objects.size(), static_cast<std::size_t>(sim::default_generated_objects(rooms)));
    placed += static_cast<int>(w.objects.size());

    // Navigation graph: connected, door nodes between rooms, nodes clear of furniture.
    EXPECT_TRUE(connected(w.graph));
    EXPECT_GE(static_cast<int>(w.doors.size()), rooms - 1);
    for (const auto& n : w.graph.nodes) {
      for (const auto& f : w.furniture) {
        if (f.box.position.z() > 0.5) continue;
        const auto fp = f.box.footprint();
        double d = sim::point_in_polygon(n.position, fp) ? 0.0 : 1e9;
        for (std::size_t i = 0; i < fp.size(); ++i)
          d = std::min(d, sim::point_segment_distance(n.position, fp[i], fp[(i + 1) % 4]));
        EXPECT_GE(d, 0.45) << "node " << n.id << " by " << f.id;
      }
    }
    for (const auto& room : g.rooms) {
      const bool has_node = std::any_of(w.graph.nodes.begin(), w.graph.nodes.end(), [&](auto& n) {
        return !n.door && n.position.x() > room.min.x() && n.position.x() < room.max.x() &&
               n.position.y() > room.min.y() && n.position.y() < room.max.y();
      });
      EXPECT_TRUE(has_node) << room.name;
    }
    for (const auto& f : w.furniture)
      furniture_kinds.insert(f.id.substr(0, f.id.find_first_of("0123456789")));

    // Objects file: the placed objects and the absent ones, nothing else.
    std::set<std::string> known_names;
    for (const auto& k : l.known) known_names.insert(k.name);
    EXPECT_EQ(known_names.size(), g.placed.size() + g.absent.size());
    EXPECT_GE(g.absent.size(), 1u);
    EXPECT_LE(g.absent.size(), 2u);
    for (const auto& a : g.absent) {
      EXPECT_TRUE(known_names.count(a)) << a;
      EXPECT_EQ(w.find_object(a), nullptr) << a << " is absent but in the world";
    }
    EXPECT_FALSE(g.appearance_changed.empty());

    for (const auto& o : w.objects) {
      SCOPED_TRACE(o.name);
      EXPECT_TRUE(known_names.count(o.name));
      const auto k = std::find_if(l.known.begin(), l.known.end(),
                                  [&](const auto& k) { return k.name == o.name; });
      ASSERT_NE(k, l.known.end());
      EXPECT_DOUBLE_EQ(k->width_m, o.box.width);
      EXPECT_DOUBLE_EQ(k->height_m, o.box.height);
      // Photos: never a background; the trained one differs from the rendered one exactly for
      // the appearance-changed objects.
      const std::string rendered = file_name(o.texture.texture_path);
      const std::string trained = file_name(k->photos.front().path);
      for (const auto& b : backgrounds) {
        EXPECT_NE(rendered, b);
        EXPECT_NE(trained, b);
      }
      const bool is_changed =
          std::count(g.appearance_changed.begin(), g.appearance_changed.end(), o.name) > 0;
      EXPECT_EQ(rendered != trained, is_changed) << rendered << " / " << trained;
      changed += is_changed ? 1 : 0;
      // Size plausible for the photo: the face has the (cropped) photo's aspect, a sensible size.
      cv::Mat photo = cv::imread(o.texture.texture_path);
      ASSERT_FALSE(photo.empty());
      if (const auto& c = o.texture.texture_crop; !c.empty()) {
        photo = photo(cv::Rect(c[0], c[1], c[2], c[3]));
      }
      EXPECT_NEAR(o.box.width / o.box.height, static_cast<double>(photo.cols) / photo.rows,
                  0.02 * photo.cols / photo.rows);
      EXPECT_GE(std::max(o.box.width, o.box.height), 0.1);
      EXPECT_LE(std::max(o.box.width, o.box.height), 0.65);
      // Inside one room, clear of furniture (resting on it is fine) and of the other objects.
      const auto fp = o.box.footprint();
      const bool in_room = std::any_of(g.rooms.begin(), g.rooms.end(), [&](const auto& r) {
        return std::all_of(fp.begin(), fp.end(), [&](const Eigen::Vector2d& v) {
          return v.x() > r.min.x() && v.x() < r.max.x() && v.y() > r.min.y() && v.y() < r.max.y();
        });
      });
      EXPECT_TRUE(in_room);
      for (const auto& f : w.furniture)
        EXPECT_FALSE(sim::boxes_intersect(o.box, f.box, 0.001)) << f.id;
      (o.box.position.z() == 0.0 ? on_floor : raised) += 1;
      yaws.insert(static_cast<int>(std::lround(o.box.yaw * 180 / M_PI)));
      // Reachable: a node within 4 m sees the object's face with nothing in between.
      const bool seen = std::any_of(w.graph.nodes.begin(), w.graph.nodes.end(), [&](auto& n) {
        return (n.position - o.box.position.head<2>()).norm() <= 4.0 && line_of_sight(w, n, o);
      });
      EXPECT_TRUE(seen);
    }
  }
  // Varied: every kind of furniture, objects on the floor and raised, many yaws, about a third
  // trained from the other photo of a pair.
  for (const char* kind : {"table", "shelf", "counter", "cabinet", "poster"})
    EXPECT_TRUE(furniture_kinds.count(kind)) << kind;
  EXPECT_GT(on_floor, 10);
  EXPECT_GT(raised, 10);
  EXPECT_GT(yaws.size(), 20u);
  EXPECT_GT(changed, placed / 5);
  EXPECT_LT(changed, placed / 2);
}

// An appearance pair's trained photo shows the extent the rendered one shows: SIFT matches
// between the rendered crop and the trained one, on one homography, map the rendered crop's
// corners onto the trained crop's, so the object's width x height holds for both and its
// distance from the trained photo's pixels is right. Four rooms place every pair.
TEST(WorldGenerator, AppearancePairsShowTheSameExtentInBothPhotos) {
  const Loaded l = generate_and_load(3, 4, sim::default_generated_objects(4));
  std::set<std::string> checked;
  for (const auto& name : l.generated.appearance_changed) {
    SCOPED_TRACE(name);
    const sim::SimObject* o = l.world.find_object(name);
    ASSERT_NE(o, nullptr);
    const auto k =
        std::find_if(l.known.begin(), l.known.end(), [&](const auto& k) { return k.name == name; });
    ASSERT_NE(k, l.known.end());
    cv::Mat rendered = cv::imread(o->texture.texture_path);
    ASSERT_FALSE(rendered.empty());
    const auto& c = o->texture.texture_crop;
    ASSERT_EQ(c.size(), 4u);
    rendered = rendered(cv::Rect(c[0], c[1], c[2], c[3]));
    const cv::Mat& trained = k->photo();
    // From the photos' own resolution (no doubling): the aloe's 1212 x 1106 crops are large.
    const auto matches =
        lookout::vision::match_sift(lookout::vision::extract_sift(rendered, cv::Mat(), false),
                                    lookout::vision::extract_sift(trained, cv::Mat(), false), 0.8);
    lookout::vision::PhotoModel face;
    face.roi = cv::Rect(0, 0, rendered.cols, rendered.rows);
    std::vector<cv::Point2f> outline;
    const auto inliers = lookout::vision::geometric_inliers(
        matches, face, lookout::vision::VisionOptions{}, &outline);
    EXPECT_GE(inliers.size(), 100u) << "of " << matches.size();
    ASSERT_EQ(outline.size(), 4u);
    const std::vector<cv::Point2f> frame{{0, 0},
                                         {float(trained.cols), 0},
                                         {float(trained.cols), float(trained.rows)},
                                         {0, float(trained.rows)}};
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NEAR(outline[i].x, frame[i].x, 0.04 * trained.cols) << "corner " << i;
      EXPECT_NEAR(outline[i].y, frame[i].y, 0.04 * trained.rows) << "corner " << i;
    }
    // The mapped width and height, the size-to-pixel relation, within 2%.
    const double w = (cv::norm(outline[1] - outline[0]) + cv::norm(outline[2] - outline[3])) / 2;
    const double h = (cv::norm(outline[3] - outline[0]) + cv::norm(outline[2] - outline[1])) / 2;
    EXPECT_NEAR(w / trained.cols, 1.0, 0.02);
    EXPECT_NEAR(h / trained.rows, 1.0, 0.02);
    EXPECT_NEAR(o->box.width / o->box.height, static_cast<double>(trained.cols) / trained.rows,
                0.02 * trained.cols / trained.rows);
    checked.insert(name);
  }
  EXPECT_EQ(checked, (std::set<std::string>{"aloe", "basketball", "rubberwhale"}));
  // The pairs no homography relates are never trained from their second photo.
  const auto pool = sim::generator_object_photos();
  for (const char* refused : {"aero3.jpg", "Blender_Suzanne2.jpg"})
    EXPECT_EQ(std::count(pool.begin(), pool.end(), refused), 0) << refused;
}

TEST(WorldGenerator, SameSeedSameBytesOtherSeedsDiffer) {
  const auto a = sim::generate_world(7, 3, 6);
  const auto b = sim::generate_world(7, 3, 6);
  EXPECT_EQ(a.world_yaml, b.world_yaml);
  EXPECT_EQ(a.objects_yaml, b.objects_yaml);
  std::set<std::string> worlds{a.world_yaml};
  for (std::uint32_t seed = 0; seed < 10; ++seed)
    if (seed != 7) worlds.insert(sim::generate_world(seed, 3, 6).world_yaml);
  EXPECT_EQ(worlds.size(), 10u);  // seed 7 and nine others
  EXPECT_NE(sim::generate_world(8, 3, 6).objects_yaml, a.objects_yaml);
}

TEST(WorldGenerator, RefusesArgumentsOutOfRange) {
  EXPECT_THROW(sim::generate_world(1, 0, 3), std::invalid_argument);
  EXPECT_THROW(sim::generate_world(1, sim::kMaxGeneratedRooms + 1, 3), std::invalid_argument);
  EXPECT_THROW(sim::generate_world(1, 2, 0), std::invalid_argument);
  EXPECT_THROW(sim::generate_world(1, 2, sim::kMaxGeneratedObjects + 1), std::invalid_argument);
}

TEST(WorldGenerator, LimitsGenerate) {
  // The extremes of the arguments still make valid worlds.
  for (const auto& [rooms, objects] : {std::pair{1, 1}, std::pair{1, 8}, std::pair{6, 16},
                                       std::pair{2, sim::kMaxGeneratedObjects}}) {
    SCOPED_TRACE(std::to_string(rooms) + " rooms, " + std::to_string(objects) + " objects");
    Loaded l;
    ASSERT_NO_THROW(l = generate_and_load(500, rooms, objects));
    EXPECT_EQ(l.world.objects.size(), static_cast<std::size_t>(objects));
  }
}
