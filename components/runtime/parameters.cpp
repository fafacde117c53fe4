#include "components/runtime/parameters.hpp"

#include "common/yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <sstream>

namespace lookout::runtime {

std::string SourceLocation::str() const {
  if (file.empty()) return "<unknown>";
  return line > 0 ? file + ":" + std::to_string(line) : file;
}

ParameterStore::ParameterStore(std::string owner,
                               std::map<std::string, ParameterOverride> overrides,
                               SourceLocation default_where)
    : owner_(std::move(owner)),
      overrides_(std::move(overrides)),
      default_where_(std::move(default_where)) {}

void ParameterStore::fail(const SourceLocation& where, const std::string& name,
                          const std::string& what) const {
  throw ParameterError(where.str() + ": " + owner_ + ": parameter '" + name + "': " + what);
}

void ParameterStore::reject(const std::string& name, const std::string& what) const {
  const auto given = overrides_.find(name);
  fail(given != overrides_.end() ? given->second.where : default_where_, name, what);
}

namespace {

// ROS 2's rule for a parameter name's parts: letters, digits and '_' (the parts joined by '.').
bool valid_name_part(const std::string& s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](unsigned char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_';
  });
}

// A name as a message can show it: control and non-ASCII bytes as \xNN (a NUL would end it).
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      static const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string type_name(const ParameterValue& v) {
  switch (v.index()) {
    case 0:
      return "a boolean";
    case 1:
      return "an integer";
    case 2:
      return "a number";
    case 3:
      return "a string";
    case 4:
      return "a list of integers";
    case 5:
      return "a list of numbers";
    default:
      return "a list of strings";
  }
}

std::string range_text(const ParameterDescriptor& d) {
  std::ostringstream os;
  if (d.min && d.max) {
    os << " in [" << *d.min << ", " << *d.max << "]";
  } else if (d.min) {
    os << " >= " << *d.min;
  } else if (d.max) {
    os << " <= " << *d.max;
  }
  return os.str();
}

template <class T>
bool scalar_as(const YAML::Node& n, T& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<T>();
    return true;
  } catch (const YAML::Exception&) {
    return false;
  }
}

}  // namespace

ParameterValue ParameterStore::convert(const std::string& name, const YAML::Node& node,
                                       const ParameterValue& like, const ParameterDescriptor& d,
                                       const SourceLocation& where) const {
  const std::string expected = "expected " + type_name(like) + range_text(d);
  auto got = [&] {
    if (node.IsScalar()) return "got '" + node.Scalar() + "'";
    if (node.IsSequence()) return std::string("got a list");
    if (node.IsMap()) return std::string("got a map");
    return std::string("got nothing");
  };
  auto check_range = [&](double v) {
    if (!std::isfinite(v) || (d.min && v < *d.min) || (d.max && v > *d.max)) {
      std::ostringstream os;
      os << expected << ", got " << v;
      fail(where, name, os.str());
    }
  };
  switch (like.index()) {
    case 0: {
      bool b;
      if (!scalar_as(node, b)) fail(where, name, expected + ", " + got());
      return b;
    }
    case 1: {
      int64_t i;
      if (!scalar_as(node, i)) fail(where, name, expected + ", " + got());
      check_range(static_cast<double>(i));
      return i;
    }
    case 2: {
      double x;
      if (!scalar_as(node, x)) fail(where, name, expected + ", " + got());
      check_range(x);
      return x;
    }
    case 3: {
      if (!node.IsScalar()) fail(where, name, expected + ", " + got());
      std::string s = node.Scalar();
      if (!d.choices.empty() &&
          std::find(d.choices.begin(), d.choices.end(), s) == d.choices.end()) {
        std::string list;
        for (const auto& c : d.choices) list += (list.empty() ? "" : ", ") + c;
        fail(where, name, "expected one of " + list + ", got '" + s + "'");
      }
      return s;
    }
    default: {
      if (!node.IsSequence()) fail(where, name, expected + ", " + got());
      std::vector<int64_t> ints;
      std::vector<double> doubles;
      std::vector<std::string> strings;
      for (std::size_t k = 0; k < node.size(); ++k) {
        const YAML::Node e = node[k];
        const std::string at = " (element " + std::to_string(k) + ")";
        if (like.index() == 4) {
          int64_t i;
          if (!scalar_as(e, i)) fail(where, name, expected + at);
          check_range(static_cast<double>(i));
          ints.push_back(i);
        } else if (like.index() == 5) {
          double x;
          if (!scalar_as(e, x)) fail(where, name, expected + at);
          check_range(x);
          doubles.push_back(x);
        } else {
          if (!e.IsScalar()) fail(where, name, expected + at);
          strings.push_back(e.Scalar());
        }
      }
      if (like.index() == 4) return ints;
      if (like.index() == 5) return doubles;
      return strings;
    }
  }
}

