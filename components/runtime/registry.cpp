#include "components/runtime/registry.hpp"

#include <stdexcept>

namespace lookout::runtime {

ComponentRegistry& ComponentRegistry::instance() {
  static ComponentRegistry registry;
  return registry;
}

bool ComponentRegistry::add(const std::string& class_name, Factory factory,
                            const std::string& description) {
  entries_[class_name] = Entry{std::move(factory), description};
  return true;
}

bool ComponentRegistry::contains(const std::string& class_name) const {
  return entries_.count(class_name) > 0;
}

std::shared_ptr<Node> ComponentRegistry::create(const std::string& class_name,
                                                NodeOptions options) const {
  auto it = entries_.find(class_name);
  if (it == entries_.end()) {
    std::string known;
    for (const auto& [name, e] : entries_) known += (known.empty() ? "" : ", ") + name;
    throw std::invalid_argument("unknown component class '" + class_name +
                                "' (known: " + (known.empty() ? "none" : known) + ")");
  }
  options.class_name = class_name;
  auto node = it->second.factory(options);
  node->check_parameters();
  return node;
}

std::vector<std::string> ComponentRegistry::class_names() const {
  std::vector<std::string> out;
  for (const auto& [name, e] : entries_) out.push_back(name);
  return out;
}

std::string ComponentRegistry::description(const std::string& class_name) const {
  auto it = entries_.find(class_name);
  return it == entries_.end() ? std::string() : it->second.description;
}

}  // namespace lookout::runtime
