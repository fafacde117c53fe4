// What `lookout detect` and `lookout recognize` share: arguments, the database and image they
// read, and the colours they draw with.
#pragma once

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "vision/object_database.hpp"
#include "vision/options.hpp"

namespace lookout::tools {

struct VisionToolArgs {
  std::string db, image, json, png;
  // A frame of a recording instead of --image: the index-th message on topic in the MCAP file.
  std::string mcap, topic;
  std::size_t index = 0;
  std::vector<std::string> objects;  // empty: every object of the database
  std::optional<double> hfov_deg;
};

// Parses --db (--image FILE | --mcap FILE --topic T [--index N]) [--objects A,B] [--hfov DEG]
// [--json OUT] [--png OUT]; exits with a usage message (status 2) on bad arguments.
VisionToolArgs parse_vision_args(int argc, char** argv, const std::string& tool);

struct VisionInput {
  vision::ObjectDatabase db;
  cv::Mat image;       // BGR, resized to the options' image size when it differs
  std::string source;  // the image file, or "FILE.mcap /topic [N]"
  vision::VisionOptions options;
  std::vector<std::string> objects;
};
// Throws std::runtime_error naming the file (unreadable image, corrupt database, unknown object;
// for a recorded frame also the recording's errors: bag::read_recorded_image, and an encoding
// other than bgr8, rgb8, mono8, bgra8, rgba8 or data whose size is not step x height).
VisionInput load_vision_input(const VisionToolArgs& args);

cv::Scalar object_colour(std::size_t index);

// Writes the JSON to --json (else standard output) and the overlay to --png if asked; throws
// std::runtime_error naming a file it cannot write.
void write_outputs(const VisionToolArgs& args, const nlohmann::json& json, const cv::Mat& png);

}  // namespace lookout::tools
