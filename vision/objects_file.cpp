#include "vision/objects_file.hpp"

#include <opencv2/imgcodecs.hpp>

#include <iomanip>
#include <set>
#include <sstream>

#include "common/yaml_reader.hpp"

namespace lookout::vision {

namespace fs = std::filesystem;

namespace {

ObjectPhoto read_photo(const common::YamlReader& r, const YAML::Node& n, const std::string& key,
                       const fs::path& photo_dir) {
  // yaml-cpp nodes are references: bind each once, never assign one to another.
  if (n.IsMap()) r.allow_keys(n, key, {"file", "crop"});
  const YAML::Node file = n.IsMap() ? r.require(n, "file", key) : n;
  const YAML::Node crop = n.IsMap() ? n["crop"] : YAML::Node();
  const std::string file_key = n.IsMap() ? key + ".file" : key;
  fs::path p = r.text(file, file_key);
  if (p.is_relative()) p = photo_dir / p;
  p = p.lexically_normal();
  std::error_code ec;
  if (!fs::is_regular_file(p, ec))
    r.fail(file, file_key, "photo '" + p.string() + "' does not exist");
  ObjectPhoto photo;
  photo.path = p.string();
  photo.image = cv::imread(photo.path, cv::IMREAD_COLOR);
  if (photo.image.empty())
    r.fail(file, file_key, "photo '" + p.string() + "' is not a readable image");
  if (n.IsMap() && crop) {
    const auto v = r.pixel_rect(crop, key + ".crop");
    r.crop_inside(crop, key + ".crop", v, photo.image.cols, photo.image.rows, "photo");
    photo.image = photo.image(cv::Rect(v[0], v[1], v[2], v[3])).clone();
  }
  return photo;
}

}  // namespace

std::vector<KnownObject> load_objects_file(const fs::path& path) {
  const common::YamlReader r(path.string());
  const YAML::Node root = common::YamlReader::load_file(path, r);
  r.allow_keys(root, "", {"photo_dir", "objects"});
  fs::path base = path.parent_path();
  if (base.empty()) base = ".";
  fs::path photo_dir = base;
  if (root["photo_dir"]) {
    fs::path d = r.text(root["photo_dir"], "photo_dir");
    photo_dir = d.is_relative() ? base / d : d;
    std::error_code ec;
    if (!fs::is_directory(photo_dir, ec)) {
      r.fail(root["photo_dir"], "photo_dir",
             "folder '" + photo_dir.lexically_normal().string() + "' does not exist");
    }
  }
  const YAML::Node list = r.list(root, "objects", "", true);
  if (list.size() == 0) r.fail(list, "objects", "must name at least one object");
  std::vector<KnownObject> out;
  std::set<std::string> names;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string at = "objects[" + std::to_string(i) + "]";
    r.allow_keys(n, at, {"name", "width", "height", "depth", "unique", "photos"});
    KnownObject k;
    k.name = r.text(r.require(n, "name", at), at + ".name");
    if (!names.insert(k.name).second)
      r.fail(n["name"], at + ".name", "'" + k.name + "' is named twice");
    k.width_m = r.positive(r.require(n, "width", at), at + ".width");
    k.height_m = r.positive(r.require(n, "height", at), at + ".height");
    k.depth_m = r.positive(r.require(n, "depth", at), at + ".depth");
    if (n["unique"]) k.unique = r.boolean(n["unique"], at + ".unique");
    const YAML::Node photos = r.list(n, "photos", at, true);
    if (photos.size() == 0) r.fail(photos, at + ".photos", "needs at least one photo");
    for (std::size_t j = 0; j < photos.size(); ++j) {
      k.photos.push_back(
          read_photo(r, photos[j], at + ".photos[" + std::to_string(j) + "]", photo_dir));
    }
    out.push_back(std::move(k));
  }
  return out;
}

std::string write_objects_file(const std::vector<ObjectEntry>& objects) {
  // Plain text rather than YAML::Emitter: sizes as written by people (0.2, not 0.200000000001).
  std::ostringstream out;
  out << std::setprecision(6) << "objects:\n";
  auto quoted = [](const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("''") : std::string(1, c);
    return q + "'";
  };
  for (const auto& o : objects) {
    out << "  - name: " << quoted(o.name) << "\n"
        << "    width: " << o.width_m << "\n"
        << "    height: " << o.height_m << "\n"
        << "    depth: " << o.depth_m << "\n"
        << "    unique: " << (o.unique ? "true" : "false") << "\n"
        << "    photos:\n";
    for (const auto& p : o.photos) {
      out << "      - ";
      if (p.crop.empty()) {
        out << quoted(p.path) << "\n";
        continue;
      }
      out << "{file: " << quoted(p.path) << ", crop: [";
      for (std::size_t i = 0; i < p.crop.size(); ++i) out << (i ? ", " : "") << p.crop[i];
      out << "]}\n";
    }
  }
  return out.str();
}

}  // namespace lookout::vision
