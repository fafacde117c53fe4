// lookout-world: worlds nobody tuned for (issue 23; docs/world_format.md, Generated worlds).
//
//   lookout world generate --seed N [--rooms K] [--objects M] [--building] --out FILE
//
// writes the world FILE and its objects file beside it (FILE's stem + ".objects.yaml"), which
// the world names with its `objects_file` key; the same seed writes the same bytes.
//
//   lookout world map --world FILE --out map.yaml [--resolution M]
//
// writes the map a robot would save in that world, as a ROS map_server map (map.yaml and a PGM
// beside it, FILE's stem + ".pgm"): the simulator's laser map (drivers/sim/laser_map.hpp, what
// it publishes on /map), occupied black, free white, unknown grey.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include "drivers/sim/laser_map.hpp"
#include "drivers/sim/world.hpp"
#include "drivers/sim/world_generator.hpp"
#include "tools/cli.hpp"

namespace {

int usage(const std::string& error) {
  std::cerr << "lookout world: " << error
            << "\nusage: lookout world generate --seed N [--rooms K] [--objects M] [--building] "
               "--out FILE\n"
               "       lookout world map --world FILE --out map.yaml [--resolution M]\n"
               "  --seed N     0.."
            << 0xffffffffu
            << " (the same seed gives the same world)\n"
               "  --rooms K    "
            << lookout::sim::kMinGeneratedRooms << ".." << lookout::sim::kMaxGeneratedRooms
            << " (default 2; above " << lookout::sim::kMaxGridRooms
            << ": a building of corridors with the rooms on them)\n"
               "  --building   the building layout for fewer rooms too\n"
               "  --objects M  objects placed, "
            << lookout::sim::kMinGeneratedObjects << ".." << lookout::sim::kMaxGeneratedObjects
            << " (default 3 per room); the objects file adds one or two absent ones\n"
               "  --out FILE   the world file; its objects file is written beside it\n"
               "map: the simulator's laser map of the world as a map_server map (map.yaml and "
               "its PGM)\n"
               "  --resolution M  cell size (default 0.05)\n";
  return 2;
}

// The laser map as map_server saves one (map_saver's trinary image: 0 occupied, 254 free, 205
// unknown; the image's top row is the map's last).
void write_map(const lookout::sim::LaserMap& m, const std::filesystem::path& yaml) {
  std::filesystem::path image = yaml;
  image.replace_extension(".pgm");
  std::ofstream pgm(image, std::ios::binary);
  pgm << "P5\n" << m.width << " " << m.height << "\n255\n";
  for (int row = m.height - 1; row >= 0; --row)
    for (int col = 0; col < m.width; ++col) {
      const int8_t v = m.cells[static_cast<std::size_t>(row) * m.width + col];
      pgm.put(static_cast<char>(v < 0 ? 205 : v >= 50 ? 0 : 254));
    }
  if (!pgm.good()) throw std::runtime_error("cannot write " + image.string());
  std::ofstream out(yaml);
  char origin[128];
  std::snprintf(origin, sizeof origin, "[%.6g, %.6g, 0.0]", m.origin.x(), m.origin.y());
  out << "image: " << image.filename().string() << "\nresolution: " << m.resolution
      << "\norigin: " << origin
      << "\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\nmode: trinary\n";
  if (!out.good()) throw std::runtime_error("cannot write " + yaml.string());
}

int map_command(int argc, char** argv) {
  std::string world_file, out_file;
  double resolution = 0.05;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string flag = argv[i];
      if (i + 1 >= argc) return usage(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--world") {
        world_file = value;
      } else if (flag == "--out") {
        out_file = value;
      } else if (flag == "--resolution") {
        resolution = lookout::tools::parse_number(flag, value);
        if (resolution < 0.005 || resolution > 1.0)
          return usage("--resolution: " + value + " m is not in [0.005, 1]");
      } else {
        return usage("unknown option " + flag);
      }
    }
  } catch (const std::invalid_argument& e) {
    return usage(e.what());
  }
  if (world_file.empty()) return usage("--world is required");
  if (out_file.empty()) return usage("--out is required");
  try {
    const auto world = lookout::sim::load_world(world_file);
    const auto m = lookout::sim::build_laser_map(world, resolution);
    write_map(m, out_file);
    std::cout << "map: " << out_file << " (" << m.width << " x " << m.height << " cells of "
              << resolution << " m)\n";
  } catch (const std::exception& e) {
    std::cerr << "lookout world: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  namespace sim = lookout::sim;
  using lookout::tools::parse_integer;
  const std::string verb = argc > 1 ? argv[1] : "";
  if (verb == "--help" || verb == "-h") {
    usage("generated worlds with their objects files");
    return 0;
  }
  if (verb == "map") return map_command(argc, argv);
  if (verb != "generate")
    return usage(verb.empty() ? "a command is required" : "unknown command '" + verb + "'");
  long long seed = -1;
  int rooms = 2, objects = -1;
  bool building = false;
  std::string out_file;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        usage("generated worlds with their objects files");
        return 0;
      }
      if (flag == "--building") {
        building = true;
        continue;
      }
      if (i + 1 >= argc) return usage(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--seed") {
        seed = parse_integer(flag, value, 0, 0xffffffffLL);
      } else if (flag == "--rooms") {
        rooms = static_cast<int>(
            parse_integer(flag, value, sim::kMinGeneratedRooms, sim::kMaxGeneratedRooms));
      } else if (flag == "--objects") {
        objects = static_cast<int>(
            parse_integer(flag, value, sim::kMinGeneratedObjects, sim::kMaxGeneratedObjects));
      } else if (flag == "--out") {
        out_file = value;
      } else {
        return usage("unknown option " + flag);
      }
    }
  } catch (const std::invalid_argument& e) {
    return usage(e.what());
  }
  if (seed < 0) return usage("--seed is required");
  if (out_file.empty()) return usage("--out is required");
  const std::filesystem::path out(out_file);
  if (out.filename().empty() || out.extension() == ".")
    return usage("--out: '" + out_file + "' is not a file name");
  if (!out.parent_path().empty() && !std::filesystem::is_directory(out.parent_path()))
    return usage("--out: folder '" + out.parent_path().string() + "' does not exist");
  if (objects < 0) objects = sim::default_generated_objects(rooms);
  try {
    sim::GeneratorOptions options;
    options.objects_file = out.stem().string() + ".objects.yaml";
    options.building = building;
    const auto world =
        sim::generate_world(static_cast<std::uint32_t>(seed), rooms, objects, options);
    const auto objects_path = sim::write_generated_world(world, out, options);
    std::cout << "world: " << out.string() << "\nobjects file: " << objects_path.string()
              << "\nrooms: " << world.rooms.size();
    if (!world.corridors.empty()) std::cout << "\ncorridor segments: " << world.corridors.size();
    std::cout << "\nplaced:";
    for (const auto& n : world.placed) std::cout << " " << n;
    std::cout << "\nabsent:";
    for (const auto& n : world.absent) std::cout << " " << n;
    std::cout << "\ntrained from another photo:";
    for (const auto& n : world.appearance_changed) std::cout << " " << n;
    std::cout << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lookout world: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
