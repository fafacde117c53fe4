// Typed component parameters: declared by the component with a default, a description and an
// allowed range, given values by the launch file (or the command line). Every problem (an
// unknown key, a wrong type, a value out of range) is a ParameterError whose message names
// the file, the line, the component and the key.
#pragma once

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace lookout::runtime {

using ParameterValue = std::variant<bool, int64_t, double, std::string, std::vector<int64_t>,
                                    std::vector<double>, std::vector<std::string>>;

struct ParameterDescriptor {
  ParameterDescriptor() = default;
  ParameterDescriptor(const char* description) : description(description) {}
  ParameterDescriptor(std::string description) : description(std::move(description)) {}
  ParameterDescriptor(std::string description, double min, double max)
      : description(std::move(description)), min(min), max(max) {}
  ParameterDescriptor(std::string description, std::vector<std::string> choices)
      : description(std::move(description)), choices(std::move(choices)) {}

  std::string description;
  // Inclusive bounds for numbers (and for each element of a numeric list).
  std::optional<double> min;
  std::optional<double> max;
  // Allowed values for strings; empty means any.
  std::vector<std::string> choices;
};

// Where a value came from, for error messages: "launch_scripts/demo.launch.yaml", line 12.
struct SourceLocation {
  std::string file;
  int line = 0;  // 1-based; 0 when unknown
  std::string str() const;
};

struct ParameterOverride {
  YAML::Node value;
  SourceLocation where;
};

class ParameterError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A component's declared parameters and the values given to it.
class ParameterStore {
 public:
  // `owner` names the component in messages: "component 'camera' (lookout::demo::Camera)".
  ParameterStore(std::string owner, std::map<std::string, ParameterOverride> overrides,
                 SourceLocation default_where);

  // Declares a parameter and returns its value: the override if given, else the default.
  // T is bool, int64_t, int, double, std::string or a std::vector of int64_t/double/string.
  template <class T>
  T declare(const std::string& name, const T& default_value, const ParameterDescriptor& d = {});

  template <class T>
  T get(const std::string& name) const;
  bool has(const std::string& name) const { return values_.count(name) > 0; }
  const std::map<std::string, ParameterValue>& values() const { return values_; }
  const ParameterDescriptor* descriptor(const std::string& name) const;

  // Sets a declared parameter at run time, with the same checks as on load.
  void set(const std::string& name, const YAML::Node& value, const SourceLocation& where);

  // Throws ParameterError for the first override that no declaration used (a typo, most often).
  void check_all_used() const;

  // Throws ParameterError for a value the component itself finds wrong (a missing file, two
  // parameters that do not go together), at the line that gave the value, else the component's.
  [[noreturn]] void reject(const std::string& name, const std::string& what) const;

 private:
  ParameterValue convert(const std::string& name, const YAML::Node& node,
                         const ParameterValue& like, const ParameterDescriptor& d,
                         const SourceLocation& where) const;
  [[noreturn]] void fail(const SourceLocation& where, const std::string& name,
                         const std::string& what) const;
  ParameterValue declare_value(const std::string& name, const ParameterValue& default_value,
                               const ParameterDescriptor& d);

  std::string owner_;
  std::map<std::string, ParameterOverride> overrides_;
  SourceLocation default_where_;
  std::map<std::string, ParameterValue> values_;
  std::map<std::string, ParameterDescriptor> descriptors_;
};

// Flattens a YAML map of parameters ({a: {b: 1}} gives "a.b"), keeping each value's line.
std::map<std::string, ParameterOverride> flatten_parameters(const YAML::Node& node,
                                                            const std::string& file);

// Parses "key:=value" (or "key=value") from a command line; the value is read as YAML.
std::pair<std::string, ParameterOverride> parse_parameter_argument(const std::string& arg);

std::string to_string(const ParameterValue& v);

template <class T>
T ParameterStore::declare(const std::string& name, const T& default_value,
                          const ParameterDescriptor& d) {
  if constexpr (std::is_same_v<T, int>) {
    return static_cast<int>(std::get<int64_t>(declare_value(name, int64_t{default_value}, d)));
  } else {
    return std::get<T>(declare_value(name, ParameterValue(default_value), d));
  }
}

template <class T>
T ParameterStore::get(const std::string& name) const {
  auto it = values_.find(name);
  if (it == values_.end()) {
    throw ParameterError(owner_ + ": parameter '" + name + "' was never declared");
  }
  if constexpr (std::is_same_v<T, int>) {
    return static_cast<int>(std::get<int64_t>(it->second));
  } else {
    return std::get<T>(it->second);
  }
}

}  // namespace lookout::runtime
