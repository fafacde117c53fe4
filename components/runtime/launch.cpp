#include "components/runtime/launch.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "common/yaml_reader.hpp"
#include "components/runtime/logging.hpp"
#include "components/runtime/names.hpp"

namespace lookout::runtime {
namespace {

std::string at(const std::string& file, const YAML::Node& n) {
  return SourceLocation{file, n.Mark().line + 1}.str();
}

[[noreturn]] void fail(const std::string& file, const YAML::Node& n, const std::string& what) {
  throw LaunchError(at(file, n) + ": " + what);
}

// The project's YAML layer, its errors as LaunchError "FILE:LINE: KEY: MESSAGE": unknown keys and
// keys given twice are refused.
common::YamlReader reader_of(const std::string& file) {
  return common::YamlReader(
      file, [](const std::string& f, int line, const std::string& key, const std::string& message) {
        throw LaunchError(SourceLocation{f, line}.str() + ": " + key + ": " + message);
      });
}

std::string scalar(const std::string& file, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar()) fail(file, n, "'" + key + "' must be a string");
  return n.Scalar();
}

// "$(dirname)" in a string value is the launch file's folder, so paths travel with the file.
void substitute(YAML::Node node, const std::string& dir) {
  if (node.IsScalar()) {
    std::string s = node.Scalar();
    const std::string token = "$(dirname)";
    bool changed = false;
    // Search on after each replacement: a folder whose name holds the token is not expanded again.
    for (std::size_t p = 0; (p = s.find(token, p)) != std::string::npos; changed = true) {
      s.replace(p, token.size(), dir);
      p += dir.size();
    }
    if (changed) node = s;
  } else if (node.IsSequence() || node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      substitute(node.IsMap() ? it->second : *it, dir);
    }
  }
}

}  // namespace

QosProfile parse_qos(const YAML::Node& node, const std::string& where) {
  if (node.IsScalar()) {
    try {
      return QosProfile::by_name(node.Scalar());
    } catch (const std::invalid_argument& e) {
      throw LaunchError(where + ": " + e.what());
    }
  }
  if (!node.IsMap()) throw LaunchError(where + ": a QoS override is a profile name or a map");
  QosProfile q;
  if (node["profile"]) q = parse_qos(node["profile"], where);
  for (const auto& kv : node) {
    const std::string key = kv.first.as<std::string>();
    const std::string value = kv.second.IsScalar() ? kv.second.Scalar() : "";
    const std::string here = where + ": QoS '" + key + "'";
    if (key == "profile") continue;
    if (key == "reliability") {
      if (value == "reliable")
        q.reliability = Reliability::kReliable;
      else if (value == "best_effort")
        q.reliability = Reliability::kBestEffort;
      else
        throw LaunchError(here + ": expected reliable or best_effort, got '" + value + "'");
    } else if (key == "durability") {
      if (value == "volatile")
        q.durability = Durability::kVolatile;
      else if (value == "transient_local")
        q.durability = Durability::kTransientLocal;
      else
        throw LaunchError(here + ": expected volatile or transient_local, got '" + value + "'");
    } else if (key == "history") {
      if (value == "keep_last")
        q.history = History::kKeepLast;
      else if (value == "keep_all")
        q.history = History::kKeepAll;
      else
        throw LaunchError(here + ": expected keep_last or keep_all, got '" + value + "'");
    } else if (key == "depth") {
      int depth = 0;
      try {
        depth = kv.second.as<int>();
      } catch (const YAML::Exception&) {
        depth = 0;
      }
      if (depth < 1 || depth > 100000) {
        throw LaunchError(here + ": expected an integer in [1, 100000], got '" + value + "'");
      }
      q.depth = depth;
    } else {
      throw LaunchError(here + ": unknown key (profile, reliability, durability, history, depth)");
    }
  }
  return q;
}

