// Why a search missed an object (tools/eval/search_misses.hpp) on small hand-made worlds: behind a
// wall, right below the camera, turned away, too far; seen from a node but not by any searched
// view; seen by a searched view, which is named. And `lookout eval search` counting the classes.
#include "tools/eval/search_misses.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>

#include "drivers/sim/planning_map.hpp"
#include "tools/eval/search_eval.hpp"

namespace lookout::tools {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = std::numbers::pi;

// A 6 x 4 m room, node 1 at (1.5, 2), `walls` and `objects` added (YAML list items).
std::string room(const std::string& walls, const std::string& objects,
                 const std::string& nodes = "") {
  return "texture_dir: /usr/share/doc/opencv-doc/examples/data\n"
         "walls:\n"
         "  - {id: s, from: [0, 0], to: [6, 0]}\n"
         "  - {id: e, from: [6, 0], to: [6, 4]}\n"
         "  - {id: n, from: [6, 4], to: [0, 4]}\n"
         "  - {id: w, from: [0, 4], to: [0, 0]}\n" +
         walls +
         "nodes:\n"
         "  - {id: 1, position: [1.5, 2]}\n" +
         nodes + "objects:\n" + objects + "start: {node: 1}\n";
}

// A 0.4 x 0.3 m box whose front face (yaw_deg) is centred at (x, y, z).
std::string object(const std::string& name, double x, double y, double z, int yaw_deg) {
  const double depth = 0.1, yaw = yaw_deg * kPi / 180.0;
  std::ostringstream s;
  s << "  - {name: " << name << ", texture: box.png, yaw_deg: " << yaw_deg
    << ", width: 0.4, height: 0.3, depth: " << depth << ", position: ["
    << x - std::cos(yaw) * depth / 2 << ", " << y - std::sin(yaw) * depth / 2 << ", " << z - 0.15
    << "]}\n";
  return s.str();
}

struct Classified {
  sim::World world;
  MissReason reason;
};

Classified classify(const std::string& yaml, const std::vector<SearchedView>& views = {}) {
  Classified c{sim::parse_world(yaml, "/tmp/misses_room.yaml"), {}};
  const auto options = sim::planner_options(c.world, shipped_search_planner_options());
  const sim::SimObject& o = *c.world.find_object("target");
  planning::ObjectModel model;
  model.name = o.name;
  model.width = o.box.width;
  model.height = o.box.height;
  const auto constraints = planning::compute_constraints(model, options);
  const sim::WorldRayCaster caster(c.world, true);
  c.reason = classify_miss(c.world, caster, o, constraints, options, views);
  return c;
}

// 2 m in front of node 1, at the camera's height, facing it: seen from the node.
const std::string kInFront = object("target", 3.5, 2, 1.0, 180);

TEST(SearchMisses, AnObjectBehindAWallIsNotCoverableByOcclusion) {
  const auto c = classify(room("  - {id: inner, from: [2.5, 0], to: [2.5, 4]}\n", kInFront));
  EXPECT_EQ(c.reason.kind, MissClass::kNotCoverable);
  EXPECT_EQ(c.reason.sight, Sight::kOccluded);
  EXPECT_EQ(c.reason.node, 1);
  EXPECT_NEAR(c.reason.distance_m, 2.0, 1e-9);
  // Without the wall the same object is coverable.
  EXPECT_NE(classify(room("", kInFront)).reason.kind, MissClass::kNotCoverable);
}

TEST(SearchMisses, AnotherObjectInBetweenOccludesToo) {
  const auto c = classify(room("", kInFront + object("crate", 2.5, 2, 1.0, 180)));
  EXPECT_EQ(c.reason.kind, MissClass::kNotCoverable);
  EXPECT_EQ(c.reason.sight, Sight::kOccluded);
}

TEST(SearchMisses, AnObjectOnTheFloorRightBelowANodeIsBeyondTheTilt) {
  // 0.5 m ahead on the floor: its face's centre 60 degrees below the camera, the head -30.
  const auto c = classify(room("", object("target", 2.0, 2, 0.15, 180)));
  EXPECT_EQ(c.reason.kind, MissClass::kNotCoverable);
  EXPECT_EQ(c.reason.sight, Sight::kTilt);
  EXPECT_LT(c.reason.elevation, -55 * kPi / 180);
  EXPECT_NE(describe(c.reason, "w.yaml").find("not coverable (tilt: node 1"), std::string::npos)
      << describe(c.reason, "w.yaml");
}

TEST(SearchMisses, AFaceTurnedAwayIsBeyondTheViewingAngle) {
  // Facing -y from (3.5, 2): node 1 sees it 90 degrees off its normal.
  const auto c = classify(room("", object("target", 3.5, 2, 1.0, -90)));
  EXPECT_EQ(c.reason.kind, MissClass::kNotCoverable);
  EXPECT_EQ(c.reason.sight, Sight::kAngle);
  EXPECT_NEAR(c.reason.angle, kPi / 2, 1e-6);
}

TEST(SearchMisses, AnObjectFartherThanItsIntervalIsOutOfRange) {
  const auto c = classify(room("", object("target", 5.8, 2, 1.0, 180)));
  EXPECT_EQ(c.reason.kind, MissClass::kNotCoverable);
  EXPECT_EQ(c.reason.sight, Sight::kRange);
  EXPECT_GT(c.reason.distance_m, c.reason.max_distance_m);
}

TEST(SearchMisses, TheBestNodeGivesTheReason) {
  // Node 2 behind the wall's end sees past it at the right distance but beyond the viewing
  // angle; node 1 is blocked by the wall. The best node is the one that passes more checks.
  const auto c = classify(room("  - {id: inner, from: [2.5, 1], to: [2.5, 4]}\n", kInFront,
                               "  - {id: 2, position: [3.5, 0.4]}\n"));
  EXPECT_EQ(c.reason.kind, MissClass::kNotCoverable);
  EXPECT_EQ(c.reason.sight, Sight::kOccluded);
  EXPECT_EQ(c.reason.node, 1);
}

TEST(SearchMisses, ViewsThatLookTheOtherWayLeaveItNotCoveredByThePlan) {
  const auto c = classify(room("", kInFront), {{1, kPi, 0.0}, {1, kPi / 2, -0.3}});
  EXPECT_EQ(c.reason.kind, MissClass::kNotCovered);
  EXPECT_EQ(c.reason.sight, Sight::kFrustum);
  EXPECT_EQ(c.reason.seeing_nodes, std::vector<int>{1});
  const auto none = classify(room("", kInFront));
  EXPECT_EQ(none.reason.kind, MissClass::kNotCovered);
  EXPECT_EQ(none.reason.view, -1);
}

TEST(SearchMisses, AViewThatSeesItIsNamedCoveredButNotRecognized) {
  // Pan is in the map frame: 0.3 rad off the object still frames it (half the field is 0.41).
  const auto c = classify(room("", kInFront), {{1, kPi, 0.0}, {1, 0.3, 0.0}, {1, 1.2, 0.0}});
  EXPECT_EQ(c.reason.kind, MissClass::kNotRecognized);
  EXPECT_EQ(c.reason.sight, Sight::kSeen);
  EXPECT_EQ(c.reason.view, 1);
  EXPECT_NEAR(c.reason.distance_m, 2.0, 1e-9);
  // 0.3 rad left of the object: it is right of the image's centre, on the camera's horizon.
  const double f = 160 / std::tan(47.5 / 2 * kPi / 180);
  EXPECT_NEAR(c.reason.image_px.x(), 160 + f * std::tan(0.3), 0.5);
  EXPECT_NEAR(c.reason.image_px.y(), 120, 1e-6);
  EXPECT_TRUE(c.reason.whole_face_in_frame);
  const std::string text = describe(c.reason, "w.yaml");
  EXPECT_NE(text.find("covered but not recognized (view 1"), std::string::npos) << text;
  EXPECT_NE(text.find("lookout render --world w.yaml --pose 1.500,2.000,17.2 --pan 0 --tilt 0.0"),
            std::string::npos)
      << text;
}

TEST(SearchMisses, AFaceWhoseCentreIsJustInTheFrameIsPartlyOutOfIt) {
  // 0.4 rad off: the centre inside the half field of view (0.41), the face's far edge (0.1 rad
  // from its centre) out.
  const auto c = classify(room("", kInFront), {{1, 0.4, 0.0}});
  EXPECT_EQ(c.reason.kind, MissClass::kNotRecognized);
  EXPECT_FALSE(c.reason.whole_face_in_frame);
  EXPECT_NE(describe(c.reason, "w.yaml").find("partly out of the frame"), std::string::npos);
  // A view with the whole face in the frame is the one named, even after a partial one.
  const auto whole = classify(room("", kInFront), {{1, 0.4, 0.0}, {1, -0.2, 0.0}});
  EXPECT_EQ(whole.reason.view, 1);
  EXPECT_TRUE(whole.reason.whole_face_in_frame);
}

TEST(SearchMisses, EvalSearchClassifiesTheMissesOfARunFolder) {
  const fs::path dir =
      fs::temp_directory_path() / ("lookout-misses-" + std::to_string(getpid())) / "seed_7";
  fs::create_directories(dir);
  std::ofstream(dir / "world.yaml") << room(
      "  - {id: inner, from: [2.5, 2.6], to: [2.5, 4]}\n",
      kInFront + object("hidden", 3.5, 3.2, 1.0, 180) + object("below", 2.0, 1.5, 0.15, 180));
  const nlohmann::json results{{"state", "done"},
                               {"views_processed", 1},
                               {"images_taken", 3},
                               {"robot_time_s", 10.0},
                               {"objects_requested", {"target", "hidden", "below"}},
                               {"found", nlohmann::json::array()},
                               {"searched_views", {{{"node", 1}, {"pan", 0.0}, {"tilt", 0.0}}}},
                               {"ground_truth",
                                {{{"object", "target"}, {"true_position", {3.5, 2, 1}}},
                                 {{"object", "hidden"}, {"true_position", {3.5, 3.2, 1}}},
                                 {{"object", "below"}, {"true_position", {2, 1.5, 0.15}}}}}};
  std::ofstream(dir / "results.json") << results.dump();
  const RunEvaluation r = evaluate_run(dir);
  const SearchCounts c = r.counts();
  EXPECT_EQ(c.missed, 3);
  EXPECT_EQ(c.not_recognized, 1);  // target
  EXPECT_EQ(c.not_coverable, 2);
  EXPECT_EQ(c.not_coverable_by[static_cast<int>(Sight::kOccluded)], 1);  // hidden
  EXPECT_EQ(c.not_coverable_by[static_cast<int>(Sight::kTilt)], 1);      // below
  std::ostringstream report;
  write_search_report({r}, {}, report);
  EXPECT_NE(report.str().find("seed_7: hidden missed: not coverable (occlusion: node 1"),
            std::string::npos)
      << report.str();
  EXPECT_NE(report.str().find("Misses: 2 not coverable (range 0, tilt 1, viewing angle 0, "
                              "occlusion 1), 0 not covered by the plan, 1 covered but not "
                              "recognized."),
            std::string::npos)
      << report.str();
  const auto j = search_report_json({r});
  EXPECT_EQ(j[0]["misses"]["not_coverable"], 2);
  EXPECT_EQ(j[0]["objects"][0]["miss"]["class"], "not_recognized");
  EXPECT_EQ(j[0]["objects"][0]["miss"]["view"], 0);
  fs::remove_all(dir.parent_path());
}

}  // namespace
}  // namespace lookout::tools
