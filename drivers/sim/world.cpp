#include "drivers/sim/world.hpp"

#include "drivers/sim/geometry.hpp"
#include "drivers/sim/ray_grid.hpp"

#include "common/yaml_reader.hpp"
#include "planning/graph_file.hpp"

#include <yaml-cpp/yaml.h>
#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <numbers>
#include <set>
#include <sstream>
#include <unordered_map>

namespace lookout::sim {

namespace fs = std::filesystem;

std::vector<Eigen::Vector2d> Box::footprint() const {
  const Eigen::Vector2d f = forward();
  const Eigen::Vector2d l(-f.y(), f.x());
  const Eigen::Vector2d c = position.head<2>();
  const double hd = depth / 2, hw = width / 2;
  return {c + f * hd - l * hw, c + f * hd + l * hw, c - f * hd + l * hw, c - f * hd - l * hw};
}

Eigen::Vector2d Box::forward() const {
  return {std::cos(yaw), std::sin(yaw)};
}

const NavNode* NavGraph::find(int id) const {
  for (const auto& n : nodes) {
    if (n.id == id) return &n;
  }
  return nullptr;
}

const SimObject* World::find_object(const std::string& name) const {
  for (const auto& o : objects) {
    if (o.name == name) return &o;
  }
  return nullptr;
}

namespace {

constexpr double kDegToRad = std::numbers::pi / 180.0;
// Penetration below this is touching (an object resting on a table), not intersecting.
constexpr double kContactTolerance = 1e-3;
constexpr double kNodeWallClearance = 0.15;

using common::line_of;

class Parser : public common::YamlReader {
 public:
  Parser(std::string file, fs::path base_dir)
      : YamlReader(file,
                   [](const std::string& f, int line, const std::string& key,
                      const std::string& message) { throw WorldError(f, line, key, message); }),
        base_dir_(std::move(base_dir)) {}

  World parse(const YAML::Node& root);

 private:
  static std::string join(const std::string& path, const std::string& key) {
    return common::join_key(path, key);
  }

  Color color(const YAML::Node& n, const std::string& key) const {
    const auto v = numbers(n, key, 3, 3);
    for (double c : v) {
      if (c < 0 || c > 255) fail(n, key, "colour components must be in [0, 255]");
    }
    return {static_cast<std::uint8_t>(v[0]), static_cast<std::uint8_t>(v[1]),
            static_cast<std::uint8_t>(v[2])};
  }

  // A surface from `texture` (+ optional `texture_crop`) or `color` keys of `map`.
  Surface surface(const YAML::Node& map, const std::string& path, Color fallback) {
    Surface s;
    s.color = fallback;
    if (map["color"]) s.color = color(map["color"], join(path, "color"));
    const YAML::Node tex = map["texture"];
    if (!tex) {
      if (map["texture_crop"])
        fail(map["texture_crop"], join(path, "texture_crop"), "needs a texture");
      s.texture = Texture::solid(s.color);
      return s;
    }
    const std::string key = join(path, "texture");
    fs::path p = text(tex, key);
    if (p.is_relative()) p = texture_dir_ / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      fail(tex, key, "texture file '" + p.string() + "' does not exist");
    std::string crop_id;
    std::optional<cv::Rect> crop;
    if (const YAML::Node c = map["texture_crop"]) {
      const auto v = pixel_rect(c, join(path, "texture_crop"));
      crop = cv::Rect(v[0], v[1], v[2], v[3]);
      crop_id = "#" + std::to_string(crop->x) + "," + std::to_string(crop->y) + "," +
                std::to_string(crop->width) + "," + std::to_string(crop->height);
    }
    const std::string cache_key = p.string() + crop_id;
    auto it = cache_.find(cache_key);
    if (it == cache_.end()) {
      cv::Mat img = cv::imread(p.string(), cv::IMREAD_COLOR);
      if (img.empty()) fail(tex, key, "texture file '" + p.string() + "' is not a readable image");
      if (crop) {
        crop_inside(map["texture_crop"], join(path, "texture_crop"),
                    {crop->x, crop->y, crop->width, crop->height}, img.cols, img.rows, "image");
        img = img(*crop).clone();
      }
      it = cache_.emplace(cache_key, Texture::from_image(img)).first;
    }
    s.texture_path = p.string();
    if (crop) s.texture_crop = {crop->x, crop->y, crop->width, crop->height};
    s.texture = it->second;
    if (!map["color"]) {
      const cv::Vec3f m = s.texture->average_bgr();
      s.color = {static_cast<std::uint8_t>(m[2]), static_cast<std::uint8_t>(m[1]),
                 static_cast<std::uint8_t>(m[0])};
    }
    return s;
  }

