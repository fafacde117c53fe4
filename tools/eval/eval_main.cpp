// lookout-eval: evaluations on the simulator. `lookout eval vision` runs the paper's vision
// evaluation (sections 4.1 and 4.2; tools/eval/vision_eval.hpp): Markdown tables on stdout,
// progress on stderr, optional PNG plots of Figures 7 to 10 and a JSON file. `lookout eval
// search` reports on finished whole searches (tools/eval/search_eval.hpp; the runs are made by
// launch_scripts/eval_search.sh).
//
//   lookout eval search [--json FILE] [--found-m M] [--wrong-m M]
//                       [--detection-vote-cells C] [--tilt-at-final-zoom 0|1] RUN_DIR...
//   lookout eval vision [--worlds DIR] [--png DIR] [--json FILE] [--options FILE]
//                       [--world NAME]... [--objects A,B] [--nodes 1,2] [--images N]
//                       [--hand T] [--stride PX] [--scales 1,0.5] [--tolerance F]
//                       [--label-fraction F] [--seed N] [--quick]
//                       [--from-nodes]
#include <exception>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "tools/cli.hpp"
#include "tools/eval/search_eval.hpp"
#include "tools/eval/vision_eval.hpp"
#include "vision/options.hpp"

namespace {

constexpr const char* kUsage =
    "usage: lookout eval vision [--worlds DIR] [--png DIR] [--json FILE] [--options FILE]\n"
    "                           [--world NAME]... [--objects A,B] [--nodes 1,..,8] [--images N]\n"
    "                           [--hand T] [--stride PX] [--scales 1,0.5,0.25] [--tolerance F]\n"
    "                           [--label-fraction F] [--seed N]\n"
    "                           [--quick] [--from-nodes]\n"
    "  --worlds DIR    folder of eval_wall.yaml and eval_office.yaml (default " LOOKOUT_WORLDS_DIR
    ")\n"
    "  --png DIR       plots of Figures 7-10 per world\n"
    "  --json FILE     every figure as JSON\n"
    "  --options FILE  vision options (YAML, vision/options.hpp); the flags below override them\n"
    "  --world NAME    only this world (repeatable; default eval_wall and eval_office)\n"
    "  --objects A,B   only these objects; --nodes: only these distances (node k is 0.5 k m)\n"
    "  --images N      perturbed images per position (default 5, the paper's)\n"
    "  --hand T        hand-set threshold compared with the automatic one (default 0.20)\n"
    "  --stride PX, --scales S,.., --tolerance F, --label-fraction F: rfch.label_stride_px,\n"
    "                  rfch.training_scales, association_tolerance, distance_label_fraction\n"
    "  --best-scale 0|1 rfch.best_training_scale; --vote-mass N: distance_vote_mass_cells\n"
    "  --peak-fraction F association_peak_fraction; --mass-tolerance F: rfch.scale_mass_tolerance\n"
    "  --background-weight F rfch.background_weight; --frame-weight F: "
    "rfch.frame_background_weight\n"
    "  --seed N        perturbation seed (default 0, the figures in docs/EVALUATION.md)\n"
    "  --quick         detection and distance only (no recognition, no whole search)\n"
    "  --from-nodes    robot at the nodes (centre line), not straight in front of each object\n"
    "usage: lookout eval search [--json FILE] [--found-m M] [--wrong-m M]\n"
    "                           [--detection-vote-cells C] [--tilt-at-final-zoom 0|1] RUN_DIR...\n"
    "  RUN_DIR         a finished simulated search's run folder (its results.json); its\n"
    "                  exhaustive/ subfolder, when there is one, is the baseline of the same "
    "world;\n"
    "                  with its world.yaml, each miss is classified (not coverable, not covered\n"
    "                  by the plan, covered but not recognized) and its reason given\n"
    "  --found-m M     a find within M of the truth is found (default 0.15)\n"
    "  --wrong-m M     a find farther than M is a wrong report (default 0.30)\n"
    "  --detection-vote-cells C, --tilt-at-final-zoom 0|1: the planner's options the misses are\n"
    "                  classified with (default 2 and 1, sim_search.params.yaml's)\n"
    "  --json FILE     every outcome as JSON\n";

int usage(const std::string& error) {
  std::cerr << "lookout eval: " << error << "\n" << kUsage;
  return 2;
}

std::vector<std::string> split(const std::string& flag, const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    if (part.empty()) throw std::invalid_argument(flag + ": empty item in '" + text + "'");
    out.push_back(part);
  }
  if (out.empty()) throw std::invalid_argument(flag + ": empty list");
  return out;
}