// `parameter_files: [FILE...]`: files that several launch files share, each a map from component
// name to that component's parameters (as under `parameters`; "$(dirname)" is the parameter
// file's own folder). Applied in order, then the component's own `parameters` win. A section
// named as a component is written ("sim") applies to every component of that name, in whatever
// namespace, so one file serves several robots; one named by its full name ("/robot2/sim")
// applies to that component only and wins over the other. A section that names no component of
// the launch file is an error, as a parameter nothing declares is.
static void apply_parameter_files(LaunchDescription& d, const YAML::Node& files,
                                  const std::string& dir, const common::YamlReader& reader) {
  if (!files.IsSequence()) reader.fail(files, "parameter_files", "must be a list of file names");
  // [0]: sections by name, [1]: by full name, which win.
  std::vector<std::map<std::string, ParameterOverride>> from_files[2] = {
      std::vector<std::map<std::string, ParameterOverride>>(d.components.size()),
      std::vector<std::map<std::string, ParameterOverride>>(d.components.size())};
  const auto full_name = [](const ComponentSpec& c) {
    return (c.namespace_ == "/" ? std::string() : c.namespace_) + "/" + c.name;
  };
  for (std::size_t i = 0; i < files.size(); ++i) {
    const std::string key = "parameter_files[" + std::to_string(i) + "]";
    YAML::Node name = YAML::Clone(files[i]);
    substitute(name, dir);
    std::filesystem::path path(reader.text(name, key));
    if (path.is_relative()) path = std::filesystem::path(dir) / path;
    const std::string pfile = path.lexically_normal().string();
    std::error_code ec;
    if (!std::filesystem::is_regular_file(pfile, ec)) {
      reader.fail(files[i], key, "parameter file '" + pfile + "' does not exist");
    }
    const common::YamlReader preader = reader_of(pfile);
    const YAML::Node root = common::YamlReader::load_file(pfile, preader);
    const std::string pdir = std::filesystem::absolute(path).parent_path().string();
    preader.unique_keys(root, "");
    for (const auto& section : root) {
      const std::string component = preader.text(section.first, "(component)");
      const bool by_full_name = !component.empty() && component.front() == '/';
      std::vector<std::size_t> targets;
      for (std::size_t c = 0; c < d.components.size(); ++c) {
        const ComponentSpec& spec = d.components[c];
        if ((by_full_name ? full_name(spec) : spec.name) == component) targets.push_back(c);
      }
      if (targets.empty()) {
        preader.fail(section.first, component,
                     "no component of that name in " + d.file + " takes these parameters");
      }
      YAML::Node copy = YAML::Clone(section.second);
      substitute(copy, pdir);
      std::map<std::string, ParameterOverride> values;
      try {
        values = flatten_parameters(copy, pfile);
        const auto original = flatten_parameters(section.second, pfile);
        for (auto& [k, v] : values) v.where = original.at(k).where;  // Clone loses marks
      } catch (const ParameterError& e) {
        throw LaunchError(e.what());
      }
      for (std::size_t c : targets) {
        auto& merged = from_files[by_full_name ? 1 : 0][c];
        for (const auto& [k, v] : values) merged[k] = v;
      }
    }
  }
  for (std::size_t c = 0; c < d.components.size(); ++c) {
    for (auto& [k, v] : from_files[0][c]) from_files[1][c].emplace(k, std::move(v));
    for (auto& [k, v] : from_files[1][c]) d.components[c].parameters.emplace(k, std::move(v));
  }
}

// The launch file's YAML as a description; yaml-cpp's own exceptions escape it.
static LaunchDescription parse_launch_yaml(
    const std::string& text, const std::string& file,
    const std::function<bool(const std::string&)>& known_class);

LaunchDescription parse_launch(const std::string& text, const std::string& file,
                               const std::function<bool(const std::string&)>& known_class) {
  try {
    return parse_launch_yaml(text, file, known_class);
  } catch (const YAML::Exception& e) {
    // What yaml-cpp says of a node it cannot convert (a key that is a list, say), with the file.
    throw LaunchError(SourceLocation{file, e.mark.line < 0 ? 0 : e.mark.line + 1}.str() +
                      ": YAML error: " + e.msg);
  }
}

