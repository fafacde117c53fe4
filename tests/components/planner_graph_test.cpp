// The planner component with a graph of its own (issue 24), in-process: from a graph file
// (`graph_file`) or built from its map file (`build_graph_from_map`), without /nav_graph; the
// robot's node is the graph's node nearest the pose on base/state; a bad graph file stops it at
// start naming the file, line and key. And the plan as it changes (issue 25): a done view is a
// change of one id whatever the plan's size, and a reader that joins late, even after more changes
// than the topic keeps, ends with the plan an early one holds.
#include "components/search/planner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "components/runtime/executor.hpp"
#include "components/search/conversions.hpp"
#include "idl/plan_mirror.hpp"
#include "planning/graph_file.hpp"

using namespace lookout::runtime;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

namespace {

// Two 4 x 3 m rooms side by side with a 1 m doorway, as a map_server map (0.05 m cells,
// trinary PGM), and an objects file with one object.
fs::path make_files() {
  const fs::path dir =
      fs::temp_directory_path() / ("planner_graph_test_" + std::to_string(getpid()));
  fs::create_directories(dir);
  const double res = 0.05;
  const int w = 170, h = 70;  // origin (-0.25, -0.25): 8.5 x 3.5 m
  std::ofstream pgm(dir / "map.pgm", std::ios::binary);
  pgm << "P5\n" << w << " " << h << "\n255\n";
  for (int row = 0; row < h; ++row)
    for (int i = 0; i < w; ++i) {
      const int j = h - 1 - row;
      const double x = -0.25 + (i + 0.5) * res, y = -0.25 + (j + 0.5) * res;
      const bool outer = x < 0 || y < 0 || x > 8 || y > 3;
      const bool wall = x > 3.95 && x < 4.05 && (y < 1.0 || y > 2.0);
      pgm.put(static_cast<char>(outer || wall ? 0 : 254));
    }
  pgm.close();
  std::ofstream(dir / "map.yaml") << "image: map.pgm\nresolution: 0.05\norigin: [-0.25, -0.25, "
                                     "0.0]\nnegate: 0\noccupied_thresh: 0.65\nfree_thresh: 0.196\n";
  std::ofstream(dir / "objects.yaml")
      << "photo_dir: /usr/share/doc/opencv-doc/examples/data\nobjects:\n"
         "  - {name: rice, width: 0.19, height: 0.13, depth: 0.07, photos: [box.png]}\n";
  return dir;
}

NodeOptions planner_options(const std::shared_ptr<Context>& c,
                            const std::map<std::string, std::string>& params) {
  NodeOptions o;
  o.context = c;
  o.name = "planner";
  o.class_name = "lookout::search::Planner";
  o.where = {"test.launch.yaml", 7};
  for (const auto& [k, v] : params) o.parameters[k] = ParameterOverride{YAML::Load(v), o.where};
  return o;
}

struct Client {
  explicit Client(const std::shared_ptr<Context>& c) {
    NodeOptions o;
    o.context = c;
    o.name = "client";
    node = std::make_shared<Node>(o);
    plans = node->create_subscription<lookout_msgs::msg::ViewPlan>(
        "/search/plan", QosProfile::latched(), [this](const lookout_msgs::msg::ViewPlan& p) {
          plan_log.push_back(p);
          mirror.on_plan(p);
        });
    changes = node->create_subscription<lookout_msgs::msg::ViewPlanChanges>(
        "/search/plan_changes", QosProfile::latched(64),
        [this](const lookout_msgs::msg::ViewPlanChanges& c) {
          change_log.push_back(c);
          if (mirror.on_changes(c) == lookout::idl::PlanMirror::Result::kGap) {
            lookout_msgs::msg::PlanRequest r;
            r.request_id = c.request_id;
            r.revision = mirror.has_plan() ? mirror.revision() : 0;
            plan_request->publish(r);
          }
        });
    plan_request = node->create_publisher<lookout_msgs::msg::PlanRequest>("/search/plan_request");
    update = node->create_publisher<lookout_msgs::msg::PlanUpdate>("/search/plan_update");
    info =
        node->create_publisher<sensor_msgs::msg::CameraInfo>("/camera/camera_info", "sensor_data");
    frame = node->create_publisher<lookout_msgs::msg::CameraFrameInfo>("/camera/frame_info");
    base = node->create_publisher<lookout_msgs::msg::BaseState>("/base/state");
    request = node->create_publisher<lookout_msgs::msg::SearchRequest>("/planner/request");
    map = node->create_publisher<nav_msgs::msg::OccupancyGrid>("/map", QosProfile::latched());
  }

