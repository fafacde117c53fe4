// The project's YAML reading layer for its own files (worlds, objects files, vision options,
// object databases, map files, launch files): every error names the file, the line and the key
// path (`objects[2].width`), unknown keys and keys given twice are refused (every key is read
// once, Cartographer's rule), and numbers are checked finite and in range before they are
// converted.
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <functional>
#include <initializer_list>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace lookout::common {

// "FILE:LINE: KEY: MESSAGE"; line 0 when the file could not be read at all.
class YamlError : public std::runtime_error {
 public:
  YamlError(std::string file, int line, std::string key, const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }  // 1-based
  const std::string& key() const { return key_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
};

// The 1-based line of the first anchor (&name) or alias (*name) in `text`'s first document (the
// one YAML::Load reads), if there is one.
// The project's files need neither, and an alias can make a small file expand without bound
// (a cycle, or aliases of aliases): readers refuse them. Throws YAML::Exception on bad syntax.
std::optional<int> find_alias(const std::string& text);

// The 1-based line of a node, 0 when it has none.
int line_of(const YAML::Node& n);

// "a.b" from "a" and "b"; "b" alone when the path is empty.
std::string join_key(const std::string& path, const std::string& key);

// Reads one file's YAML: typed accessors that fail with the file, the node's line and the key.
// `raise` makes the error a caller's own type (WorldError, say); by default it is a YamlError.
class YamlReader {
 public:
  using Raise = std::function<void(const std::string& file, int line, const std::string& key,
                                   const std::string& message)>;
  explicit YamlReader(std::string file, Raise raise = {});

  // The file's root mapping; syntax errors, anchors and aliases, and a non-mapping root fail with
  // the file's name.
  static YAML::Node load_file(const std::filesystem::path& path, const YamlReader& reader);
  static YAML::Node parse(const std::string& text, const YamlReader& reader);

  [[noreturn]] void fail(const YAML::Node& at, const std::string& key,
                         const std::string& message) const;
  // A mapping whose keys are plain names, each given once.
  void unique_keys(const YAML::Node& map, const std::string& path) const;
  // unique_keys, and each key one of `keys`.
  void allow_keys(const YAML::Node& map, const std::string& path,
                  std::initializer_list<const char*> keys) const;
  YAML::Node require(const YAML::Node& map, const char* key, const std::string& path) const;
  // The list at `map[key]`: empty when absent and not required.
  YAML::Node list(const YAML::Node& map, const char* key, const std::string& path,
                  bool required) const;
  double number(const YAML::Node& n, const std::string& key) const;
  double positive(const YAML::Node& n, const std::string& key) const;
  int integer(const YAML::Node& n, const std::string& key) const;
  bool boolean(const YAML::Node& n, const std::string& key) const;
  std::string text(const YAML::Node& n, const std::string& key) const;
  std::vector<double> numbers(const YAML::Node& n, const std::string& key, std::size_t min_size,
                              std::size_t max_size) const;
  // Four integers [x, y, w, h] of a pixel rectangle, each within +-2^24.
  std::vector<int> pixel_rect(const YAML::Node& n, const std::string& key) const;
  // Fails unless `rect` ([x, y, w, h], as pixel_rect gives) is a non-empty region inside a
  // width x height `image` ("photo", "image"): a crop of a photo or texture.
  void crop_inside(const YAML::Node& n, const std::string& key, const std::vector<int>& rect,
                   int width, int height, const std::string& image) const;

  const std::string& file() const { return file_; }

 private:
  std::string file_;
  Raise raise_;
};

}  // namespace lookout::common