  Box box(const YAML::Node& map, const std::string& path) const {
    Box b;
    const auto pos = numbers(require(map, "position", path), join(path, "position"), 2, 3);
    b.position = {pos[0], pos[1], pos.size() > 2 ? pos[2] : 0.0};
    if (b.position.z() < 0) fail(map["position"], join(path, "position"), "z must not be negative");
    b.width = positive(require(map, "width", path), join(path, "width"));
    b.height = positive(require(map, "height", path), join(path, "height"));
    b.depth = positive(require(map, "depth", path), join(path, "depth"));
    if (map["yaw_deg"]) b.yaw = number(map["yaw_deg"], join(path, "yaw_deg")) * kDegToRad;
    return b;
  }

  template <typename Options>
  using Field = std::pair<const char*, std::function<void(Options&, double)>>;

  template <typename Options>
  Options options(const YAML::Node& root, const char* section,
                  const std::vector<Field<Options>>& fields) const {
    Options opts;
    const YAML::Node map = root[section];
    if (!map) return opts;
    if (!map.IsMap()) fail(map, section, "must be a mapping");
    for (const auto& kv : map) {
      const auto name = kv.first.as<std::string>();
      auto f = std::find_if(fields.begin(), fields.end(),
                            [&](const auto& field) { return name == field.first; });
      if (f == fields.end()) {
        std::string allowed;
        for (const auto& field : fields)
          allowed += std::string(allowed.empty() ? "" : ", ") + field.first;
        fail(kv.first, join(section, name), "unknown key (allowed: " + allowed + ")");
      }
      f->second(opts, number(kv.second, join(section, name)));
    }
    if (auto err = opts.validate()) {
      const YAML::Node at = map[err->key] ? map[err->key] : map;
      fail(at, join(section, err->key), err->message);
    }
    return opts;
  }

  void validate_geometry(const World& w) const;

  fs::path base_dir_;
  fs::path texture_dir_;
  std::map<std::string, std::shared_ptr<const Texture>> cache_;
  // The YAML nodes of each element, to point errors found after parsing at their lines.
  std::vector<YAML::Node> wall_nodes_, furniture_nodes_, door_nodes_, node_nodes_, edge_nodes_,
      object_nodes_;
  YAML::Node start_node_;
};

#define LOOKOUT_FIELD(Type, member)                   \
  Field<Type> {                                       \
#member, [](Type & o, double v) { o.member = v; } \
  }
#define LOOKOUT_INT_FIELD(Type, member)                                                 \
  Field<Type> {                                                                         \
#member, [](Type& o, double v) {                                                      \
      o.member = (v == std::floor(v) && std::abs(v) < 1e9) ? static_cast<int>(v) : -1; \
    } \
  }

World Parser::parse(const YAML::Node& root) {
  allow_keys(root, "",
             {"name", "texture_dir", "objects_file", "floor", "ceiling", "walls", "furniture",
              "doors", "nodes", "edges", "objects", "start", "camera", "ptz", "laser", "base"});
  World w;
  w.source = file();
  w.name = root["name"] ? text(root["name"], "name") : fs::path(file()).stem().string();
  texture_dir_ = base_dir_;
  if (root["texture_dir"]) {
    fs::path d = text(root["texture_dir"], "texture_dir");
    texture_dir_ = d.is_relative() ? base_dir_ / d : d;
    std::error_code ec;
    if (!fs::is_directory(texture_dir_, ec)) {
      fail(root["texture_dir"], "texture_dir",
           "folder '" + texture_dir_.lexically_normal().string() + "' does not exist");
    }
  }

  // The objects file the world was made with (what its robot knows); only named, never read here.
  if (root["objects_file"]) {
    fs::path f = text(root["objects_file"], "objects_file");
    if (f.is_relative()) f = base_dir_ / f;
    f = f.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(f, ec)) {
      fail(root["objects_file"], "objects_file", "file '" + f.string() + "' does not exist");
    }
    w.objects_file = f.string();
  }

  if (const YAML::Node f = root["floor"]) {
    allow_keys(f, "floor", {"color", "texture", "texture_crop"});
    w.floor = surface(f, "floor", {150, 140, 125});
  } else {
    w.floor = surface(YAML::Node(YAML::NodeType::Map), "floor", {150, 140, 125});
  }
  if (const YAML::Node c = root["ceiling"]) {
    allow_keys(c, "ceiling", {"height", "color", "texture", "texture_crop"});
    if (c["height"]) w.ceiling_height = positive(c["height"], "ceiling.height");
    w.ceiling = surface(c, "ceiling", {235, 235, 230});
  } else {
    w.ceiling = surface(YAML::Node(YAML::NodeType::Map), "ceiling", {235, 235, 230});
  }