  // A camera frame, the robot at (x, y) with a node id of another graph, and a request.
  void ask(double x, double y) {
    sensor_msgs::msg::CameraInfo ci;
    ci.header.stamp.sec = 1;
    ci.width = 320;
    ci.height = 240;
    ci.k[0] = 277.0;
    info->publish(ci);
    lookout_msgs::msg::CameraFrameInfo fi;
    fi.header.stamp.sec = 1;
    fi.ptz.zoom = fi.ptz.zoom_min = 1.0;
    fi.ptz.zoom_max = 16.0;
    fi.ptz.pan_min = -3.0;
    fi.ptz.pan_max = 3.0;
    fi.ptz.tilt_min = -0.5;
    fi.ptz.tilt_max = 0.5;
    fi.camera_height = 1.2;
    frame->publish(fi);
    lookout_msgs::msg::BaseState s;
    s.node_id = 9999;
    s.pose.x = x;
    s.pose.y = y;
    base->publish(s);
    lookout_msgs::msg::SearchRequest r;
    r.request_id = 5;
    request->publish(r);
  }

  std::shared_ptr<Node> node;
  std::shared_ptr<Subscription<lookout_msgs::msg::ViewPlan>> plans;
  std::shared_ptr<Subscription<lookout_msgs::msg::ViewPlanChanges>> changes;
  std::shared_ptr<Publisher<lookout_msgs::msg::PlanRequest>> plan_request;
  std::shared_ptr<Publisher<lookout_msgs::msg::PlanUpdate>> update;
  std::shared_ptr<Publisher<sensor_msgs::msg::CameraInfo>> info;
  std::shared_ptr<Publisher<lookout_msgs::msg::CameraFrameInfo>> frame;
  std::shared_ptr<Publisher<lookout_msgs::msg::BaseState>> base;
  std::shared_ptr<Publisher<lookout_msgs::msg::SearchRequest>> request;
  std::shared_ptr<Publisher<nav_msgs::msg::OccupancyGrid>> map;
  std::vector<lookout_msgs::msg::ViewPlan> plan_log;
  std::vector<lookout_msgs::msg::ViewPlanChanges> change_log;
  lookout::idl::PlanMirror mirror;
};

// Plans with `params` and returns the plan (request 5).
lookout_msgs::msg::ViewPlan plan_with(const std::map<std::string, std::string>& params, double x,
                                      double y, const fs::path& map_topic = {}) {
  auto c = Context::create();
  auto planner = std::make_shared<lookout::search::Planner>(planner_options(c, params));
  Client client(c);
  Executor ex(c);
  ex.add_node(planner);
  ex.add_node(client.node);
  if (!map_topic.empty()) client.map->publish(lookout::search::load_map_file(map_topic));
  client.ask(x, y);
  EXPECT_TRUE(ex.spin_until([&] { return !client.plan_log.empty(); }, 30s));
  return client.plan_log.empty() ? lookout_msgs::msg::ViewPlan{} : client.plan_log.back();
}

}  // namespace

TEST(PlannerGraph, BuildsTheGraphFromItsMapFile) {
  const fs::path dir = make_files();
  const auto plan = plan_with({{"objects_file", (dir / "objects.yaml").string()},
                               {"map_file", (dir / "map.yaml").string()},
                               {"build_graph_from_map", "true"}},
                              6.0, 1.5);
  EXPECT_EQ(plan.error, "");
  EXPECT_EQ(plan.request_id, 5u);
  ASSERT_FALSE(plan.views.empty());
  std::set<int> rooms;
  for (const auto& v : plan.views) rooms.insert(v.room_id);
  EXPECT_EQ(rooms.size(), 2u) << "both rooms of the built graph are searched";
  // The robot stands in the right room: the plan starts there, at a node of the built graph.
  const auto built = lookout::planning::graph_from_map(
      lookout::search::to_native_grid(lookout::search::load_map_file(dir / "map.yaml")));
  double x = -1;
  for (const auto& n : built.graph.nodes)
    if (n.id == plan.views.front().node_id) x = n.x;
  EXPECT_GT(x, 4.0) << "the first view is at node " << plan.views.front().node_id;
}

