// lookout-objects: the objects file (docs/objects_format.md) of a world's objects: each one's
// name, size, uniqueness and photo (with its crop), nothing of where it stands. The search reads
// objects files only; this is how a simulated world's objects become what its robot knows.
//
//   lookout objects --world FILE [--out FILE]     (default: standard output)
//   lookout objects --world FILE --named          the objects file the world names, if any
#include <fstream>
#include <iostream>
#include <string>

#include "drivers/sim/world.hpp"
#include "vision/objects_file.hpp"

namespace {

int usage(const std::string& error) {
  std::cerr << "lookout objects: " << error
            << "\nusage: lookout objects --world FILE [--out FILE]\n"
               "       lookout objects --world FILE --named\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string world_file, out_file;
  bool named = false;
  for (int i = 1; i < argc; ++i) {
    const std::string flag = argv[i];
    if (flag == "--help" || flag == "-h") {
      usage("the objects file of a world's objects");
      return 0;
    }
    if (flag == "--named") {
      named = true;
      continue;
    }
    if (i + 1 >= argc) return usage(flag + " needs a value");
    const std::string value = argv[++i];
    if (flag == "--world") {
      world_file = value;
    } else if (flag == "--out") {
      out_file = value;
    } else {
      return usage("unknown option " + flag);
    }
  }
  if (world_file.empty()) return usage("--world is required");
  try {
    const auto world = lookout::sim::load_world(world_file);
    if (named) {  // the file the world was made with (docs/world_format.md), if it names one
      if (!world.objects_file.empty()) std::cout << world.objects_file << "\n";
      return 0;
    }
    if (world.objects.empty())
      throw std::invalid_argument(world_file + ": the world has no objects");
    std::vector<lookout::vision::ObjectEntry> entries;
    for (const auto& o : world.objects) {
      if (o.texture.texture_path.empty()) {
        throw std::invalid_argument(world_file + ": object '" + o.name +
                                    "' has no photo (texture) to train with");
      }
      entries.push_back({o.name,
                         o.box.width,
                         o.box.height,
                         o.box.depth,
                         o.unique,
                         {{o.texture.texture_path, o.texture.texture_crop}}});
    }
    const std::string text = "# The objects of " + world.source + " (lookout objects).\n" +
                             lookout::vision::write_objects_file(entries);
    if (out_file.empty()) {
      std::cout << text;
      return 0;
    }
    std::ofstream out(out_file);
    out << text;
    if (!out.flush()) throw std::runtime_error("cannot write " + out_file);
    // Read back: what was written is a valid objects file.
    lookout::vision::load_objects_file(out_file);
    std::cerr << "lookout objects: wrote " << entries.size() << " objects to " << out_file << "\n";
  } catch (const std::exception& e) {
    std::cerr << "lookout objects: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
