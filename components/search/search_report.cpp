#include "components/search/search_report.hpp"

#include <fcntl.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <stdexcept>

#include "components/search/conversions.hpp"
#include "idl/names.hpp"

namespace lookout::search {
namespace {

std::string number(int64_t n) {
  return std::to_string(n);
}

// True positions (front face centre) by object name, from the simulator's ground-truth YAML.
std::map<std::string, std::array<double, 3>> truth_positions(const std::string* yaml) {
  std::map<std::string, std::array<double, 3>> out;
  if (!yaml) return out;
  try {
    const YAML::Node root = YAML::Load(*yaml);
    for (const auto& o : root["objects"]) {
      const auto p = o["front_centre"];
      out[o["name"].as<std::string>()] = {p[0].as<double>(), p[1].as<double>(), p[2].as<double>()};
    }
  } catch (const YAML::Exception&) {
    // The report only: a malformed ground truth leaves the error column empty.
  }
  return out;
}

// Writes all of `text` to `path` and flushes it to the disk; "" or what failed.
std::string write_durably(const std::filesystem::path& path, const std::string& text) {
  const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) return "cannot create " + path.string() + ": " + std::strerror(errno);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const std::string why = std::strerror(errno);
      ::close(fd);
      return "cannot write " + path.string() + ": " + why;
    }
    done += static_cast<std::size_t>(n);
  }
  const bool synced = ::fsync(fd) == 0;
  const std::string why = synced ? "" : std::strerror(errno);
  ::close(fd);
  return synced ? "" : "cannot flush " + path.string() + ": " + why;
}

}  // namespace

nlohmann::json results_json(const SearchRecord& r) {
  const auto truth = truth_positions(r.ground_truth);
  nlohmann::json j;
  j["request_id"] = r.request_id;
  j["state"] = r.state;
  j["planner"] = r.plan ? r.plan->planner : "";
  j["planner_requested"] = r.planner;
  j["rooms_requested"] = r.rooms;
  j["end_reason"] = r.end_reason;
  j["objects_requested"] = r.requested;
  j["objects_left"] = r.left;
  j["views_processed"] = r.views_done;
  j["images_taken"] = r.images;
  j["zooms"] = r.zooms;
  j["robot_time_s"] = r.robot_time_s;
  j["wall_time_s"] = r.wall_time_s;
  j["skipped_views"] = r.skipped_views;
  j["unreachable_nodes"] = r.unreachable_nodes;
  if (r.plan) {
    j["uncovered_pairs"] = r.plan->uncovered_pairs;
    j["uncovered_pairs_by_object"] = nlohmann::json::object();
    for (const auto& u : r.plan->uncovered_by_object)
      j["uncovered_pairs_by_object"][u.object] = u.pairs;
  }
  j["pairs_at_unreachable_nodes"] = nlohmann::json::object();
  if (r.plan) {
    for (const auto& u : r.plan->pairs_at_unreachable_nodes)
      j["pairs_at_unreachable_nodes"][u.object] = u.pairs;
  }
  j["searched_views"] = nlohmann::json::array();
  for (const auto& v : r.searched_views)
    j["searched_views"].push_back({{"node", v.node}, {"pan", v.pan}, {"tilt", v.tilt}});
  j["found"] = nlohmann::json::array();
  for (const auto& f : r.found) {
    nlohmann::json o;
    o["object"] = f.object;
    o["position"] = {f.position.x, f.position.y, f.position.z};
    o["distance_m"] = f.distance;
    o["distance_method"] = idl::distance_method_name(f.distance_method);
    o["distance_method_id"] = f.distance_method;
    o["matched_features"] = f.matched_features;
    o["training_features"] = f.training_features;
    o["node"] = f.node_id;
    o["view"] = f.view_id;
    o["robot_time_s"] = f.robot_time;
    if (auto t = truth.find(f.object); t != truth.end()) {
      o["true_position"] = t->second;
      o["error_m"] = std::hypot(f.position.x - t->second[0], f.position.y - t->second[1],
                                f.position.z - t->second[2]);
    }
    j["found"].push_back(o);
  }
  // Where every placed object truly is (simulator runs only), so that an evaluation can tell the
  // objects missed from those that were never there (`lookout eval search`).
  if (!truth.empty()) {
    j["ground_truth"] = nlohmann::json::array();
    for (const auto& [name, position] : truth) {
      j["ground_truth"].push_back({{"object", name}, {"true_position", position}});
    }
  }
  return j;
}

