// lookout detect: RFCH attention on one image, as the initial step of the visual search sees it.
// For each object: its vote matrix, the hypotheses (cells above its threshold that beat their 8
// neighbours) with scores, the distance estimated from the vote matrix and from SIFT, and what
// the three-step search decides; then the zoom windows (after reduction and sharing).
//
//   lookout detect --db DIR (--image FILE | --mcap FILE --topic T [--index N]) [--objects A,B]
//   [--hfov DEG] [--json OUT] [--png OUT]
//
// JSON (units in the field names): {image, width_px, height_px, hfov_deg, objects: [{name,
// threshold, vote_matrix: {rows, cols, cell_px, max_similarity}, hypotheses: [{x_px, y_px,
// score}], distance_vote_matrix_m, distance_sift_m, sift_matches, decision, final_zoom}],
// zoom_windows: [{step, objects, x_px, y_px, width_px, height_px, zoom}]}. The PNG overlays the
// hypotheses (circles sized by score) and the windows on the image, like the paper's Figures 4, 6.
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <iostream>

#include "tools/vision/common.hpp"
#include "vision/distance.hpp"
#include "vision/rfch.hpp"
#include "vision/sift.hpp"
#include "vision/visual_search.hpp"

using namespace lookout;

int main(int argc, char** argv) {
  const auto args = tools::parse_vision_args(argc, argv, "detect");
  try {
    const auto in = tools::load_vision_input(args);
    const vision::CameraModel camera(in.options);
    const double hfov = camera.hfov_rad(1.0);
    const vision::SiftFeatures image_sift = vision::extract_sift(in.image);
    vision::VisualSearch search(in.db, in.objects, vision::CameraState{0, 0, 1},
                                vision::RobotPose{}, in.options);
    search.process(vision::Frame{in.image, vision::CameraState{0, 0, 1}});

    nlohmann::json j;
    j["image"] = in.source;
    j["width_px"] = in.image.cols;
    j["height_px"] = in.image.rows;
    j["hfov_deg"] = in.options.hfov_at_1x_deg;
    cv::Mat png = in.image.clone();
    for (std::size_t k = 0; k < in.objects.size(); ++k) {
      const auto& model = in.db.get(in.objects[k]);
      const auto vm = vision::compute_vote_matrix(in.image, model.rfch, in.options);
      const auto hyps = vision::object_hypotheses(vm, model.rfch, model.threshold, in.options);
      double max_similarity = 0;
      cv::minMaxLoc(vm.votes, nullptr, &max_similarity);
      nlohmann::json o;
      o["name"] = model.name;
      o["threshold"] = model.threshold;
      o["vote_matrix"] = {{"rows", vm.rows()},
                          {"cols", vm.cols()},
                          {"cell_px", vm.cell_px},
                          {"max_similarity", max_similarity}};
      o["hypotheses"] = nlohmann::json::array();
      for (const auto& h : hyps) {
        o["hypotheses"].push_back(
            {{"x_px", h.image_point.x}, {"y_px", h.image_point.y}, {"score", h.score}});
        cv::circle(png, h.image_point, 3 + static_cast<int>(8 * h.score), tools::object_colour(k),
                   1, cv::LINE_AA);
      }
      o["distance_vote_matrix_m"] = nullptr;
      if (!hyps.empty()) {
        const auto d = vision::estimate_distance_from_votes(
            vm, hyps.front(), model.threshold, model.width_m, model.height_m, hfov, in.options);
        o["distance_vote_matrix_m"] = d.distance_m;
        cv::putText(png, model.name, hyps.front().image_point + cv::Point2d(6, -6),
                    cv::FONT_HERSHEY_SIMPLEX, 0.35, tools::object_colour(k), 1, cv::LINE_AA);
      }
      const auto matches = vision::match_sift(model.sift, image_sift, in.options.sift_ratio);
      o["sift_matches"] = matches.size();
      o["distance_sift_m"] = nullptr;
      if (auto ds = vision::estimate_distance_from_sift(matches, model.width_m, model.roi.width,
                                                        in.image.cols, hfov, in.options)) {
        o["distance_sift_m"] = ds->distance_m;
      }
      for (const auto& t : search.transitions()) {
        if (t.object != model.name) continue;
        o["decision"] = vision::to_string(t.decision);
        o["final_zoom"] = t.final_zoom;
      }
      j["objects"].push_back(o);
    }
    // Windows where the search would zoom next, drawn where they lie in this image.
    j["zoom_windows"] = nlohmann::json::array();
    const double f = camera.focal_px(1.0);
    for (const auto& r : search.pending_requests()) {
      const double cx = in.image.cols / 2.0 - f * std::tan(r.camera.pan_rad);
      const double cy = in.image.rows / 2.0 - f * std::tan(r.camera.tilt_rad);
      const double w = in.image.cols / r.camera.zoom, h = in.image.rows / r.camera.zoom;
      j["zoom_windows"].push_back({{"step", vision::to_string(r.step)},
                                   {"objects", r.objects},
                                   {"x_px", cx - w / 2},
                                   {"y_px", cy - h / 2},
                                   {"width_px", w},
                                   {"height_px", h},
                                   {"zoom", r.camera.zoom}});
      cv::rectangle(png, cv::Rect2d(cx - w / 2, cy - h / 2, w, h), cv::Scalar(255, 255, 255), 1);
    }
    tools::write_outputs(args, j, png);
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "lookout detect: " << e.what() << "\n";
    return 1;
  }
}