ParameterValue ParameterStore::declare_value(const std::string& name,
                                             const ParameterValue& default_value,
                                             const ParameterDescriptor& d) {
  if (values_.count(name)) fail(default_where_, name, "declared twice");
  ParameterValue value = default_value;
  auto it = overrides_.find(name);
  if (it != overrides_.end()) {
    value = convert(name, it->second.value, default_value, d, it->second.where);
  } else {
    // The default must satisfy its own range: a component bug, reported the same way.
    std::visit(
        [&](const auto& v) {
          using V = std::decay_t<decltype(v)>;
          if constexpr (std::is_same_v<V, double> || std::is_same_v<V, int64_t>) {
            if ((d.min && v < *d.min) || (d.max && v > *d.max)) {
              fail(default_where_, name, "default value is outside" + range_text(d));
            }
          }
        },
        default_value);
  }
  values_[name] = value;
  descriptors_[name] = d;
  return value;
}

const ParameterDescriptor* ParameterStore::descriptor(const std::string& name) const {
  auto it = descriptors_.find(name);
  return it == descriptors_.end() ? nullptr : &it->second;
}

void ParameterStore::set(const std::string& name, const YAML::Node& value,
                         const SourceLocation& where) {
  auto it = values_.find(name);
  if (it == values_.end()) fail(where, name, "no such parameter");
  it->second = convert(name, value, it->second, descriptors_.at(name), where);
}

void ParameterStore::check_all_used() const {
  for (const auto& [name, o] : overrides_) {
    if (!values_.count(name)) {
      std::string known;
      for (const auto& [k, v] : values_) known += (known.empty() ? "" : ", ") + k;
      fail(o.where, name,
           "unknown parameter (this component declares: " + (known.empty() ? "none" : known) + ")");
    }
  }
}

std::map<std::string, ParameterOverride> flatten_parameters(const YAML::Node& node,
                                                            const std::string& file) {
  std::map<std::string, ParameterOverride> out;
  if (!node || node.IsNull()) return out;
  if (!node.IsMap()) {
    throw ParameterError(SourceLocation{file, node.Mark().line + 1}.str() +
                         ": 'parameters' must be a map of names to values");
  }
  std::function<void(const YAML::Node&, const std::string&)> walk = [&](const YAML::Node& n,
                                                                        const std::string& prefix) {
    std::map<std::string, int> seen;  // each name once: yaml-cpp would keep the first silently
    for (const auto& kv : n) {
      const std::string part = kv.first.as<std::string>();
      if (const auto [it, fresh] = seen.emplace(part, kv.first.Mark().line + 1); !fresh) {
        throw ParameterError(SourceLocation{file, kv.first.Mark().line + 1}.str() +
                             ": parameter '" + printable(prefix + part) +
                             "' is given twice (first on line " + std::to_string(it->second) + ")");
      }
      if (!valid_name_part(part)) {
        throw ParameterError(SourceLocation{file, kv.first.Mark().line + 1}.str() +
                             ": parameter name '" + printable(prefix + part) +
                             "' may hold only letters, digits, '_' and '.'");
      }
      const std::string key = prefix + part;
      if (kv.second.IsMap()) {
        walk(kv.second, key + ".");
      } else {
        out[key] = ParameterOverride{kv.second, SourceLocation{file, kv.first.Mark().line + 1}};
      }
    }
  };
  walk(node, "");
  return out;
}

std::pair<std::string, ParameterOverride> parse_parameter_argument(const std::string& arg) {
  std::size_t pos = arg.find(":=");
  std::size_t skip = 2;
  if (pos == std::string::npos) {
    pos = arg.find('=');
    skip = 1;
  }
  if (pos == std::string::npos || pos == 0) {
    throw ParameterError("command line: parameter '" + printable(arg) +
                         "' must be written key:=value");
  }
  for (std::size_t begin = 0; begin <= pos;) {
    const std::size_t end = std::min(arg.find('.', begin), pos);
    if (!valid_name_part(arg.substr(begin, end - begin))) {
      throw ParameterError("command line: parameter name '" + printable(arg.substr(0, pos)) +
                           "' may hold only letters, digits, '_' and '.'");
    }
    begin = end + 1;
  }
  YAML::Node value;
  try {
    if (common::find_alias(arg.substr(pos + skip))) {
      throw ParameterError("command line: parameter '" + printable(arg) +
                           "': anchors and aliases (&name, *name) are not supported");
    }
    value = YAML::Load(arg.substr(pos + skip));
  } catch (const YAML::Exception& e) {
    throw ParameterError("command line: parameter '" + printable(arg) + "': " + e.msg);
  }
  return {arg.substr(0, pos), ParameterOverride{value, SourceLocation{"command line", 0}}};
}

std::string to_string(const ParameterValue& v) {
  std::ostringstream os;
  std::visit(
      [&](const auto& x) {
        using V = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<V, bool>) {
          os << (x ? "true" : "false");
        } else if constexpr (std::is_arithmetic_v<V> || std::is_same_v<V, std::string>) {
          os << x;
        } else {
          os << '[';
          for (std::size_t i = 0; i < x.size(); ++i) os << (i ? ", " : "") << x[i];
          os << ']';
        }
      },
      v);
  return os.str();
}

}  // namespace lookout::runtime