TEST(PlannerGraph, BuildsTheGraphFromTheMapTopic) {
  const fs::path dir = make_files();
  const auto plan = plan_with(
      {{"objects_file", (dir / "objects.yaml").string()}, {"build_graph_from_map", "true"}}, 1.0,
      1.5, dir / "map.yaml");
  EXPECT_EQ(plan.error, "");
  ASSERT_FALSE(plan.views.empty());
  std::set<int> rooms;
  for (const auto& v : plan.views) rooms.insert(v.room_id);
  EXPECT_EQ(rooms.size(), 2u);
}

TEST(PlannerGraph, ReadsAGraphFile) {
  const fs::path dir = make_files();
  lookout::planning::NavigationGraph g;
  g.nodes = {{10, 1.0, 1.5, false},
             {11, 3.0, 1.5, false},
             {12, 4.0, 1.5, true},
             {13, 5.0, 1.5, false},
             {14, 7.0, 1.5, false}};
  g.edges = {{10, 11}, {11, 12}, {12, 13}, {13, 14}};
  lookout::planning::write_graph_file(dir / "graph.yaml", g, "five nodes");
  const auto plan = plan_with({{"objects_file", (dir / "objects.yaml").string()},
                               {"map_file", (dir / "map.yaml").string()},
                               {"graph_file", (dir / "graph.yaml").string()}},
                              1.2, 1.4);
  EXPECT_EQ(plan.error, "");
  ASSERT_FALSE(plan.views.empty());
  EXPECT_EQ(plan.views.front().node_id, 10) << "the robot's nearest node";
  for (const auto& v : plan.views) EXPECT_TRUE(v.node_id >= 10 && v.node_id <= 14) << v.node_id;
}

TEST(PlannerGraph, ABadGraphFileStopsItAtStart) {
  const fs::path dir = make_files();
  std::ofstream(dir / "bad.yaml") << "nodes:\n  - {id: 1, position: [1, 1]}\nedges: [[1, 2]]\n";
  auto c = Context::create();
  try {
    lookout::search::Planner p(
        planner_options(c, {{"objects_file", (dir / "objects.yaml").string()},
                            {"graph_file", (dir / "bad.yaml").string()}}));
    ADD_FAILURE() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("bad.yaml:3: edges[0]: node 2 does not exist"),
              std::string::npos)
        << e.what();
  }
}

namespace {

// The planner of the five-node graph file with `params` added, and a client that asked request 5.
lookout::planning::NavigationGraph five_nodes() {
  lookout::planning::NavigationGraph g;
  g.nodes = {{10, 1.0, 1.5, false},
             {11, 3.0, 1.5, false},
             {12, 4.0, 1.5, true},
             {13, 5.0, 1.5, false},
             {14, 7.0, 1.5, false}};
  g.edges = {{10, 11}, {11, 12}, {12, 13}, {13, 14}};
  return g;
}

struct PlanningRun {
  explicit PlanningRun(std::map<std::string, std::string> params, int changes_kept = 64,
                       const lookout::planning::NavigationGraph& g = five_nodes())
      : dir(make_files()), context(Context::create()), client(context), executor(context) {
    lookout::planning::write_graph_file(dir / "graph.yaml", g, "test graph");
    params["objects_file"] = (dir / "objects.yaml").string();
    params["map_file"] = (dir / "map.yaml").string();
    params["graph_file"] = (dir / "graph.yaml").string();
    NodeOptions o = planner_options(context, params);
    o.qos_overrides["/search/plan_changes"] = QosProfile::latched(changes_kept);
    planner = std::make_shared<lookout::search::Planner>(o);
    executor.add_node(planner);
    executor.add_node(client.node);
    client.ask(1.2, 1.4);
    EXPECT_TRUE(executor.spin_until([&] { return client.mirror.has_plan(); }, 30s));
  }

