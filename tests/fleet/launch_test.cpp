// launch_scripts/fleet.launch.yaml: four robots, each in its namespace and process, and the
// command line's overrides: `--set sim.world:=...` reaches every robot's simulator,
// `--set /robot2/sim.start_node:=...` only robot2's.
#include <gtest/gtest.h>

#include <string>

#include "components/runtime/launch.hpp"

using namespace lookout::runtime;

namespace {

const std::string kLaunch =
    std::string(LOOKOUT_SOURCE_DIR_PATH) + "/launch_scripts/fleet.launch.yaml";

const ComponentSpec& find(const LaunchDescription& d, const std::string& ns,
                          const std::string& name) {
  for (const auto& c : d.components)
    if (c.namespace_ == ns && c.name == name) return c;
  throw std::runtime_error("no " + ns + "/" + name);
}

std::string value(const ComponentSpec& c, const std::string& key) {
  const auto it = c.parameters.find(key);
  return it == c.parameters.end() ? "" : it->second.value.as<std::string>();
}

}  // namespace

TEST(FleetLaunch, FourRobotsEachInItsNamespaceAndProcess) {
  const LaunchDescription d = load_launch_file(kLaunch);
  EXPECT_EQ(d.processes(), (std::vector<std::string>{"robot1", "robot2", "robot3", "robot4"}));
  for (const std::string r : {"robot1", "robot2", "robot3", "robot4"}) {
    for (const std::string c : {"sim", "planner", "vision", "search", "coordinator"}) {
      const ComponentSpec& s = find(d, "/" + r, c);
      EXPECT_EQ(s.process, r) << c;
    }
    // A fleet robot never stops the container when its room is done.
    EXPECT_EQ(value(find(d, "/" + r, "search"), "shutdown_when_done"), "false");
    EXPECT_EQ(value(find(d, "/" + r, "search"), "auto_start"), "false");
  }
  // They start apart.
  EXPECT_EQ(value(find(d, "/robot1", "sim"), "start_node"), "");
  EXPECT_EQ(value(find(d, "/robot2", "sim"), "start_node"), "6");
}

TEST(FleetLaunch, SetReachesEveryRobotByNameAndOneByFullName) {
  LaunchDescription d = load_launch_file(kLaunch);
  d.set_parameter("sim.world:=/tmp/w.yaml");
  d.set_parameter("/robot3/sim.start_node:=42");
  for (const std::string r : {"robot1", "robot2", "robot3", "robot4"})
    EXPECT_EQ(value(find(d, "/" + r, "sim"), "world"), "/tmp/w.yaml") << r;
  EXPECT_EQ(value(find(d, "/robot3", "sim"), "start_node"), "42");
  EXPECT_EQ(value(find(d, "/robot2", "sim"), "start_node"), "6");
  EXPECT_THROW(d.set_parameter("/robot9/sim.start_node:=1"), LaunchError);
  EXPECT_THROW(d.set_parameter("nobody.rate:=1"), LaunchError);
}