SearchRecord read_results_file(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument(file.string() + ": cannot open it");
  SearchRecord r;
  try {
    const auto j = nlohmann::json::parse(in);
    r.request_id = j.at("request_id").get<uint32_t>();
    r.state = j.at("state").get<std::string>();
    r.requested = j.at("objects_requested").get<std::vector<std::string>>();
    r.left = j.at("objects_left").get<std::vector<std::string>>();
    r.rooms = j.at("rooms_requested").get<std::vector<int32_t>>();
    r.planner = j.value("planner_requested", std::string());
    r.views_done = j.at("views_processed").get<uint32_t>();
    r.images = j.at("images_taken").get<uint32_t>();
    r.zooms = j.at("zooms").get<uint32_t>();
    r.robot_time_s = j.at("robot_time_s").get<double>();
    for (const auto& v : j.at("searched_views")) {
      r.searched_views.push_back(
          {v.at("node").get<int>(), v.at("pan").get<double>(), v.at("tilt").get<double>()});
    }
    for (const auto& o : j.at("found")) {
      lookout_msgs::msg::ObjectFound f;
      f.request_id = r.request_id;
      f.object = o.at("object").get<std::string>();
      const auto p = o.at("position").get<std::array<double, 3>>();
      f.position.x = p[0];
      f.position.y = p[1];
      f.position.z = p[2];
      f.distance = o.at("distance_m").get<double>();
      f.distance_method = o.value("distance_method_id", uint8_t{0});
      f.matched_features = o.at("matched_features").get<uint32_t>();
      f.training_features = o.at("training_features").get<uint32_t>();
      f.node_id = o.at("node").get<int32_t>();
      f.view_id = o.at("view").get<uint32_t>();
      f.robot_time = o.at("robot_time_s").get<double>();
      r.found.push_back(f);
    }
  } catch (const nlohmann::json::exception& e) {
    throw std::invalid_argument(file.string() + ": not a results file to resume from (" + e.what() +
                                ")");
  }
  return r;
}

