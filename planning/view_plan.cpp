#include "planning/view_plan.hpp"

#include <algorithm>
#include <stdexcept>

namespace lookout::planning {

ViewPlan::ViewPlan(std::vector<std::string> object_names, std::vector<View> views)
    : object_names_(std::move(object_names)),
      views_(std::move(views)),
      dropped_(views_.size(), false),
      index_(object_names_.size()) {
  for (std::size_t v = 0; v < views_.size(); ++v) {
    auto& objs = views_[v].objects;
    auto& reach = views_[v].reach;
    if (!reach.empty() && reach.size() != objs.size())
      throw std::invalid_argument("view plan: view " + std::to_string(v) + " has " +
                                  std::to_string(reach.size()) + " reaches for " +
                                  std::to_string(objs.size()) + " objects");
    // Ascending and unique, each object with the farthest of its reaches.
    std::vector<std::pair<int, double>> entries;
    for (std::size_t k = 0; k < objs.size(); ++k)
      entries.push_back({objs[k], reach.empty() ? 0.0 : reach[k]});
    std::sort(entries.begin(), entries.end());
    objs.clear();
    std::vector<double> merged;
    for (const auto& [o, r] : entries) {
      if (!objs.empty() && objs.back() == o) {
        merged.back() = std::max(merged.back(), r);
        continue;
      }
      objs.push_back(o);
      merged.push_back(r);
    }
    if (!reach.empty()) reach = std::move(merged);
    for (int o : objs) {
      if (o < 0 || static_cast<std::size_t>(o) >= index_.size())
        throw std::out_of_range("view plan: view " + std::to_string(v) + " names object " +
                                std::to_string(o) + " of " + std::to_string(index_.size()));
      index_[o].push_back(v);
    }
    if (objs.empty()) {
      dropped_[v] = true;
    } else {
      ++active_;
    }
  }
}

std::vector<std::size_t> ViewPlan::active_views() const {
  std::vector<std::size_t> out;
  out.reserve(active_);
  for (std::size_t v = 0; v < views_.size(); ++v)
    if (!dropped_[v]) out.push_back(v);
  return out;
}

const std::vector<std::size_t>& ViewPlan::views_with(int object) const {
  if (object < 0 || static_cast<std::size_t>(object) >= index_.size())
    throw std::out_of_range("view plan: no object " + std::to_string(object));
  return index_[object];
}

std::vector<int> ViewPlan::node_order() const {
  std::vector<int> out;
  for (std::size_t v = 0; v < views_.size(); ++v) {
    if (dropped_[v]) continue;
    if (out.empty() || out.back() != views_[v].node_id) out.push_back(views_[v].node_id);
  }
  return out;
}

RemovalResult ViewPlan::remove_object(int object) {
  if (object < 0 || static_cast<std::size_t>(object) >= index_.size())
    throw std::out_of_range("view plan: no object " + std::to_string(object));
  RemovalResult result;
  for (std::size_t v : index_[object]) {
    auto& objs = views_[v].objects;
    const auto at = std::find(objs.begin(), objs.end(), object);
    if (at == objs.end()) continue;
    auto& reach = views_[v].reach;
    if (!reach.empty()) reach.erase(reach.begin() + (at - objs.begin()));
    objs.erase(at);
    result.touched.push_back(v);
    if (objs.empty() && !dropped_[v]) {
      dropped_[v] = true;
      --active_;
      result.dropped.push_back(v);
    }
  }
  index_[object].clear();
  return result;
}

std::vector<std::size_t> ViewPlan::locations_of(std::size_t cell) const {
  if (cell_locations.empty()) return {cell};
  if (cell >= cell_locations.size())
    throw std::out_of_range("view plan: no cell " + std::to_string(cell) + " of " +
                            std::to_string(cell_locations.size()));
  return cell_locations[cell];
}

RemovalResult ViewPlan::remove_object(const std::string& name) {
  auto it = std::find(object_names_.begin(), object_names_.end(), name);
  if (it == object_names_.end())
    throw std::invalid_argument("view plan: no object named '" + name + "'");
  return remove_object(static_cast<int>(it - object_names_.begin()));
}

}  // namespace lookout::planning
