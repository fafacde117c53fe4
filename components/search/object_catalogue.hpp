// The objects the robot knows: name, real size, uniqueness and a photograph of the object to
// train vision with. Read from the objects of a world file (docs/world_format.md) — only these
// fields; where an object stands in that world is never read, so the search learns nothing of
// the scene it searches.
#pragma once

#include <opencv2/core.hpp>

#include <string>
#include <vector>

namespace lookout::search {

struct KnownObject {
  std::string name;
  double width_m = 0.0;
  double height_m = 0.0;
  bool unique = true;
  cv::Mat photo;  // BGR, the texture of the object's front face
};

// Throws the world parser's error (file, line, key) on a malformed file.
std::vector<KnownObject> load_catalogue(const std::string& world_file);

// The entries named in `wanted` (all when empty); throws std::invalid_argument naming an
// unknown object and listing the known ones.
std::vector<KnownObject> select_objects(const std::vector<KnownObject>& all,
                                        const std::vector<std::string>& wanted);

}  // namespace lookout::search
