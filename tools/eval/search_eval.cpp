#include "tools/eval/search_eval.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <map>
#include <numbers>
#include <set>
#include <stdexcept>

#include "drivers/sim/planning_map.hpp"
#include "tools/octomap/coverage.hpp"
#include "tools/problem.hpp"

namespace lookout::tools {
namespace {

// Each missed object's class and reason, from the world in the run folder (nothing without it).
void classify_misses(const std::filesystem::path& run_dir, const nlohmann::json& results,
                     const planning::PlannerOptions& planner, RunEvaluation& r) {
  const auto world_file = run_dir / "world.yaml";
  if (!std::filesystem::exists(world_file) ||
      std::none_of(r.placed.begin(), r.placed.end(),
                   [](const ObjectOutcome& o) { return o.outcome == SearchOutcome::kMissed; }))
    return;
  std::vector<SearchedView> views;
  for (const auto& v : results.at("searched_views")) {
    views.push_back(
        {v.at("node").get<int>(), v.at("pan").get<double>(), v.at("tilt").get<double>()});
  }
  try {
    const sim::World world = sim::load_world(world_file);
    const planning::PlannerOptions options = sim::planner_options(world, planner);
    // The objects as the search's planner knew them: the objects file the world names.
    ProblemSources sources;
    sources.world = world_file.string();
    sources.objects_file = world.objects_file;
    const planning::PlanningProblem problem = planning_problem(world, sources, options.cell_size);
    const auto constraints = planning::compute_constraints(problem.objects, options);
    const sim::WorldRayCaster caster(world, /*include_objects=*/true);
    for (auto& o : r.placed) {
      if (o.outcome != SearchOutcome::kMissed) continue;
      const sim::SimObject* object = world.find_object(o.object);
      for (std::size_t k = 0; object && k < problem.objects.size(); ++k) {
        if (problem.objects[k].name != o.object) continue;
        o.miss = classify_miss(world, caster, *object, constraints[k], options, views);
        o.miss_text = describe(*o.miss, world_file.string());
      }
      if (!o.miss)
        o.miss_text = "unclassified: not in " + world_file.string() + " or its objects file";
    }
  } catch (const std::invalid_argument&) {
    throw;
  } catch (const std::exception& e) {
    throw std::invalid_argument(world_file.string() + ": " + e.what());
  }
}

nlohmann::json read_results(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open it");
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
}

// The error of each object's find (the first when found twice), by name.
std::map<std::string, std::pair<double, std::string>> errors_of(const nlohmann::json& results) {
  std::map<std::string, std::pair<double, std::string>> out;
  for (const auto& f : results.at("found")) {
    const auto name = f.at("object").get<std::string>();
    const double error = f.contains("error_m") ? f.at("error_m").get<double>() : -1.0;
    out.emplace(name, std::make_pair(error, f.value("distance_method", std::string())));
  }
  return out;
}

const char* name_of(SearchOutcome o) {
  switch (o) {
    case SearchOutcome::kFound:
      return "found";
    case SearchOutcome::kImprecise:
      return "imprecise";
    case SearchOutcome::kWrong:
      return "wrong";
    case SearchOutcome::kMissed:
      return "missed";
  }
  return "?";
}

std::string fixed(double v, int digits) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.*f", digits, v);
  return buffer;
}

nlohmann::json miss_json(const MissReason& m, const std::string& text) {
  nlohmann::json j{{"class", name_of(m.kind)},
                   {"reason", name_of(m.sight)},
                   {"node", m.node},
                   {"distance_m", m.distance_m},
                   {"angle_deg", m.angle * 180.0 / std::numbers::pi},
                   {"elevation_deg", m.elevation * 180.0 / std::numbers::pi},
                   {"interval_m", {m.min_distance_m, m.max_distance_m}},
                   {"seeing_nodes", m.seeing_nodes},
                   {"text", text}};
  for (Sight s : {Sight::kRange, Sight::kTilt, Sight::kAngle, Sight::kOccluded, Sight::kSeen})
    j["nodes_by_reason"][name_of(s)] = m.nodes_by_sight[static_cast<std::size_t>(s)];
  if (m.view >= 0) j["view"] = m.view;
  if (m.pose) {
    j["pan_deg"] = m.pose->pan * 180.0 / std::numbers::pi;
    j["tilt_deg"] = m.pose->tilt * 180.0 / std::numbers::pi;
    j["image_px"] = {m.image_px.x(), m.image_px.y()};
    j["whole_face_in_frame"] = m.whole_face_in_frame;
  }
  return j;
}

std::string percent(int part, int whole) {
  return whole > 0 ? fixed(100.0 * part / whole, 1) + "%" : "-";
}

}  // namespace