  // Tells the planner `views` were searched, one update each as the search manager does, each
  // after the change of the one before.
  void search(const std::vector<uint32_t>& views) {
    for (uint32_t id : views) {
      const std::size_t before = client.change_log.size();
      lookout_msgs::msg::PlanUpdate u;
      u.request_id = 5;
      u.done_views = {id};
      u.robot_node = 10;
      client.update->publish(u);
      ASSERT_TRUE(executor.spin_until([&] { return client.change_log.size() == before + 1; }, 30s));
    }
  }

  // Tells the planner `nodes` cannot be reached, the robot at `robot_node`, and waits for the
  // repaired plan.
  void cut(const std::vector<int>& nodes, int robot_node) {
    const std::size_t before = client.plan_log.size();
    lookout_msgs::msg::PlanUpdate u;
    u.request_id = 5;
    u.unreachable_nodes = nodes;
    u.robot_node = robot_node;
    client.update->publish(u);
    ASSERT_TRUE(executor.spin_until([&] { return client.plan_log.size() == before + 1; }, 30s));
  }

  // The ids of the views at `nodes`, pending or not.
  std::vector<uint32_t> views_at(const std::set<int>& nodes) const {
    std::vector<uint32_t> ids;
    for (const auto& v : client.mirror.plan().views)
      if (nodes.count(v.node_id)) ids.push_back(v.view_id);
    return ids;
  }

  std::vector<uint32_t> pending() const {
    std::vector<uint32_t> ids;
    for (const auto& v : client.mirror.plan().views)
      if (v.status == lookout_msgs::msg::PlannedView::PENDING) ids.push_back(v.view_id);
    return ids;
  }

  fs::path dir;
  std::shared_ptr<Context> context;
  Client client;
  Executor executor;
  std::shared_ptr<lookout::search::Planner> planner;
};

void expect_same_plan(const lookout_msgs::msg::ViewPlan& a, const lookout_msgs::msg::ViewPlan& b) {
  EXPECT_EQ(a.revision, b.revision);
  ASSERT_EQ(a.views.size(), b.views.size());
  for (std::size_t i = 0; i < a.views.size(); ++i) {
    EXPECT_EQ(a.views[i].view_id, b.views[i].view_id) << i;
    EXPECT_EQ(a.views[i].status, b.views[i].status) << i;
    EXPECT_EQ(a.views[i].objects, b.views[i].objects) << i;
    EXPECT_EQ(a.views[i].node_id, b.views[i].node_id) << i;
  }
}

}  // namespace

TEST(PlanChanges, ADoneViewIsOneIdWhateverThePlansSize) {
  PlanningRun small({});
  PlanningRun large({{"views_per_pair", "3"}, {"cover_free_cells", "true"}});
  const std::size_t n_small = small.pending().size(), n_large = large.pending().size();
  ASSERT_GE(n_small, 2u);
  ASSERT_GE(n_large, 2 * n_small) << "the second plan is not larger";
  for (PlanningRun* run : {&small, &large}) {
    const std::vector<uint32_t> ids = run->pending();
    run->search(ids);
    ASSERT_EQ(run->client.change_log.size(), ids.size());
    for (std::size_t k = 0; k < ids.size(); ++k) {
      const auto& c = run->client.change_log[k];
      EXPECT_EQ(c.done_views, std::vector<uint32_t>{ids[k]});
      EXPECT_TRUE(c.dropped_views.empty() && c.changed_views.empty() && c.removed_objects.empty());
      EXPECT_EQ(c.revision, c.base_revision + 1);
      EXPECT_EQ(c.base_revision, k);
    }
    // The whole plan went out once, at plan time; the reader's copy has every view done.
    EXPECT_EQ(run->client.plan_log.size(), 1u);
    EXPECT_TRUE(run->pending().empty());
    EXPECT_FALSE(run->client.mirror.missing_revision());
  }
}

