// The component registry: components register by class name and are created from it with
// their options, the same way in the container, in a standalone process and in tests.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "components/runtime/node.hpp"

namespace lookout::runtime {

class ComponentRegistry {
 public:
  using Factory = std::function<std::shared_ptr<Node>(const NodeOptions&)>;
  static ComponentRegistry& instance();

  bool add(const std::string& class_name, Factory factory, const std::string& description = {});
  bool contains(const std::string& class_name) const;
  // Throws std::invalid_argument when the class is unknown, listing the known ones.
  std::shared_ptr<Node> create(const std::string& class_name, NodeOptions options) const;
  std::vector<std::string> class_names() const;
  std::string description(const std::string& class_name) const;

 private:
  struct Entry {
    Factory factory;
    std::string description;
  };
  std::map<std::string, Entry> entries_;
};

}  // namespace lookout::runtime

// Registers Class (constructible from const NodeOptions&) under `name`. Put it in the
// component's .cpp; the library must be linked whole (lookout_add_component_library does).
#define LOOKOUT_REGISTRY_CONCAT_(a, b) a##b
#define LOOKOUT_REGISTRY_CONCAT(a, b) LOOKOUT_REGISTRY_CONCAT_(a, b)
#define LOOKOUT_REGISTER_COMPONENT(Class, name, description)                                       \
  namespace {                                                                                      \
  [[maybe_unused]] const bool LOOKOUT_REGISTRY_CONCAT(lookout_registered_, __LINE__) =             \
      ::lookout::runtime::ComponentRegistry::instance().add(                                       \
          name,                                                                                    \
          [](const ::lookout::runtime::NodeOptions& o)                                             \
              -> std::shared_ptr<::lookout::runtime::Node> { return std::make_shared<Class>(o); }, \
          description);                                                                            \
  }
