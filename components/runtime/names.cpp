#include "components/runtime/names.hpp"

#include <cctype>
#include <stdexcept>

namespace lookout::runtime {
namespace {

bool valid_token(const std::string& token) {
  if (token.empty() || std::isdigit(static_cast<unsigned char>(token[0]))) return false;
  for (char c : token) {
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  }
  return true;
}

// Checks an absolute name: "/" followed by tokens separated by single slashes.
void check_absolute(const std::string& name, const std::string& what) {
  if (name.empty() || name[0] != '/') {
    throw std::invalid_argument(what + " '" + name + "' must start with '/'");
  }
  if (name == "/") return;
  std::size_t start = 1;
  while (start <= name.size()) {
    std::size_t end = name.find('/', start);
    if (end == std::string::npos) end = name.size();
    if (!valid_token(name.substr(start, end - start))) {
      throw std::invalid_argument(what + " '" + name +
                                  "' has an empty or invalid part (letters, digits and '_' "
                                  "only, not starting with a digit)");
    }
    start = end + 1;
  }
}

}  // namespace

std::string normalize_namespace(const std::string& ns) {
  if (ns.empty()) return "/";
  std::string out = ns[0] == '/' ? ns : "/" + ns;
  if (out.size() > 1 && out.back() == '/') out.pop_back();
  check_absolute(out, "namespace");
  return out;
}

std::string resolve_topic_name(const std::string& name, const std::string& node_namespace,
                               const std::string& node_name) {
  if (name.empty()) throw std::invalid_argument("topic name is empty");
  const std::string ns = normalize_namespace(node_namespace);
  const std::string prefix = ns == "/" ? "" : ns;
  std::string resolved;
  if (name[0] == '/') {
    resolved = name;
  } else if (name[0] == '~') {
    if (name.size() > 1 && name[1] != '/') {
      throw std::invalid_argument("topic name '" + name + "': '~' must be followed by '/'");
    }
    resolved = prefix + "/" + node_name + name.substr(1);
  } else {
    resolved = prefix + "/" + name;
  }
  if (resolved.size() > 1 && resolved.back() == '/') {
    throw std::invalid_argument("topic name '" + name + "' must not end with '/'");
  }
  check_absolute(resolved, "topic name");
  return resolved;
}

std::string remap_topic_name(const std::string& name, const std::string& node_namespace,
                             const std::string& node_name,
                             const std::map<std::string, std::string>& remappings) {
  const std::string resolved = resolve_topic_name(name, node_namespace, node_name);
  for (const auto& [from, to] : remappings) {
    if (from == name || resolve_topic_name(from, node_namespace, node_name) == resolved) {
      return resolve_topic_name(to, node_namespace, node_name);
    }
  }
  return resolved;
}

std::string dds_topic_name(const std::string& resolved_name) {
  return "rt" + resolved_name;
}

std::string ros_topic_name(const std::string& dds_name) {
  if (dds_name.rfind("rt/", 0) != 0) return {};
  return dds_name.substr(2);
}

}  // namespace lookout::runtime