TEST(PlanChanges, AFoundObjectDropsOnlyTheViewsThatHeldIt) {
  PlanningRun run({});
  const std::vector<uint32_t> ids = run.pending();
  run.search({ids.front()});
  lookout_msgs::msg::PlanUpdate u;
  u.request_id = 5;
  u.found_objects = {"rice"};
  run.client.update->publish(u);
  ASSERT_TRUE(run.executor.spin_until([&] { return run.client.change_log.size() == 2; }, 30s));
  const auto& c = run.client.change_log.back();
  EXPECT_EQ(c.removed_objects, std::vector<std::string>{"rice"});
  // Every view looked for rice only: the pending ones are dropped, the searched one stays done.
  EXPECT_EQ(c.dropped_views.size() + c.changed_views.size(), ids.size());
  EXPECT_EQ(run.client.mirror.views_not_dropped(), 1u);
  EXPECT_EQ(run.client.mirror.plan().views.at(*run.client.mirror.position(ids.front())).status,
            lookout_msgs::msg::PlannedView::DONE);
}

TEST(PlanChanges, ALateReaderEndsWithTheEarlyReadersPlan) {
  PlanningRun run({{"views_per_pair", "3"}, {"cover_free_cells", "true"}});
  const std::vector<uint32_t> ids = run.pending();
  ASSERT_GT(ids.size(), 2u);
  // Joins after two changes: the latched whole plan and the changes since rebuild it.
  run.search({ids[0], ids[1]});
  Client late(run.context);
  run.executor.add_node(late.node);
  ASSERT_TRUE(run.executor.spin_until(
      [&] { return late.mirror.has_plan() && late.mirror.revision() == 2; }, 30s));
  expect_same_plan(late.mirror.plan(), run.client.mirror.plan());
  EXPECT_EQ(run.client.plan_log.size(), 1u) << "nobody had to ask for the whole plan";
  EXPECT_FALSE(late.mirror.missing_revision());
  // Both follow the rest of the search.
  run.search(std::vector<uint32_t>(ids.begin() + 2, ids.end()));
  ASSERT_TRUE(run.executor.spin_until([&] { return late.mirror.revision() == ids.size(); }, 30s));
  expect_same_plan(late.mirror.plan(), run.client.mirror.plan());
}

TEST(PlanChanges, AReaderThatMissedChangesAsksForTheWholePlan) {
  // The topic keeps the last 2 changes (64 in a launch): a reader that joins after 4 gets the
  // whole plan of revision 0 and changes from revision 2 on, sees the gap and asks.
  PlanningRun run({}, 2);
  const std::vector<uint32_t> ids = run.pending();
  ASSERT_GE(ids.size(), 4u);
  run.search({ids[0], ids[1], ids[2], ids[3]});
  Client late(run.context);
  run.executor.add_node(late.node);
  ASSERT_TRUE(run.executor.spin_until(
      [&] { return late.mirror.has_plan() && late.mirror.revision() == 4; }, 30s));
  EXPECT_EQ(late.plan_log.front().revision, 0u);
  EXPECT_EQ(run.client.plan_log.size(), 2u) << "the whole plan was sent again, once";
  EXPECT_EQ(run.client.plan_log.back().revision, 4u);
  expect_same_plan(late.mirror.plan(), run.client.mirror.plan());
  EXPECT_FALSE(late.mirror.missing_revision());
}

TEST(PlanRepair, PlansOnlyFromTheNodesStillReachable) {
  // The door node 12 cannot be reached from node 10: the other room's nodes 13 and 14 are cut off
  // with it, and the repaired plan has no view there.
  PlanningRun run({});
  std::set<int> before;
  for (const auto& v : run.client.mirror.plan().views) before.insert(v.node_id);
  ASSERT_TRUE(before.count(13) || before.count(14)) << "the first plan searches both rooms";
  lookout_msgs::msg::PlanUpdate u;
  u.request_id = 5;
  u.unreachable_nodes = {12};
  u.robot_node = 10;
  run.client.update->publish(u);
  ASSERT_TRUE(run.executor.spin_until([&] { return run.client.plan_log.size() == 2; }, 30s));
  const auto& repaired = run.client.plan_log.back();
  EXPECT_EQ(repaired.revision, 1u);
  std::size_t pending = 0;
  for (const auto& v : repaired.views) {
    if (v.status != lookout_msgs::msg::PlannedView::PENDING) continue;
    ++pending;
    EXPECT_TRUE(v.node_id == 10 || v.node_id == 11)
        << "view " << v.view_id << " at node " << v.node_id;
  }
  EXPECT_GT(pending, 0u);
}

