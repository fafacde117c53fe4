#include "common/yaml_reader.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

namespace lookout::common {

YamlError::YamlError(std::string file, int line, std::string key, const std::string& message)
    : std::runtime_error(file + ":" + std::to_string(line) + ": " + key + ": " + message),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)) {}

namespace {

// Stops at the first anchor or alias (the events name them as anchors other than NullAnchor).
class AliasFinder : public YAML::EventHandler {
 public:
  std::optional<int> found;
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t a) override { check(m, a); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { note(m); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                const std::string&) override {
    check(m, a);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                       YAML::EmitterStyle::value) override {
    check(m, a);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t a,
                  YAML::EmitterStyle::value) override {
    check(m, a);
  }
  void OnMapEnd() override {}

 private:
  void check(const YAML::Mark& m, YAML::anchor_t a) {
    if (a != YAML::NullAnchor) note(m);
  }
  void note(const YAML::Mark& m) {
    if (!found) found = m.line < 0 ? 0 : m.line + 1;
  }
};

}  // namespace

std::optional<int> find_alias(const std::string& text) {
  // Neither can occur without its character: spare a second parse of large files (base64 data).
  if (text.find_first_of("&*") == std::string::npos) return std::nullopt;
  std::istringstream in(text);
  YAML::Parser parser(in);
  AliasFinder finder;
  // The first document only: it is all that YAML::Load reads, and yaml-cpp 0.7 never ends on some
  // inputs (",/o" gives empty documents without end).
  parser.HandleNextDocument(finder);
  return finder.found;
}

int line_of(const YAML::Node& n) {
  if (!n.IsDefined()) return 0;
  const int line = n.Mark().line;
  return line < 0 ? 0 : line + 1;
}