// lookout eval search: a Markdown report on stdout (and JSON) over the runs given.
int evaluate_searches(int argc, char** argv) {
  lookout::tools::SearchEvalThresholds thresholds;
  lookout::planning::PlannerOptions planner = lookout::tools::shipped_search_planner_options();
  std::string json;
  std::vector<std::string> dirs;
  try {
    for (int i = 2; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag.rfind("--", 0) != 0) {
        dirs.push_back(flag);
        continue;
      }
      if (i + 1 >= argc) return usage(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--json") {
        json = value;
      } else if (flag == "--found-m") {
        thresholds.found_m = lookout::tools::parse_number(flag, value);
      } else if (flag == "--wrong-m") {
        thresholds.wrong_m = lookout::tools::parse_number(flag, value);
      } else if (flag == "--detection-vote-cells") {
        planner.detection_vote_cells = lookout::tools::parse_number(flag, value);
      } else if (flag == "--tilt-at-final-zoom") {
        planner.tilt_at_final_zoom = lookout::tools::parse_integer(flag, value, 0, 1) != 0;
      } else {
        return usage("unknown flag " + flag);
      }
    }
    if (dirs.empty()) return usage("search: which run folders?");
    if (!(thresholds.found_m > 0 && thresholds.found_m <= thresholds.wrong_m))
      return usage("--found-m must be positive and at most --wrong-m");
    planner.validate();
    std::vector<lookout::tools::RunEvaluation> runs;
    for (const auto& d : dirs) runs.push_back(lookout::tools::evaluate_run(d, thresholds, planner));
    lookout::tools::write_search_report(runs, thresholds, std::cout);
    if (!json.empty()) {
      std::ofstream out(json);
      out << lookout::tools::search_report_json(runs).dump(2) << "\n";
      if (!out.flush()) {
        std::cerr << "lookout eval: cannot write " << json << "\n";
        return 1;
      }
    }
  } catch (const std::invalid_argument& e) {
    std::cerr << "lookout eval: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  using lookout::tools::parse_integer;
  using lookout::tools::parse_number;
  const std::string what = argc > 1 ? argv[1] : "";
  if (what == "--help" || what == "-h") {
    std::cout << kUsage;
    return 0;
  }
  if (what == "search") return evaluate_searches(argc, argv);
  if (what != "vision")
    return usage(what.empty() ? "what to evaluate?" : "unknown evaluation '" + what + "'");
  lookout::tools::VisionEvalConfig config;
  config.worlds_dir = LOOKOUT_WORLDS_DIR;
  std::vector<std::string> worlds;
  try {
    // The options file first, so that the flags override it wherever they appear.
    for (int i = 2; i + 1 < argc; ++i) {
      if (std::string(argv[i]) == "--options")
        config.options = lookout::vision::load_vision_options(argv[i + 1]);
    }
    for (int i = 2; i < argc; ++i) {
      const std::string flag = argv[i];
      if (flag == "--help" || flag == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (flag == "--quick") {
        config.quick = true;
        continue;
      }
      if (flag == "--from-nodes") {
        config.from_nodes = true;
        continue;
      }
      if (i + 1 >= argc) return usage(flag + " needs a value");
      const std::string value = argv[++i];
      if (flag == "--worlds") {
        config.worlds_dir = value;
      } else if (flag == "--png") {
        config.png_dir = value;
      } else if (flag == "--json") {
        config.json_file = value;
      } else if (flag == "--options") {
        // read above
      } else if (flag == "--world") {
        worlds.push_back(value);
      } else if (flag == "--objects") {
        config.objects = split(flag, value);
      } else if (flag == "--nodes") {
        config.nodes.clear();
        for (const auto& n : split(flag, value)) {
          config.nodes.push_back(static_cast<int>(parse_integer(flag, n, 1, 8)));
        }
      } else if (flag == "--images") {
        config.images_per_position = static_cast<int>(parse_integer(flag, value, 1, 100));
      } else if (flag == "--seed") {
        config.seed = static_cast<uint64_t>(parse_integer(flag, value, 0, 1000000));
      } else if (flag == "--hand") {
        config.hand_threshold = parse_number(flag, value);
      } else if (flag == "--stride") {
        config.options.rfch.label_stride_px = static_cast<int>(parse_integer(flag, value, 1, 8));
      } else if (flag == "--scales") {
        config.options.rfch.training_scales.clear();
        for (const auto& s : split(flag, value)) {
          config.options.rfch.training_scales.push_back(parse_number(flag, s));
        }
      } else if (flag == "--mass-tolerance") {
        config.options.rfch.scale_mass_tolerance = parse_number(flag, value);
      } else if (flag == "--background-weight") {
        config.options.rfch.background_weight = parse_number(flag, value);
      } else if (flag == "--frame-weight") {
        config.options.rfch.frame_background_weight = parse_number(flag, value);
      } else if (flag == "--peak-fraction") {
        config.options.association_peak_fraction = parse_number(flag, value);
      } else if (flag == "--vote-mass") {
        config.options.distance_vote_mass_cells =
            static_cast<int>(parse_integer(flag, value, 0, 100));
      } else if (flag == "--best-scale") {
        config.options.rfch.best_training_scale = parse_integer(flag, value, 0, 1) != 0;
      } else if (flag == "--label-fraction") {
        config.options.distance_label_fraction = parse_number(flag, value);
      } else if (flag == "--tolerance") {
        config.options.association_tolerance = parse_number(flag, value);
      } else {
        return usage("unknown flag " + flag);
      }
    }
    if (!worlds.empty()) config.worlds = worlds;
    lookout::tools::run_vision_eval(config, std::cout, std::cerr);
  } catch (const std::invalid_argument& e) {
    return usage(e.what());
  } catch (const std::exception& e) {
    std::cerr << e.what() << "\n";
    return 1;
  }
  return 0;
}