  std::set<std::string> ids;
  auto unique_id = [&](const YAML::Node& n, const std::string& key, const std::string& id) {
    if (!ids.insert(id).second) fail(n, key, "id '" + id + "' is used twice");
  };
  auto list = [&](const char* key, bool required) {
    return YamlReader::list(root, key, "", required);
  };

  const YAML::Node walls = list("walls", true);
  for (std::size_t i = 0; i < walls.size(); ++i) {
    const YAML::Node n = walls[i];
    const std::string path = "walls[" + std::to_string(i) + "]";
    allow_keys(n, path,
               {"id", "from", "to", "height", "color", "texture", "texture_crop", "tile_width"});
    Wall wall;
    wall.id = n["id"] ? text(n["id"], join(path, "id")) : "wall" + std::to_string(i);
    unique_id(n["id"] ? n["id"] : n, join(path, "id"), wall.id);
    const auto a = numbers(require(n, "from", path), join(path, "from"), 2, 2);
    const auto b = numbers(require(n, "to", path), join(path, "to"), 2, 2);
    wall.a = {a[0], a[1]};
    wall.b = {b[0], b[1]};
    if ((wall.a - wall.b).norm() < 1e-6) fail(n["to"], join(path, "to"), "wall has zero length");
    if (n["height"]) wall.height = positive(n["height"], join(path, "height"));
    if (n["tile_width"]) wall.tile_width = positive(n["tile_width"], join(path, "tile_width"));
    wall.surface = surface(n, path, {225, 222, 215});
    w.walls.push_back(std::move(wall));
    wall_nodes_.push_back(n);
  }

  const YAML::Node furniture = list("furniture", false);
  for (std::size_t i = 0; i < furniture.size(); ++i) {
    const YAML::Node n = furniture[i];
    const std::string path = "furniture[" + std::to_string(i) + "]";
    allow_keys(n, path,
               {"id", "position", "yaw_deg", "width", "height", "depth", "color", "texture",
                "texture_crop"});
    Furniture f;
    f.id = text(require(n, "id", path), join(path, "id"));
    unique_id(n["id"], join(path, "id"), f.id);
    f.box = box(n, path);
    f.front = surface(n, path, {140, 110, 80});
    f.color = n["color"] ? color(n["color"], join(path, "color")) : f.front.color;
    w.furniture.push_back(std::move(f));
    furniture_nodes_.push_back(n);
  }

  // The graph section, read as a graph file is (planning/graph_file.hpp).
  planning::GraphSection section = planning::read_graph_section(*this, root);
  for (const auto& n : section.graph.nodes) w.graph.nodes.push_back({n.id, {n.x, n.y}, n.is_door});
  for (const auto& e : section.graph.edges) w.graph.edges.push_back({e.from, e.to});
  node_nodes_ = std::move(section.node_yaml);
  edge_nodes_ = std::move(section.edge_yaml);

  const YAML::Node doors = list("doors", false);
  for (std::size_t i = 0; i < doors.size(); ++i) {
    const YAML::Node n = doors[i];
    const std::string path = "doors[" + std::to_string(i) + "]";
    allow_keys(n, path, {"id", "node", "width"});
    Door d;
    d.id = text(require(n, "id", path), join(path, "id"));
    unique_id(n["id"], join(path, "id"), d.id);
    d.node = integer(require(n, "node", path), join(path, "node"));
    const NavNode* node = w.graph.find(d.node);
    if (!node)
      fail(n["node"], join(path, "node"), "node " + std::to_string(d.node) + " does not exist");
    if (!node->door) {
      fail(n["node"], join(path, "node"),
           "node " + std::to_string(d.node) + " is not marked door: true");
    }
    if (n["width"]) d.width = positive(n["width"], join(path, "width"));
    w.doors.push_back(d);
    door_nodes_.push_back(n);
  }

