#include "components/search/object_catalogue.hpp"

#include <stdexcept>

#include "drivers/sim/world.hpp"

namespace lookout::search {

std::vector<KnownObject> load_catalogue(const std::string& world_file) {
  const sim::World world = sim::load_world(world_file);
  std::vector<KnownObject> out;
  for (const auto& o : world.objects) {
    KnownObject k;
    k.name = o.name;
    k.width_m = o.box.width;
    k.height_m = o.box.height;
    k.unique = o.unique;
    if (o.texture.texture) k.photo = o.texture.texture->image();
    out.push_back(std::move(k));
  }
  return out;
}

std::vector<KnownObject> select_objects(const std::vector<KnownObject>& all,
                                        const std::vector<std::string>& wanted) {
  if (wanted.empty()) return all;
  std::vector<KnownObject> out;
  for (const auto& name : wanted) {
    auto it =
        std::find_if(all.begin(), all.end(), [&](const KnownObject& k) { return k.name == name; });
    if (it == all.end()) {
      std::string known;
      for (const auto& k : all) known += (known.empty() ? "" : ", ") + k.name;
      throw std::invalid_argument("unknown object '" + name + "' (known: " + known + ")");
    }
    out.push_back(*it);
  }
  return out;
}

}  // namespace lookout::search
