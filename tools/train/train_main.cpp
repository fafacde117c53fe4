// lookout-train: train one object (RFCH model, automatic or manual threshold, SIFT features) and
// add it to the object database in DIR (created when absent; an object of the same name is
// replaced). Sizes in metres.
//
//   lookout train --name N --image FILE [--roi x,y,w,h] --width M --height M --db DIR
//                 [--background FILE]... [--threshold T]
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>

#include "tools/cli.hpp"
#include "vision/object_database.hpp"
#include "vision/options.hpp"

namespace {

int usage(const std::string& error) {
  std::cerr << "lookout train: " << error
            << "\nusage: lookout train --name N --image FILE [--roi x,y,w,h] --width M --height M"
               " --db DIR [--background FILE]... [--threshold T]\n";
  return 2;
}

cv::Mat read_image(const std::string& path) {
  cv::Mat m = cv::imread(path, cv::IMREAD_COLOR);
  if (m.empty()) throw std::invalid_argument("cannot read image " + path);
  return m;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace lookout::vision;
  ObjectTrainingInput in;
  std::string image, db_dir;
  bool have_width = false, have_height = false;
  try {
    for (int i = 1; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        usage("train an object");
        return 0;
      }
      if (i + 1 >= argc) return usage(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--name") {
        in.name = value;
      } else if (flag == "--image") {
        image = value;
      } else if (flag == "--roi") {
        std::vector<int> v;
        std::stringstream ss(value);
        std::string part;
        while (std::getline(ss, part, ','))
          v.push_back(static_cast<int>(lookout::tools::parse_integer(flag, part, 0, 1 << 30)));
        if (v.size() != 4) return usage("--roi must be x,y,w,h");
        in.roi = cv::Rect(v[0], v[1], v[2], v[3]);
      } else if (flag == "--width") {
        in.width_m = lookout::tools::parse_number(flag, value);
        have_width = true;
      } else if (flag == "--height") {
        in.height_m = lookout::tools::parse_number(flag, value);
        have_height = true;
      } else if (flag == "--db") {
        db_dir = value;
      } else if (flag == "--background") {
        in.backgrounds.push_back(read_image(value));
      } else if (flag == "--threshold") {
        in.manual_threshold = lookout::tools::parse_number(flag, value);
      } else {
        return usage("unknown option " + flag);
      }
    }
    if (in.name.empty() || image.empty() || db_dir.empty() || !have_width || !have_height) {
      return usage("--name, --image, --width, --height and --db are required");
    }
    in.image = read_image(image);
    const VisionOptions options;
    ObjectModel model = train_object(in, options);
    ObjectDatabase db;
    if (std::filesystem::exists(std::filesystem::path(db_dir) / "objects.yaml")) {
      db = ObjectDatabase::load(db_dir);
    }
    std::printf("%s: %dx%d px region, %zu SIFT features, %d RFCH clusters, threshold %.3f (%s)\n",
                model.name.c_str(), model.roi.width, model.roi.height, model.sift.size(),
                model.rfch.clusters(), model.threshold, model.threshold_method.c_str());
    db.add(std::move(model));
    db.save(db_dir);
    std::printf("database %s: %zu objects\n", db_dir.c_str(), db.size());
  } catch (const std::exception& e) {
    std::cerr << "lookout train: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