  const YAML::Node objects = list("objects", false);
  std::set<std::string> names;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    const YAML::Node n = objects[i];
    const std::string path = "objects[" + std::to_string(i) + "]";
    allow_keys(n, path,
               {"name", "texture", "texture_crop", "position", "yaw_deg", "width", "height",
                "depth", "unique"});
    SimObject o;
    o.name = text(require(n, "name", path), join(path, "name"));
    if (!names.insert(o.name).second) {
      fail(n["name"], join(path, "name"), "object name '" + o.name + "' is used twice");
    }
    require(n, "texture", path);
    o.box = box(n, path);
    o.texture = surface(n, path, {128, 128, 128});
    if (n["unique"]) o.unique = boolean(n["unique"], join(path, "unique"));
    w.objects.push_back(std::move(o));
    object_nodes_.push_back(n);
  }

  const YAML::Node start = require(root, "start", "");
  allow_keys(start, "start", {"node", "yaw_deg"});
  w.start_node = integer(require(start, "node", "start"), "start.node");
  if (!w.graph.find(w.start_node)) {
    fail(start["node"], "start.node", "node " + std::to_string(w.start_node) + " does not exist");
  }
  if (start["yaw_deg"]) w.start_yaw = number(start["yaw_deg"], "start.yaw_deg") * kDegToRad;

  w.camera = options<CameraOptions>(
      root, "camera",
      {LOOKOUT_INT_FIELD(CameraOptions, width), LOOKOUT_INT_FIELD(CameraOptions, height),
       LOOKOUT_FIELD(CameraOptions, hfov_deg), LOOKOUT_FIELD(CameraOptions, mount_height),
       LOOKOUT_FIELD(CameraOptions, mount_forward), LOOKOUT_FIELD(CameraOptions, noise_sigma),
       LOOKOUT_FIELD(CameraOptions, blur_sigma), LOOKOUT_FIELD(CameraOptions, lighting_variation)});
  w.ptz = options<PtzOptions>(
      root, "ptz",
      {LOOKOUT_FIELD(PtzOptions, pan_min_deg), LOOKOUT_FIELD(PtzOptions, pan_max_deg),
       LOOKOUT_FIELD(PtzOptions, tilt_min_deg), LOOKOUT_FIELD(PtzOptions, tilt_max_deg),
       LOOKOUT_FIELD(PtzOptions, zoom_min), LOOKOUT_FIELD(PtzOptions, zoom_max),
       LOOKOUT_FIELD(PtzOptions, pan_speed_deg_s), LOOKOUT_FIELD(PtzOptions, tilt_speed_deg_s),
       LOOKOUT_FIELD(PtzOptions, zoom_full_range_s)});
  w.laser = options<LaserOptions>(
      root, "laser",
      {LOOKOUT_FIELD(LaserOptions, fov_deg), LOOKOUT_INT_FIELD(LaserOptions, beams),
       LOOKOUT_FIELD(LaserOptions, mount_height), LOOKOUT_FIELD(LaserOptions, mount_forward),
       LOOKOUT_FIELD(LaserOptions, range_min), LOOKOUT_FIELD(LaserOptions, range_max),
       LOOKOUT_FIELD(LaserOptions, noise_sigma)});
  w.base = options<BaseOptions>(root, "base", {LOOKOUT_FIELD(BaseOptions, speed)});

  validate_geometry(w);
  return w;
}

#undef LOOKOUT_FIELD
#undef LOOKOUT_INT_FIELD