static LaunchDescription parse_launch_yaml(
    const std::string& text, const std::string& file,
    const std::function<bool(const std::string&)>& known_class) {
  YAML::Node root;
  try {
    // An alias can expand a small file without bound (a cycle overflows the stack): refused.
    if (const auto line = common::find_alias(text)) {
      throw LaunchError(file + ": line " + std::to_string(*line) +
                        ": anchors and aliases (&name, *name) are not supported");
    }
    root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw LaunchError(SourceLocation{file, e.mark.line + 1}.str() + ": YAML error: " + e.msg);
  }
  LaunchDescription d;
  d.file = file;
  if (!root.IsMap()) throw LaunchError(file + ": a launch file is a map with a 'components' list");
  const common::YamlReader reader = reader_of(file);
  reader.allow_keys(root, "",
                    {"domain_id", "executor", "log_level", "parameter_files", "components"});
  const std::string dir =
      std::filesystem::absolute(std::filesystem::path(file)).parent_path().string();

  if (auto n = root["domain_id"]) {
    int id = -1;
    try {
      id = n.as<int>();
    } catch (const YAML::Exception&) {
    }
    if (id < 0 || id > 230) fail(file, n, "'domain_id' must be an integer in [0, 230]");
    d.domain_id = id;
  }
  if (auto n = root["executor"]) {
    if (!n.IsMap()) fail(file, n, "'executor' must be a map, e.g. {threads: 2}");
    reader.allow_keys(n, "executor", {"threads"});
    if (auto t = n["threads"]) {
      int threads = 0;
      try {
        threads = t.as<int>();
      } catch (const YAML::Exception&) {
      }
      if (threads < 1 || threads > 64) fail(file, t, "'executor.threads' must be in [1, 64]");
      d.threads = static_cast<unsigned>(threads);
    }
  }
  spdlog::level::level_enum default_level = spdlog::level::info;
  if (auto n = root["log_level"]) {
    try {
      default_level = parse_log_level(scalar(file, n, "log_level"));
    } catch (const std::invalid_argument& e) {
      fail(file, n, std::string("'log_level': ") + e.what());
    }
  }
  const YAML::Node list = root["components"];
  if (!list || !list.IsSequence() || list.size() == 0) {
    throw LaunchError(at(file, list ? list : root) + ": 'components' must be a non-empty list");
  }
  std::set<std::string> names;
  int index = 0;
  for (const auto& c : list) {
    if (!c.IsMap()) fail(file, c, "each component is a map with 'name' and 'class'");
    const std::string path = "components[" + std::to_string(index++) + "]";
    reader.allow_keys(c, path,
                      {"name", "class", "namespace", "process", "log_level", "parameters",
                       "remappings", "qos", "respawn", "respawn_delay"});
    ComponentSpec s;
    s.where = SourceLocation{file, c.Mark().line + 1};
    if (!c["name"]) fail(file, c, "component without 'name'");
    if (!c["class"]) fail(file, c, "component without 'class'");
    s.name = scalar(file, c["name"], "name");
    s.class_name = scalar(file, c["class"], "class");
    if (known_class && !known_class(s.class_name)) {
      fail(file, c["class"], "component '" + s.name + "': unknown class '" + s.class_name + "'");
    }
    if (auto n = c["namespace"]) {
      try {
        s.namespace_ = normalize_namespace(scalar(file, n, "namespace"));
      } catch (const std::invalid_argument& e) {
        fail(file, n, std::string("component '") + s.name + "': " + e.what());
      }
    }
    if (!names.insert(s.namespace_ + "/" + s.name).second) {
      fail(file, c["name"], "component name '" + s.name + "' is used twice");
    }
    if (auto n = c["process"]) s.process = scalar(file, n, "process");
    if (auto n = c["respawn"]) {
      if (!n.IsScalar() || !YAML::convert<bool>::decode(n, s.respawn)) {
        fail(file, n, "component '" + s.name + "': 'respawn' must be true or false");
      }
    }
    if (auto n = c["respawn_delay"]) {
      if (!n.IsScalar() || !YAML::convert<double>::decode(n, s.respawn_delay) ||
          !(s.respawn_delay >= 0.0 && s.respawn_delay <= 3600.0)) {
        fail(file, n, "component '" + s.name + "': 'respawn_delay' must be 0 to 3600 seconds");
      }
    }
    for (const auto& other : d.components) {
      if (other.process == s.process &&
          (other.respawn != s.respawn || other.respawn_delay != s.respawn_delay)) {
        fail(file, c["respawn"] ? c["respawn"] : c,
             "component '" + s.name + "': process '" + s.process +
                 "' is respawned as a whole; its components must agree on respawn and "
                 "respawn_delay ('" +
                 other.name + "' does not)");
      }
    }
    if ((s.respawn || s.respawn_delay > 0) && s.process.empty()) {
      fail(file, c["respawn"] ? c["respawn"] : c["respawn_delay"],
           "component '" + s.name +
               "': respawn needs a 'process' (a split launch restarts "
               "processes)");
    }
    s.log_level = default_level;
    if (auto n = c["log_level"]) {
      try {
        s.log_level = parse_log_level(scalar(file, n, "log_level"));
      } catch (const std::invalid_argument& e) {
        fail(file, n, "component '" + s.name + "': 'log_level': " + e.what());
      }
    }
    if (auto n = c["parameters"]) {
      YAML::Node copy = YAML::Clone(n);
      substitute(copy, dir);
      try {
        s.parameters = flatten_parameters(copy, file);
      } catch (const ParameterError& e) {
        throw LaunchError(e.what());
      }
      // Clone loses marks: keep each value's line from the original.
      const auto original = flatten_parameters(n, file);
      for (auto& [k, v] : s.parameters) v.where = original.at(k).where;
    }
    if (auto n = c["remappings"]) {
      if (!n.IsMap()) fail(file, n, "'remappings' must be a map of from: to");
      reader.unique_keys(n, path + ".remappings");
      for (const auto& kv : n) {
        const std::string from = kv.first.as<std::string>();
        const std::string to = scalar(file, kv.second, "remappings." + from);
        try {
          resolve_topic_name(from, s.namespace_, s.name);
          resolve_topic_name(to, s.namespace_, s.name);
        } catch (const std::invalid_argument& e) {
          fail(file, kv.first, "component '" + s.name + "': remapping: " + e.what());
        }
        s.remappings[from] = to;
      }
    }
    if (auto n = c["qos"]) {
      if (!n.IsMap()) fail(file, n, "'qos' must be a map of topic: profile");
      reader.unique_keys(n, path + ".qos");
      for (const auto& kv : n) {
        s.qos_overrides[kv.first.as<std::string>()] =
            parse_qos(kv.second, at(file, kv.first) + ": component '" + s.name + "'");
      }
    }
    d.components.push_back(std::move(s));
  }
  if (auto files = root["parameter_files"]) apply_parameter_files(d, files, dir, reader);
  return d;
}

