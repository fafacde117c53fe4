// Generated worlds (issue 23): valid, varied worlds nobody tuned for, deterministic per seed.
// One to several rectangular rooms on a grid with doorways between them, furniture as clutter
// (tables, shelves, counters, cabinets, posters), a connected navigation graph with door nodes,
// and objects on floors, tables and shelves made from a pool of opencv-doc photos that leaves out
// the vision component's background photos. Each world comes with its objects file, which also
// names one or two objects the world does not hold (absent: a search must never report them),
// and trains about a third of the objects from another photo of the same scene than the one the
// simulator renders (appearance change), both photos cropped to the extent they both show, so
// that the object's size holds for either. docs/world_format.md, "Generated worlds".
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

namespace lookout::sim {

struct GeneratorOptions {
  // Folder of the photos (Debian's opencv-doc examples); written as the world's texture_dir.
  std::string photo_dir = "/usr/share/doc/opencv-doc/examples/data";
  // The objects file's name as the world's `objects_file` key gives it (relative to the world).
  std::string objects_file = "objects.yaml";
  // The building layout (corridors with offices on them) even for kMaxGridRooms rooms or fewer.
  bool building = false;
};

// A room of a generated world: an axis-aligned rectangle (map frame, metres).
struct GeneratedRoom {
  std::string name;
  Eigen::Vector2d min{0, 0};
  Eigen::Vector2d max{0, 0};
};

struct GeneratedWorld {
  std::string world_yaml;    // the world file's text (docs/world_format.md)
  std::string objects_yaml;  // the objects file's text (docs/objects_format.md)
  std::vector<GeneratedRoom> rooms;
  std::vector<GeneratedRoom> corridors;  // the building layout's corridor segments
  std::vector<std::string> placed;       // names of the objects the world holds
  std::vector<std::string> absent;       // in the objects file only
  // Placed objects the objects file trains from another photo than the one the world renders.
  std::vector<std::string> appearance_changed;
};

// Limits of generate_world's arguments.
constexpr int kMinGeneratedRooms = 1;
constexpr int kMaxGeneratedRooms = 2000;
// Up to this many rooms a grid of rooms with doorways between them; above it (or with
// GeneratorOptions::building) a building: branch corridors off a spine corridor, offices on both
// sides, one doorway from each office to its corridor, corridors cut into segments by doorways
// (each a room of the graph); the `rooms` are the offices.
constexpr int kMaxGridRooms = 6;
constexpr int kMinGeneratedObjects = 1;
constexpr int kMaxGeneratedObjects = 16;
// Objects when none are asked for: three per room, at most kMaxGeneratedObjects.
int default_generated_objects(int rooms);

// The photos generated objects may be made of (file names in photo_dir), and those the vision
// component trains its thresholds against (components/search/vision.cpp's `backgrounds`), which
// no generated object uses.
std::vector<std::string> generator_object_photos();
std::vector<std::string> vision_background_photos();

// The world of `seed` with `rooms` rooms and `objects` placed objects: same arguments, same
// bytes. Throws std::invalid_argument on arguments outside the limits above.
GeneratedWorld generate_world(std::uint32_t seed, int rooms, int objects,
                              const GeneratorOptions& options = {});

// Writes world.world_yaml to `world_file` and world.objects_yaml beside it under the name the
// world gives (options.objects_file). Throws std::runtime_error when a file cannot be written.
// Returns the objects file's path.
std::filesystem::path write_generated_world(const GeneratedWorld& world,
                                            const std::filesystem::path& world_file,
                                            const GeneratorOptions& options = {});

}  // namespace lookout::sim
