// The objects a robot knows, from an objects file (docs/objects_format.md): each object's name,
// real size, whether it is unique, and one or more photos (optionally cropped) to train vision
// with. Planner, vision and search manager read this one file; it says nothing of where an
// object is, so the search learns nothing of the scene it searches.
#pragma once

#include <opencv2/core.hpp>

#include <filesystem>
#include <string>
#include <vector>

namespace lookout::vision {

struct ObjectPhoto {
  std::string path;  // absolute after loading
  cv::Mat image;     // BGR, cropped when the file gives a crop
};

struct KnownObject {
  std::string name;
  double width_m = 0.0;  // of the face the photos show
  double height_m = 0.0;
  double depth_m = 0.0;
  bool unique = true;
  std::vector<ObjectPhoto> photos;  // at least one
  const cv::Mat& photo() const { return photos.front().image; }
};

// Throws common::YamlError ("file:line: key: message") on a malformed file, a photo that is
// missing or unreadable, a crop outside its photo, or a name used twice.
std::vector<KnownObject> load_objects_file(const std::filesystem::path& path);

// The objects file's text for `objects` (the photos by path, crops already applied are not
// undone: give each photo's path and crop). Used by tools that make an objects file.
struct PhotoSource {
  std::string path;
  std::vector<int> crop;  // empty, or x, y, w, h
};
struct ObjectEntry {
  std::string name;
  double width_m = 0.0, height_m = 0.0, depth_m = 0.0;
  bool unique = true;
  std::vector<PhotoSource> photos;
};
std::string write_objects_file(const std::vector<ObjectEntry>& objects);

}  // namespace lookout::vision
