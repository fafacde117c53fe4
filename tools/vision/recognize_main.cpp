// lookout recognize: SIFT recognition (paper 3.5) of each object in one image: the RFCH sanity
// check, the matched features against the object's training features (found at 5%), the SIFT
// distance, and the object's outline when the geometric check is on.
//
//   lookout recognize --db DIR (--image FILE | --mcap FILE --topic T [--index N]) [--objects A,B]
//   [--hfov DEG] [--json OUT] [--png OUT]
//
// JSON (units in the field names): {image, objects: [{name, found, sanity_passed,
// sanity_similarity, matched_features, training_features, fraction, distance_sift_m, x_px,
// y_px, outline_px: [[x, y]...]}]}. The PNG draws the outline (or a marker) of each found object.
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <iostream>

#include "tools/vision/common.hpp"
#include "vision/recognition.hpp"
#include "vision/sift.hpp"

using namespace lookout;

int main(int argc, char** argv) {
  const auto args = tools::parse_vision_args(argc, argv, "recognize");
  try {
    auto in = tools::load_vision_input(args);
    in.options.geometric_check = true;  // the outline comes from the homography
    const vision::CameraModel camera(in.options);
    const vision::SiftFeatures features = vision::extract_sift(in.image);
    nlohmann::json j;
    j["image"] = in.source;
    cv::Mat png = in.image.clone();
    for (std::size_t k = 0; k < in.objects.size(); ++k) {
      const auto& model = in.db.get(in.objects[k]);
      const auto r = vision::recognize(in.image, 1.0, model, camera, in.options, &features);
      nlohmann::json o;
      o["name"] = model.name;
      o["found"] = r.found;
      o["sanity_passed"] = r.sanity_passed;
      o["sanity_similarity"] = r.sanity_similarity;
      o["matched_features"] = r.matches;
      o["training_features"] = r.training_features;
      o["fraction"] = r.fraction;
      o["distance_sift_m"] = r.distance ? nlohmann::json(r.distance->distance_m) : nlohmann::json();
      o["x_px"] = r.image_point.x;
      o["y_px"] = r.image_point.y;
      o["outline_px"] = nlohmann::json::array();
      std::vector<cv::Point> poly;
      for (const auto& p : r.outline) {
        o["outline_px"].push_back({p.x, p.y});
        poly.emplace_back(cvRound(p.x), cvRound(p.y));
      }
      if (r.found) {
        if (poly.size() >= 3) {
          cv::polylines(png, poly, true, tools::object_colour(k), 2, cv::LINE_AA);
        } else {
          cv::drawMarker(png, r.image_point, tools::object_colour(k), cv::MARKER_CROSS, 14, 2);
        }
        cv::putText(png, model.name, r.image_point + cv::Point2d(8, -8), cv::FONT_HERSHEY_SIMPLEX,
                    0.4, tools::object_colour(k), 1, cv::LINE_AA);
      }
      j["objects"].push_back(o);
    }
    tools::write_outputs(args, j, png);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lookout recognize: " << e.what() << "\n";
    return 1;
  }
}