void Parser::validate_geometry(const World& w) const {
  // Each node, edge and door is tested against the walls and furniture near it (ray_grid.hpp),
  // in their order, so the first failure is the one testing every item gives: a building of a
  // thousand rooms has thousands of each.
  std::vector<RayGrid::Bounds> wall_bounds, furniture_bounds;
  for (const Wall& wall : w.walls)
    wall_bounds.push_back({wall.a.cwiseMin(wall.b), wall.a.cwiseMax(wall.b)});
  for (const Furniture& f : w.furniture) {
    RayGrid::Bounds b{Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity()),
                      Eigen::Vector2d::Constant(-std::numeric_limits<double>::infinity())};
    for (const Eigen::Vector2d& c : f.box.footprint()) {
      b.min = b.min.cwiseMin(c);
      b.max = b.max.cwiseMax(c);
    }
    furniture_bounds.push_back(b);
  }
  const RayGrid walls(wall_bounds), furniture(furniture_bounds);
  std::vector<std::uint32_t> near;
  auto around = [](const Eigen::Vector2d& p, double r) {
    return RayGrid::Bounds{p - Eigen::Vector2d::Constant(r), p + Eigen::Vector2d::Constant(r)};
  };
  std::unordered_map<int, const NavNode*> node_of;
  for (const NavNode& n : w.graph.nodes) node_of.emplace(n.id, &n);
  for (std::size_t i = 0; i < w.objects.size(); ++i) {
    const SimObject& o = w.objects[i];
    const std::string key = "objects[" + std::to_string(i) + "].position";
    const YAML::Node at = object_nodes_[i]["position"];
    const auto fp = o.box.footprint();
    for (const Wall& wall : w.walls) {
      if (o.box.position.z() < wall.height && segment_intersects_polygon(wall.a, wall.b, fp)) {
        fail(at, key, "object '" + o.name + "' is inside wall '" + wall.id + "'");
      }
    }
    for (const Furniture& f : w.furniture) {
      if (boxes_intersect(o.box, f.box, kContactTolerance)) {
        fail(at, key, "object '" + o.name + "' intersects furniture '" + f.id + "'");
      }
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (boxes_intersect(o.box, w.objects[j].box, kContactTolerance)) {
        fail(at, key, "object '" + o.name + "' intersects object '" + w.objects[j].name + "'");
      }
    }
    if (o.box.position.z() + o.box.height > w.ceiling_height) {
      fail(at, key, "object '" + o.name + "' reaches above the ceiling");
    }
  }
  for (std::size_t i = 0; i < w.graph.nodes.size(); ++i) {
    const NavNode& n = w.graph.nodes[i];
    const std::string key = "nodes[" + std::to_string(i) + "].position";
    const YAML::Node at = node_nodes_[i]["position"];
    walls.near(around(n.position, kNodeWallClearance), near);
    for (std::uint32_t k : near) {
      const Wall& wall = w.walls[k];
      if (point_segment_distance(n.position, wall.a, wall.b) < kNodeWallClearance) {
        fail(at, key,
             "node " + std::to_string(n.id) + " is closer than " +
                 std::to_string(kNodeWallClearance) + " m to wall '" + wall.id + "'");
      }
    }
    furniture.near(around(n.position, 0.0), near);
    for (std::uint32_t k : near) {
      const Furniture& f = w.furniture[k];
      if (f.box.position.z() < 0.5 && point_in_polygon(n.position, f.box.footprint())) {
        fail(at, key, "node " + std::to_string(n.id) + " is inside furniture '" + f.id + "'");
      }
    }
    for (const SimObject& o : w.objects) {
      if (o.box.position.z() < 0.5 && point_in_polygon(n.position, o.box.footprint())) {
        fail(at, key, "node " + std::to_string(n.id) + " is inside object '" + o.name + "'");
      }
    }
  }
  for (std::size_t i = 0; i < w.graph.edges.size(); ++i) {
    const NavEdge& e = w.graph.edges[i];
    const Eigen::Vector2d a = node_of.at(e.a)->position, b = node_of.at(e.b)->position;
    walls.near({a.cwiseMin(b), a.cwiseMax(b)}, near);
    for (std::uint32_t k : near) {
      const Wall& wall = w.walls[k];
      if (segments_intersect(a, b, wall.a, wall.b)) {
        fail(edge_nodes_[i], "edges[" + std::to_string(i) + "]",
             "edge " + std::to_string(e.a) + "-" + std::to_string(e.b) + " crosses wall '" +
                 wall.id + "'");
      }
    }
  }
  for (std::size_t i = 0; i < w.doors.size(); ++i) {
    const Door& d = w.doors[i];
    const Eigen::Vector2d p = node_of.at(d.node)->position;
    walls.near(around(p, std::max(0.0, d.width / 2 - 0.01)), near);
    for (std::uint32_t k : near) {
      const Wall& wall = w.walls[k];
      if (point_segment_distance(p, wall.a, wall.b) < d.width / 2 - 0.01) {
        fail(door_nodes_[i]["width"] ? door_nodes_[i]["width"] : door_nodes_[i],
             "doors[" + std::to_string(i) + "].width",
             "door '" + d.id + "' is blocked by wall '" + wall.id + "'");
      }
    }
  }
}

}  // namespace

World parse_world(const std::string& yaml_text, const fs::path& source) {
  fs::path dir = source.parent_path();
  if (dir.empty()) dir = ".";
  Parser parser(source.string(), dir);
  const YAML::Node root = common::YamlReader::parse(yaml_text, parser);
  try {
    return parser.parse(root);
  } catch (const YAML::Exception& e) {
    throw WorldError(source.string(), e.mark.line < 0 ? 0 : e.mark.line + 1, "(yaml)", e.msg);
  }
}

World load_world(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw WorldError(path.string(), 0, "(file)", "cannot open the world file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse_world(buffer.str(), path);
}

}  // namespace lookout::sim