void SearchCounts::add(const SearchCounts& o) {
  placed += o.placed;
  found += o.found;
  imprecise += o.imprecise;
  wrong += o.wrong;
  missed += o.missed;
  not_coverable += o.not_coverable;
  not_covered += o.not_covered;
  not_recognized += o.not_recognized;
  unclassified += o.unclassified;
  for (int k = 0; k < 6; ++k) not_coverable_by[k] += o.not_coverable_by[k];
}

planning::PlannerOptions shipped_search_planner_options() {
  planning::PlannerOptions o;
  o.detection_vote_cells = 2.0;
  o.tilt_at_final_zoom = true;
  return o;
}

SearchCounts RunEvaluation::counts() const {
  SearchCounts c;
  for (const auto& o : placed) {
    ++c.placed;
    if (o.outcome == SearchOutcome::kMissed) {
      if (!o.miss) {
        ++c.unclassified;
      } else if (o.miss->kind == MissClass::kNotCoverable) {
        ++c.not_coverable;
        ++c.not_coverable_by[static_cast<int>(o.miss->sight)];
      } else if (o.miss->kind == MissClass::kNotCovered) {
        ++c.not_covered;
      } else {
        ++c.not_recognized;
      }
    }
    switch (o.outcome) {
      case SearchOutcome::kFound:
        ++c.found;
        break;
      case SearchOutcome::kImprecise:
        ++c.imprecise;
        break;
      case SearchOutcome::kWrong:
        ++c.wrong;
        break;
      case SearchOutcome::kMissed:
        ++c.missed;
        break;
    }
  }
  return c;
}

RunEvaluation evaluate_run(const std::filesystem::path& run_dir,
                           const SearchEvalThresholds& thresholds,
                           const planning::PlannerOptions& planner) {
  const auto file = run_dir / "results.json";
  const nlohmann::json j = read_results(file);
  RunEvaluation r;
  r.run = run_dir.filename().string();
  if (r.run.empty()) r.run = run_dir.parent_path().filename().string();
  try {
    if (!j.contains("ground_truth")) {
      throw std::invalid_argument(
          "no ground_truth: not a simulated run, or one without sim/ground_truth");
    }
    r.state = j.at("state").get<std::string>();
    r.views = j.at("views_processed").get<int>();
    r.images = j.at("images_taken").get<int>();
    r.robot_time_s = j.at("robot_time_s").get<double>();
    const auto errors = errors_of(j);
    std::set<std::string> placed;
    for (const auto& t : j.at("ground_truth")) {
      ObjectOutcome o;
      o.object = t.at("object").get<std::string>();
      placed.insert(o.object);
      if (auto e = errors.find(o.object); e != errors.end()) {
        o.error_m = e->second.first;
        o.distance_method = e->second.second;
        o.outcome = o.error_m <= thresholds.found_m   ? SearchOutcome::kFound
                    : o.error_m <= thresholds.wrong_m ? SearchOutcome::kImprecise
                                                      : SearchOutcome::kWrong;
      }
      r.placed.push_back(o);
    }
    for (const auto& name : j.at("objects_requested")) {
      if (!placed.count(name.get<std::string>())) r.absent.push_back(name.get<std::string>());
    }
    for (const auto& name : r.absent) {
      if (errors.count(name)) r.absent_reported.push_back(name);
    }
    classify_misses(run_dir, j, planner, r);
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(file.string() + ": " + e.what());
  }
  const auto baseline = run_dir / "exhaustive" / "results.json";
  if (std::filesystem::exists(baseline)) {
    const RunEvaluation b = evaluate_run(run_dir / "exhaustive", thresholds, planner);
    r.baseline_robot_time_s = b.robot_time_s;
    r.baseline_found = b.counts().found;
  }
  return r;
}

