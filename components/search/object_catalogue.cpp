#include "components/search/object_catalogue.hpp"

#include <algorithm>
#include <stdexcept>

namespace lookout::search {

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
