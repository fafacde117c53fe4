// The objects a search asks for, among those the robot knows (the objects file,
// vision/objects_file.hpp).
#pragma once

#include <string>
#include <vector>

#include "vision/objects_file.hpp"

namespace lookout::search {

using vision::KnownObject;

// The entries named in `wanted` (all when empty); throws std::invalid_argument naming an
// unknown object and listing the known ones.
std::vector<KnownObject> select_objects(const std::vector<KnownObject>& all,
                                        const std::vector<std::string>& wanted);

}  // namespace lookout::search