std::string write_results_file(const SearchRecord& record, const std::filesystem::path& run_dir) {
  namespace fs = std::filesystem;
  std::error_code ec;
  fs::create_directories(run_dir, ec);
  const fs::path tmp = run_dir / "results.json.tmp";
  if (auto error = write_durably(tmp, results_json(record).dump(2) + "\n"); !error.empty()) {
    fs::remove(tmp, ec);
    return error;
  }
  fs::rename(tmp, run_dir / "results.json", ec);
  if (ec) {
    fs::remove(tmp, ec);
    return "cannot rename " + tmp.string() + ": " + ec.message();
  }
  // The rename is durable once the folder's entry is.
  if (const int dir = ::open(run_dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC); dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  return "";
}

void write_map_png(const SearchRecord& r, const std::filesystem::path& run_dir) {
  if (!r.map) return;
  const auto& info = r.map->info;
  const double px_per_m = 80.0;
  const double res = info.resolution;
  const int w = static_cast<int>(info.width * res * px_per_m) + 1;
  const int h = static_cast<int>(info.height * res * px_per_m) + 1;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const double ox = info.origin.position.x, oy = info.origin.position.y;
  auto to_px = [&](double x, double y) {
    return cv::Point(static_cast<int>((x - ox) * px_per_m),
                     h - 1 - static_cast<int>((y - oy) * px_per_m));
  };
  for (uint32_t row = 0; row < info.height; ++row) {
    for (uint32_t c = 0; c < info.width; ++c) {
      const int8_t v = r.map->data[row * info.width + c];
      if (v == 0) continue;
      const cv::Scalar colour = v > 50 ? cv::Scalar(40, 40, 40) : cv::Scalar(215, 215, 215);
      cv::rectangle(img, to_px(ox + c * res, oy + (row + 1) * res),
                    to_px(ox + (c + 1) * res, oy + row * res), colour, cv::FILLED);
    }
  }
  std::map<int, cv::Point> nodes;
  if (r.graph) {
    for (const auto& n : r.graph->nodes) nodes[n.id] = to_px(n.x, n.y);
    for (const auto& e : r.graph->edges) {
      if (nodes.count(e.source) && nodes.count(e.target)) {
        cv::line(img, nodes[e.source], nodes[e.target], cv::Scalar(200, 170, 120), 1, cv::LINE_AA);
      }
    }
  }
  if (r.plan) {
    const double half = r.plan->horizontal_fov / 2;
    for (const auto& v : r.plan->views) {
      if (!nodes.count(v.node_id) || v.status == lookout_msgs::msg::PlannedView::DROPPED) continue;
      const cv::Point c = nodes[v.node_id];
      const bool done = r.done_views.count(v.view_id) > 0;
      std::vector<cv::Point> wedge = {c};
      for (double a : {v.pan - half, v.pan + half}) {
        wedge.emplace_back(c.x + static_cast<int>(std::cos(a) * px_per_m * 0.8),
                           c.y - static_cast<int>(std::sin(a) * px_per_m * 0.8));
      }
      cv::polylines(img, wedge, true, done ? cv::Scalar(60, 160, 60) : cv::Scalar(160, 160, 160), 1,
                    cv::LINE_AA);
    }
  }
  // The path driven: between two nodes the base stopped at, the graph's shortest path, which is
  // the way the base drives.
  if (r.graph) {
    try {
      const planning::NavigationGraph g = to_planning_graph(*r.graph);
      planning::validate(g, {});
      const planning::GraphIndex index(g);
      for (std::size_t i = 1; i < r.path_nodes.size(); ++i) {
        const int a = r.path_nodes[i - 1], b = r.path_nodes[i];
        if (!index.contains(a) || !index.contains(b)) continue;
        std::vector<cv::Point> route;
        for (std::size_t n : index.shortest_path(index.index_of(a), index.index_of(b)))
          route.push_back(nodes[index.node(n).id]);
        cv::polylines(img, route, false, cv::Scalar(220, 120, 0), 2, cv::LINE_AA);
      }
    } catch (const std::invalid_argument&) {
      // A graph the planner would refuse too: map.png goes without the path.
    }
  }
  for (const auto& [id, p] : nodes) {
    cv::circle(img, p, 4, cv::Scalar(200, 100, 0), cv::FILLED, cv::LINE_AA);
    cv::putText(img, std::to_string(id), p + cv::Point(5, -5), cv::FONT_HERSHEY_SIMPLEX, 0.35,
                cv::Scalar(120, 60, 0), 1, cv::LINE_AA);
  }
  for (const auto& [name, t] : truth_positions(r.ground_truth)) {
    cv::circle(img, to_px(t[0], t[1]), 6, cv::Scalar(0, 160, 0), 2, cv::LINE_AA);
    cv::putText(img, name, to_px(t[0], t[1]) + cv::Point(8, 12), cv::FONT_HERSHEY_SIMPLEX, 0.4,
                cv::Scalar(0, 120, 0), 1, cv::LINE_AA);
  }
  for (const auto& f : r.found) {
    const cv::Point p = to_px(f.position.x, f.position.y);
    cv::drawMarker(img, p, cv::Scalar(0, 0, 220), cv::MARKER_TILTED_CROSS, 12, 2);
  }
  cv::imwrite((run_dir / "map.png").string(), img);
}

std::string summary(const SearchRecord& r) {
  const auto truth = truth_positions(r.ground_truth);
  std::string table =
      "\n  object      found  estimated (m)          true (m)               error   distance by\n";
  for (const auto& name : r.requested) {
    auto f =
        std::find_if(r.found.begin(), r.found.end(),
                     [&](const lookout_msgs::msg::ObjectFound& x) { return x.object == name; });
    auto t = truth.find(name);
    char line[256];
    if (f == r.found.end()) {
      std::snprintf(line, sizeof line, "  %-11s no\n", name.c_str());
    } else {
      const auto& p = f->position;
      char true_text[64] = "-";
      char error_text[32] = "-";
      if (t != truth.end()) {
        std::snprintf(true_text, sizeof true_text, "(%.2f, %.2f, %.2f)", t->second[0], t->second[1],
                      t->second[2]);
        std::snprintf(error_text, sizeof error_text, "%.2f",
                      std::hypot(p.x - t->second[0], p.y - t->second[1], p.z - t->second[2]));
      }
      std::snprintf(line, sizeof line, "  %-11s yes    (%.2f, %.2f, %.2f)   %-22s %-7s %s\n",
                    name.c_str(), p.x, p.y, p.z, true_text, error_text,
                    idl::distance_method_name(f->distance_method));
    }
    table += line;
  }
  char totals[256];
  std::snprintf(totals, sizeof totals,
                "  %zu of %zu found; %u views, %u images, %u zooms; robot time %.1f s, wall time "
                "%.1f s\n",
                r.found.size(), r.requested.size(), r.views_done, r.images, r.zooms, r.robot_time_s,
                r.wall_time_s);
  // What the search did not cover, so that a user knows where to look again.
  std::string uncovered;
  if (!r.skipped_views.empty()) {
    const std::string views = joined(r.skipped_views, [&](uint32_t id) {
      int node = -1;
      if (r.plan) {
        for (const auto& v : r.plan->views) {
          if (v.view_id == id) node = v.node_id;
        }
      }
      return std::to_string(id) + " (node " + std::to_string(node) + ")";
    });
    uncovered += "  not covered: " + std::to_string(r.skipped_views.size()) +
                 " view(s) skipped: " + views + "\n";
  }
  if (!r.unreachable_nodes.empty()) {
    const auto pairs = [](const lookout_msgs::msg::ObjectPairs& u) {
      return u.object + " " + std::to_string(u.pairs);
    };
    std::string planned, left;
    if (r.plan) {
      planned = joined(r.plan->pairs_at_unreachable_nodes, pairs);
      std::vector<lookout_msgs::msg::ObjectPairs> not_found;
      for (const auto& u : r.plan->uncovered_by_object) {
        if (std::find(r.left.begin(), r.left.end(), u.object) != r.left.end())
          not_found.push_back(u);
      }
      left = joined(not_found, pairs);
    }
    uncovered += "  not covered: node(s) " + joined(r.unreachable_nodes, number) +
                 " not reached; their views were to cover " +
                 (planned.empty() ? "no pairs still sought" : planned + " object-cell pairs") +
                 "; the repaired plan leaves uncovered, of the objects not found: " +
                 (left.empty() ? "none" : left) + "\n";
  }
  if (!r.rooms.empty()) uncovered += "  rooms requested: " + joined(r.rooms, number) + "\n";
  if (r.state == "failed") uncovered += "  failed: " + r.end_reason + "\n";
  return table + totals + uncovered;
}

}  // namespace lookout::search
