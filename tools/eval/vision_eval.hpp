// The paper's vision evaluation (sections 4.1 and 4.2) on the simulator's eval worlds, behind
// `lookout eval vision`: five objects at the worlds' nodes 1..8 (0.5 m to 4 m from the objects'
// plane), several perturbed images per position (pan/tilt jitter, sensor noise and lighting from
// the frame seed), objects trained from their texture photos (never from renders of the scene)
// with backgrounds that appear in neither world, hypotheses judged against the renderer's
// ground-truth object labels. Results as Markdown tables (docs/EVALUATION.md), optional PNG plots
// of Figures 7 to 10 and a JSON file.
#pragma once

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

#include "vision/options.hpp"

namespace lookout::tools {

struct VisionEvalConfig {
  std::filesystem::path worlds_dir;  // holds eval_wall.yaml and eval_office.yaml
  std::filesystem::path photos_dir = "/usr/share/doc/opencv-doc/examples/data";  // backgrounds
  std::vector<std::string> worlds = {"eval_wall", "eval_office"};
  std::vector<std::string> objects;  // empty: every object of the world
  std::vector<int> nodes = {1, 2, 3, 4, 5, 6, 7, 8};
  int images_per_position = 5;
  // Perturbation seed: pan/tilt jitter, sensor noise and lighting of every image; 0 gives the
  // figures in docs/EVALUATION.md. Far cells hold few images, so compare seeds before reading
  // a single cell.
  uint64_t seed = 0;
  double hand_threshold = 0.20;  // compared with the automatic one
  bool quick = false;            // detection and distance only (no recognition, no search)
  // The robot at the nodes themselves (on the worlds' centre line) instead of straight in front
  // of each object at the node's distance.
  bool from_nodes = false;
  std::filesystem::path png_dir;    // plots when not empty
  std::filesystem::path json_file;  // results when not empty
  vision::VisionOptions options;
};

// Runs the evaluation: tables on `tables`, one progress line per position on `progress`.
// Throws std::invalid_argument (bad configuration) or std::runtime_error (unreadable world,
// photo or output file).
void run_vision_eval(const VisionEvalConfig& config, std::ostream& tables, std::ostream& progress);

}  // namespace lookout::tools
