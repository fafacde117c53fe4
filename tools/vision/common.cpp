#include "tools/vision/common.hpp"

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cerrno>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <stdexcept>

#include "components/search/conversions.hpp"
#include "tools/cli.hpp"
#include "tools/record/bag_image.hpp"

namespace lookout::tools {

VisionToolArgs parse_vision_args(int argc, char** argv, const std::string& tool) {
  auto usage = [&](const std::string& error) {
    std::cerr
        << "lookout " << tool << ": " << error << "\nusage: lookout " << tool
        << " --db DIR (--image FILE | --mcap FILE --topic TOPIC [--index N]) [--objects A,B]"
        << " [--hfov DEG] [--json OUT] [--png OUT]\n"
        << "  --mcap, --topic, --index: the N-th (0-based, default 0) sensor_msgs/Image message\n"
        << "    on TOPIC of a recording (lookout record) instead of an image file\n"
        << "  --hfov: horizontal field of view of the camera at 1x, degrees\n";
    std::exit(error == "help" ? 0 : 2);
  };
  VisionToolArgs a;
  for (int i = 1; i < argc; ++i) {
    const std::string key = argv[i];
    if (key == "-h" || key == "--help") usage("help");
    if (i + 1 >= argc) usage(key + " needs a value");
    const std::string value = argv[++i];
    if (key == "--db") {
      a.db = value;
    } else if (key == "--image") {
      a.image = value;
    } else if (key == "--mcap") {
      a.mcap = value;
    } else if (key == "--topic") {
      a.topic = value;
    } else if (key == "--index") {
      char* end = nullptr;
      errno = 0;
      const unsigned long long v = std::strtoull(value.c_str(), &end, 10);
      if (value.empty() || value[0] == '-' || *end != '\0' || errno != 0) {
        usage("--index needs a message number (0, 1, ...)");
      }
      a.index = static_cast<std::size_t>(v);
    } else if (key == "--json") {
      a.json = value;
    } else if (key == "--png") {
      a.png = value;
    } else if (key == "--objects") {
      a.objects = tools::split_list(value);
    } else if (key == "--hfov") {
      char* end = nullptr;
      const double v = std::strtod(value.c_str(), &end);
      if (*end != '\0' || !(v > 0 && v < 180)) usage("--hfov needs degrees in (0, 180)");
      a.hfov_deg = v;
    } else {
      usage("unknown option " + key);
    }
  }
  if (a.db.empty()) usage("--db is required");
  if (a.image.empty() && a.mcap.empty()) usage("--image or --mcap is required");
  if (!a.image.empty() && !a.mcap.empty()) usage("--image and --mcap exclude each other");
  if (!a.mcap.empty() && a.topic.empty()) usage("--mcap needs --topic");
  if (a.mcap.empty() && (!a.topic.empty() || a.index != 0))
    usage("--topic and --index need --mcap");
  return a;
}

VisionInput load_vision_input(const VisionToolArgs& args) {
  VisionInput in;
  in.db = vision::ObjectDatabase::load(args.db);
  if (args.hfov_deg) in.options.hfov_at_1x_deg = *args.hfov_deg;
  in.options.validate();
  cv::Mat image;
  if (args.mcap.empty()) {
    image = cv::imread(args.image, cv::IMREAD_COLOR);
    if (image.empty()) throw std::runtime_error(args.image + ": not an image OpenCV can read");
    in.source = args.image;
  } else {
    const auto frame = bag::read_recorded_image(args.mcap, args.topic, args.index);
    in.source = args.mcap + " " + frame.topic + " [" + std::to_string(args.index) + "]";
    try {
      image = search::to_bgr(frame.image).clone();  // to_bgr may share the message's buffer
    } catch (const std::invalid_argument& e) {
      throw std::runtime_error(in.source + ": " + frame.image.encoding + " " +
                               std::to_string(frame.image.width) + "x" +
                               std::to_string(frame.image.height) + " image: " + e.what());
    }
  }
  const cv::Size size(in.options.image_width_px, in.options.image_height_px);
  if (image.size() != size) cv::resize(image, image, size, 0, 0, cv::INTER_AREA);
  in.image = image;
  in.objects = args.objects.empty() ? in.db.names() : args.objects;
  for (const auto& name : in.objects) {
    if (!in.db.find(name)) throw std::runtime_error(args.db + ": no object '" + name + "'");
  }
  return in;
}

cv::Scalar object_colour(std::size_t index) {
  static const cv::Scalar colours[] = {{0, 0, 230},   {0, 170, 0},   {230, 80, 0}, {0, 190, 230},
                                       {200, 0, 200}, {230, 200, 0}, {90, 90, 90}};
  return colours[index % (sizeof colours / sizeof colours[0])];
}

void write_outputs(const VisionToolArgs& args, const nlohmann::json& json, const cv::Mat& png) {
  const std::string text = json.dump(2);
  if (args.json.empty()) {
    std::cout << text << "\n";
  } else if (!(std::ofstream(args.json) << text << "\n")) {
    throw std::runtime_error(args.json + ": cannot write the JSON");
  }
  if (!args.png.empty() && !cv::imwrite(args.png, png)) {
    throw std::runtime_error(args.png + ": cannot write the image");
  }
}

}  // namespace lookout::tools
