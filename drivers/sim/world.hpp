// The simulated world: walls, furniture boxes, doors, the navigation graph, the objects to search
// for, and the robot's sensor options, loaded from a YAML world file (docs/world_format.md).
// Loading validates everything; every error names the file, the line and the key.
// Units: metres, map frame (x forward/east, y left/north, z up); yaw_deg in degrees as written.
#pragma once

#include "common/yaml_reader.hpp"

#include "drivers/sim/options.hpp"
#include "drivers/sim/texture.hpp"

#include <Eigen/Core>

#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lookout::sim {

// A malformed world file. what() reads "<file>:<line>: <key>: <message>".
class WorldError : public common::YamlError {
 public:
  using YamlError::YamlError;
};

// What a surface looks like: a photograph (stretched over the face, or tiled) or a plain colour.
struct Surface {
  std::string texture_path;                // empty for a plain colour; absolute after loading
  std::vector<int> texture_crop;           // x, y, w, h of the photo used; empty: all of it
  std::shared_ptr<const Texture> texture;  // never null after loading (solid colour if no photo)
  Color color;                             // the plain colour, or the photo's mean colour
};

// A vertical wall between two floor points, seen from both sides.
struct Wall {
  std::string id;
  Eigen::Vector2d a{0, 0};
  Eigen::Vector2d b{0, 0};
  double height = 2.5;
  Surface surface;
  double tile_width = 0.0;  // metres one copy of the photo spans along the wall; 0: stretched
};

// An oriented box standing on (or floating above) the floor. `position` is the centre of its
// bottom face; its front face (width x height) faces `yaw` (radians, 0 = +x); depth is along yaw.
struct Box {
  Eigen::Vector3d position{0, 0, 0};
  double yaw = 0.0;
  double width = 0.0;
  double height = 0.0;
  double depth = 0.0;
  // The four footprint corners, counter-clockwise, starting front-right.
  std::vector<Eigen::Vector2d> footprint() const;
  Eigen::Vector2d forward() const;  // unit vector the front face looks along
};

// Furniture, posters (thin boxes on walls) and other clutter: a box whose front face shows
// `front` and whose other faces have `color`.
struct Furniture {
  std::string id;
  Box box;
  Surface front;
  Color color;
};

// A doorway: the opening at a door node of the navigation graph.
struct Door {
  std::string id;
  int node = 0;
  double width = 0.9;
};

struct NavNode {
  int id = 0;
  Eigen::Vector2d position{0, 0};
  bool door = false;
};

struct NavEdge {
  int a = 0;
  int b = 0;
};

struct NavGraph {
  std::vector<NavNode> nodes;
  std::vector<NavEdge> edges;
  const NavNode* find(int id) const;  // nullptr when absent
};

// An object to search for. The photograph covers the front face; the other faces have the
// photo's mean colour. Its pose is ground truth: only evaluation and tests may read it.
struct SimObject {
  std::string name;
  Box box;
  Surface texture;
  bool unique = true;
};

struct World {
  std::string source;  // the world file's path (or the name given to parse_world)
  std::string name;
  std::string objects_file;  // the objects file it names (made with), resolved; empty if none
  Surface floor;
  Surface ceiling;
  double ceiling_height = 2.6;
  std::vector<Wall> walls;
  std::vector<Furniture> furniture;
  std::vector<Door> doors;
  NavGraph graph;
  std::vector<SimObject> objects;
  int start_node = 0;
  double start_yaw = 0.0;  // radians
  CameraOptions camera;
  PtzOptions ptz;
  LaserOptions laser;
  BaseOptions base;

  const SimObject* find_object(const std::string& name) const;  // nullptr when absent
};

// Reads, parses and validates a world file; textures are loaded. Throws WorldError.
World load_world(const std::filesystem::path& path);

// Same for YAML text; `source` names it in errors, and relative paths resolve against its folder.
World parse_world(const std::string& yaml_text, const std::filesystem::path& source);

}  // namespace lookout::sim
