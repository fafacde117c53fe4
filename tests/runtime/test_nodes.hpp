// What the runtime's tests (and the integration tests over DDS) share: a node on a context, and
// how often a text (a captured log) holds a phrase.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "components/runtime/context.hpp"
#include "components/runtime/node.hpp"

namespace lookout::testing {

inline std::shared_ptr<runtime::Node> make_node(const std::shared_ptr<runtime::Context>& c,
                                                const std::string& name,
                                                std::map<std::string, std::string> remap = {},
                                                const std::string& ns = "/") {
  runtime::NodeOptions o;
  o.context = c;
  o.name = name;
  o.namespace_ = ns;
  o.remappings = std::move(remap);
  return std::make_shared<runtime::Node>(o);
}

inline std::size_t occurrences(const std::string& text, const std::string& phrase) {
  std::size_t n = 0;
  for (auto p = text.find(phrase); p != std::string::npos; p = text.find(phrase, p + 1)) ++n;
  return n;
}

}  // namespace lookout::testing