void write_search_report(const std::vector<RunEvaluation>& runs,
                         const SearchEvalThresholds& thresholds, std::ostream& out) {
  out << "| run | state | placed | found (<= " << fixed(thresholds.found_m, 2)
      << " m) | imprecise | wrong (> " << fixed(thresholds.wrong_m, 2)
      << " m) | missed | absent reported | views | images | robot time s | exhaustive s |\n"
      << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  SearchCounts total;
  int absent = 0, absent_reported = 0, with_baseline = 0, baseline_same_found = 0;
  double ratio_sum = 0.0;
  for (const auto& r : runs) {
    const SearchCounts c = r.counts();
    total.add(c);
    absent += static_cast<int>(r.absent.size());
    absent_reported += static_cast<int>(r.absent_reported.size());
    out << "| " << r.run << " | " << r.state << " | " << c.placed << " | " << c.found << " | "
        << c.imprecise << " | " << c.wrong << " | " << c.missed << " | " << r.absent_reported.size()
        << " of " << r.absent.size() << " | " << r.views << " | " << r.images << " | "
        << fixed(r.robot_time_s, 0) << " | "
        << (r.baseline_robot_time_s ? fixed(*r.baseline_robot_time_s, 0) : "-") << " |\n";
    if (r.baseline_robot_time_s && *r.baseline_robot_time_s > 0) {
      ++with_baseline;
      ratio_sum += r.robot_time_s / *r.baseline_robot_time_s;
      if (r.baseline_found && *r.baseline_found == c.found) ++baseline_same_found;
    }
  }
  out << "\n";
  for (const auto& r : runs) {
    for (const auto& o : r.placed) {
      if (o.outcome == SearchOutcome::kFound) continue;
      out << "- " << r.run << ": " << o.object << " " << name_of(o.outcome);
      if (o.error_m >= 0)
        out << ", " << fixed(o.error_m, 2) << " m off (" << o.distance_method << ")";
      if (!o.miss_text.empty()) out << ": " << o.miss_text;
      out << "\n";
    }
    for (const auto& a : r.absent_reported)
      out << "- " << r.run << ": " << a << " ABSENT, reported\n";
  }
  const int reports = total.found + total.imprecise + total.wrong;
  out << "\nTotals over " << runs.size() << " run(s): " << total.placed << " placed objects, "
      << total.found << " found within " << fixed(thresholds.found_m, 2) << " m ("
      << percent(total.found, total.placed)
      << " of placed; "
      // Coverable: placed and not a miss that no node could see (a found object was seen).
      << percent(total.found, total.placed - total.not_coverable) << " of the "
      << total.placed - total.not_coverable << " coverable, goal 95%), " << total.imprecise
      << " imprecise, " << total.wrong << " wrong reports (" << percent(total.wrong, reports)
      << " of reports; goal under 1%), " << total.missed << " missed; " << absent_reported << " of "
      << absent << " absent objects reported (goal 0).\n";
  if (total.missed > 0) {
    const auto& by = total.not_coverable_by;
    out << "Misses: " << total.not_coverable << " not coverable (range "
        << by[static_cast<int>(Sight::kRange)] << ", tilt " << by[static_cast<int>(Sight::kTilt)]
        << ", viewing angle " << by[static_cast<int>(Sight::kAngle)] << ", occlusion "
        << by[static_cast<int>(Sight::kOccluded)] << "), " << total.not_covered
        << " not covered by the plan, " << total.not_recognized << " covered but not recognized";
    if (total.unclassified > 0) out << ", " << total.unclassified << " unclassified (no world)";
    out << ".\n";
  }
  if (with_baseline > 0) {
    out << "Robot time against the exhaustive baseline: " << fixed(ratio_sum / with_baseline, 2)
        << " on average over " << with_baseline << " run(s) (goal at most 0.5), the same objects"
        << " found in " << baseline_same_found << " of them.\n";
  }
}

nlohmann::json search_report_json(const std::vector<RunEvaluation>& runs) {
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : runs) {
    nlohmann::json o{{"run", r.run},
                     {"state", r.state},
                     {"views", r.views},
                     {"images", r.images},
                     {"absent", r.absent},
                     {"absent_reported", r.absent_reported},
                     {"robot_time_s", r.robot_time_s}};
    if (r.baseline_robot_time_s) o["exhaustive_robot_time_s"] = *r.baseline_robot_time_s;
    o["objects"] = nlohmann::json::array();
    for (const auto& p : r.placed) {
      nlohmann::json object{{"object", p.object},
                            {"outcome", name_of(p.outcome)},
                            {"error_m", p.error_m},
                            {"distance_method", p.distance_method}};
      if (p.miss) object["miss"] = miss_json(*p.miss, p.miss_text);
      o["objects"].push_back(object);
    }
    const SearchCounts c = r.counts();
    o["misses"] = {{"not_coverable", c.not_coverable},
                   {"not_covered", c.not_covered},
                   {"not_recognized", c.not_recognized},
                   {"unclassified", c.unclassified}};
    j.push_back(o);
  }
  return j;
}

}  // namespace lookout::tools