std::string join_key(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

YamlReader::YamlReader(std::string file, Raise raise)
    : file_(std::move(file)), raise_(std::move(raise)) {}

YAML::Node YamlReader::parse(const std::string& text, const YamlReader& reader) {
  YAML::Node root;
  try {
    if (const auto line = find_alias(text)) {
      const std::string message = "anchors and aliases (&name, *name) are not supported";
      if (reader.raise_) reader.raise_(reader.file_, *line, "(yaml)", message);
      throw YamlError(reader.file_, *line, "(yaml)", message);
    }
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.line < 0 ? 0 : e.mark.line + 1;
    if (reader.raise_) reader.raise_(reader.file_, line, "(syntax)", e.msg);
    throw YamlError(reader.file_, line, "(syntax)", e.msg);
  }
  if (!root.IsMap()) reader.fail(root, "(root)", "must be a mapping");
  return root;
}

YAML::Node YamlReader::load_file(const std::filesystem::path& path, const YamlReader& reader) {
  std::ifstream in(path);
  if (!in) reader.fail(YAML::Node(), "(file)", "cannot open the file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  return parse(buffer.str(), reader);
}

void YamlReader::fail(const YAML::Node& at, const std::string& key,
                      const std::string& message) const {
  if (raise_) raise_(file_, line_of(at), key, message);
  throw YamlError(file_, line_of(at), key, message);
}

void YamlReader::unique_keys(const YAML::Node& map, const std::string& path) const {
  if (!map.IsMap()) fail(map, path, "must be a mapping");
  // Every key once (Cartographer's rule): yaml-cpp keeps a repeated key, and lookups see only the
  // first, so the second would be silently ignored.
  std::map<std::string, int> seen;
  for (const auto& kv : map) {
    if (!kv.first.IsScalar()) fail(kv.first, path, "keys must be plain names");
    const auto name = kv.first.Scalar();
    if (const auto [it, fresh] = seen.emplace(name, line_of(kv.first)); !fresh) {
      fail(kv.first, join_key(path, name),
           "given twice (first on line " + std::to_string(it->second) + ")");
    }
  }
}

void YamlReader::allow_keys(const YAML::Node& map, const std::string& path,
                            std::initializer_list<const char*> keys) const {
  unique_keys(map, path);
  for (const auto& kv : map) {
    const auto name = kv.first.Scalar();
    if (std::find_if(keys.begin(), keys.end(), [&](const char* k) { return name == k; }) ==
        keys.end()) {
      std::string allowed;
      for (const char* k : keys) allowed += std::string(allowed.empty() ? "" : ", ") + k;
      fail(kv.first, join_key(path, name), "unknown key (allowed: " + allowed + ")");
    }
  }
}

YAML::Node YamlReader::require(const YAML::Node& map, const char* key,
                               const std::string& path) const {
  const YAML::Node n = map[key];
  if (!n.IsDefined() || n.IsNull()) fail(map, join_key(path, key), "is required");
  return n;
}

YAML::Node YamlReader::list(const YAML::Node& map, const char* key, const std::string& path,
                            bool required) const {
  const YAML::Node n = map[key];
  if (!n) {
    if (required) fail(map, join_key(path, key), "is required");
    return YAML::Node(YAML::NodeType::Sequence);
  }
  if (!n.IsSequence()) fail(n, join_key(path, key), "must be a list");
  return n;
}

double YamlReader::number(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar()) fail(n, key, "must be a number");
  double v = 0;
  if (!YAML::convert<double>::decode(n, v) || !std::isfinite(v)) {
    fail(n, key, "must be a finite number, got '" + n.Scalar() + "'");
  }
  return v;
}

double YamlReader::positive(const YAML::Node& n, const std::string& key) const {
  const double v = number(n, key);
  if (v <= 0) fail(n, key, "must be positive, got " + n.Scalar());
  return v;
}

int YamlReader::integer(const YAML::Node& n, const std::string& key) const {
  int v = 0;
  if (!n.IsScalar() || !YAML::convert<int>::decode(n, v)) {
    fail(n, key, "must be an integer, got '" + (n.IsScalar() ? n.Scalar() : "?") + "'");
  }
  return v;
}

bool YamlReader::boolean(const YAML::Node& n, const std::string& key) const {
  bool v = false;
  if (!n.IsScalar() || !YAML::convert<bool>::decode(n, v)) fail(n, key, "must be true or false");
  return v;
}

std::string YamlReader::text(const YAML::Node& n, const std::string& key) const {
  if (!n.IsScalar() || n.Scalar().empty()) fail(n, key, "must be a non-empty string");
  return n.Scalar();
}

std::vector<double> YamlReader::numbers(const YAML::Node& n, const std::string& key,
                                        std::size_t min_size, std::size_t max_size) const {
  if (!n.IsSequence() || n.size() < min_size || n.size() > max_size) {
    fail(n, key,
         min_size == max_size ? "must be a list of " + std::to_string(min_size) + " numbers"
                              : "must be a list of " + std::to_string(min_size) + " to " +
                                    std::to_string(max_size) + " numbers");
  }
  std::vector<double> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    out.push_back(number(n[i], key + "[" + std::to_string(i) + "]"));
  }
  return out;
}

std::vector<int> YamlReader::pixel_rect(const YAML::Node& n, const std::string& key) const {
  constexpr double kLimit = 1 << 24;  // far beyond any image, well inside int
  std::vector<int> out;
  for (double v : numbers(n, key, 4, 4)) {
    if (v != std::floor(v) || std::abs(v) > kLimit) {
      fail(n, key, "must be whole pixels within +-16777216");
    }
    out.push_back(static_cast<int>(v));
  }
  return out;
}

void YamlReader::crop_inside(const YAML::Node& n, const std::string& key,
                             const std::vector<int>& rect, int width, int height,
                             const std::string& image) const {
  const bool inside = rect.size() == 4 && rect[2] > 0 && rect[3] > 0 && rect[0] >= 0 &&
                      rect[1] >= 0 && static_cast<long long>(rect[0]) + rect[2] <= width &&
                      static_cast<long long>(rect[1]) + rect[3] <= height;
  if (!inside) {
    fail(n, key,
         "crop must lie inside the " + std::to_string(width) + "x" + std::to_string(height) + " " +
             image);
  }
}

}  // namespace lookout::common