namespace {

using PV = lookout_msgs::msg::PlannedView;

// The pairs the repaired plan's pending views cover, level and tilt views each counted.
uint32_t pending_pairs(const lookout_msgs::msg::ViewPlan& plan) {
  uint32_t n = 0;
  for (const auto& v : plan.views)
    if (v.status == PV::PENDING) n += v.covered_pairs;
  return n;
}

}  // namespace

TEST(PlanRepair, KeepsWhatWasSearched) {
  // Room 10-11 searched to the end and node 13's views done; then node 14 cannot be reached (15
  // can, round it). The repair plans no view in the finished room and only the pairs no done view
  // covered; the done views keep their ids and stay done.
  lookout::planning::NavigationGraph g = five_nodes();
  g.nodes.push_back({15, 6.0, 2.5, false});
  g.edges.push_back({13, 15});
  g.edges.push_back({15, 14});
  PlanningRun run({}, 64, g);
  const std::vector<uint32_t> done = run.views_at({10, 11, 13});
  ASSERT_FALSE(run.views_at({10, 11}).empty());
  ASSERT_FALSE(run.views_at({13}).empty());
  ASSERT_FALSE(run.views_at({14}).empty()) << "node 14 had views to search";
  run.search(done);
  std::map<uint32_t, int> node_of;
  for (const auto& v : run.client.mirror.plan().views) node_of[v.view_id] = v.node_id;
  run.cut({14}, 13);
  const auto& repaired = run.client.plan_log.back();
  std::size_t kept_done = 0, pending = 0;
  for (const auto& v : repaired.views) {
    if (std::find(done.begin(), done.end(), v.view_id) != done.end()) {
      EXPECT_EQ(v.status, PV::DONE) << "view " << v.view_id;
      EXPECT_EQ(v.node_id, node_of.at(v.view_id));
      ++kept_done;
    }
    if (v.status != PV::PENDING) continue;
    ++pending;
    EXPECT_NE(v.node_id, 14);
    EXPECT_TRUE(v.node_id != 10 && v.node_id != 11)
        << "view " << v.view_id << " at node " << v.node_id << " in the finished room";
  }
  EXPECT_EQ(kept_done, done.size());
  EXPECT_GT(pending, 0u) << "node 14's pairs are planned from 13 or 15";
  // Fewer pairs than the same cut planned before anything was searched.
  PlanningRun fresh({}, 64, g);
  fresh.cut({14}, 13);
  EXPECT_LT(pending_pairs(repaired), pending_pairs(fresh.client.plan_log.back()));
}

TEST(PlanRepair, AFinishedRoomIsSearchedAgainOnlyForWhatOnlyItCanHold) {
  // Room 10-11 searched to the end, then the door 12 cannot be reached: the other room is cut
  // off, its cells fall to room 10-11, and no room still to search can hold the rice. The
  // finished room is planned again, for those cells only: fewer pairs than a repair of the same
  // cut planned before anything was searched.
  PlanningRun fresh({});
  fresh.cut({12}, 10);
  const uint32_t all = pending_pairs(fresh.client.plan_log.back());
  PlanningRun run({});
  run.search(run.views_at({10, 11}));
  run.cut({12}, 10);
  const auto& repaired = run.client.plan_log.back();
  std::size_t again = 0;
  for (const auto& v : repaired.views) {
    if (v.status != PV::PENDING) continue;
    ++again;
    EXPECT_TRUE(v.node_id == 10 || v.node_id == 11) << "view at node " << v.node_id;
    EXPECT_EQ(v.objects, std::vector<std::string>{"rice"});
  }
  EXPECT_GT(again, 0u) << "the finished room is the only one left that can hold the rice";
  EXPECT_GT(pending_pairs(repaired), 0u);
  EXPECT_LT(pending_pairs(repaired), all) << "what was searched is planned again";
}