LaunchDescription load_launch_file(const std::string& path,
                                   const std::function<bool(const std::string&)>& known_class) {
  std::ifstream in(path);
  if (!in) throw LaunchError(path + ": cannot open the launch file");
  std::stringstream ss;
  ss << in.rdbuf();
  return parse_launch(ss.str(), path, known_class);
}

void LaunchDescription::set_parameter(const std::string& argument) {
  // Every component of that name, in every namespace, as a parameter file's section reaches;
  // a full name ("/robot2/sim.start_node:=5") only the one in that namespace.
  std::optional<std::string> scope;
  std::string rest = argument;
  if (!argument.empty() && argument.front() == '/') {
    const auto slash = argument.rfind('/', argument.find('.'));
    scope = slash == 0 ? "/" : argument.substr(0, slash);
    rest = argument.substr(slash + 1);
  }
  // Not a structured binding: clang 14 (the fuzz build) cannot capture one in a lambda.
  const auto parsed = parse_parameter_argument(rest);
  const std::string& key = parsed.first;
  const auto dot = key.find('.');
  bool any = false;
  if (dot != std::string::npos && dot + 1 < key.size()) {
    for (ComponentSpec& c : components) {
      if (c.name != key.substr(0, dot) || (scope && c.namespace_ != *scope)) continue;
      c.parameters[key.substr(dot + 1)] = parsed.second;
      any = true;
    }
  }
  if (!any) {
    throw LaunchError("--set " + argument + ": no component '" + scope.value_or("") +
                      (scope && *scope != "/" ? "/" : "") + key.substr(0, dot) + "' in " + file +
                      " (write COMPONENT.KEY:=VALUE)");
  }
}

bool LaunchDescription::respawns(const std::string& process) const {
  const auto c = components_of(process);
  return !c.empty() && c.front()->respawn;
}

double LaunchDescription::respawn_delay(const std::string& process) const {
  const auto c = components_of(process);
  return c.empty() ? 0.0 : c.front()->respawn_delay;
}

std::vector<std::string> LaunchDescription::processes() const {
  std::vector<std::string> out;
  for (const auto& c : components) {
    if (std::find(out.begin(), out.end(), c.process) == out.end()) out.push_back(c.process);
  }
  return out;
}

std::vector<const ComponentSpec*> LaunchDescription::components_of(
    const std::string& process) const {
  std::vector<const ComponentSpec*> out;
  for (const auto& c : components) {
    if (c.process == process) out.push_back(&c);
  }
  return out;
}

NodeOptions LaunchDescription::node_options(const ComponentSpec& spec,
                                            std::shared_ptr<Context> context) const {
  NodeOptions o;
  o.context = std::move(context);
  o.name = spec.name;
  o.namespace_ = spec.namespace_;
  o.class_name = spec.class_name;
  o.parameters = spec.parameters;
  o.remappings = spec.remappings;
  o.qos_overrides = spec.qos_overrides;
  o.where = spec.where;
  o.log_level = spec.log_level;
  return o;
}

}  // namespace lookout::runtime
