#include "components/runtime/launch.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "components/runtime/parameters.hpp"

using namespace lookout::runtime;

namespace {

std::string error_of(const std::string& text) {
  try {
    parse_launch(text, "/tmp/x.launch.yaml", [](const std::string& c) { return c == "Cam"; });
  } catch (const LaunchError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Launch, ParsesComponentsWithEverything) {
  const auto d = parse_launch(R"(domain_id: 12
executor: {threads: 3}
log_level: warn
components:
  - name: cam
    class: Cam
    namespace: robot1
    process: drivers
    log_level: debug
    parameters: {rate: 5, world: "$(dirname)/w.yaml", nested: {a: 1}}
    remappings: {image_raw: /camera/image_raw}
    qos: {/camera/image_raw: {profile: sensor_data, depth: 1}}
  - name: mon
    class: Cam
)",
                              "/tmp/x.launch.yaml");
  EXPECT_EQ(d.domain_id, 12);
  EXPECT_EQ(d.threads, 3u);
  ASSERT_EQ(d.components.size(), 2u);
  const auto& c = d.components[0];
  EXPECT_EQ(c.name, "cam");
  EXPECT_EQ(c.namespace_, "/robot1");
  EXPECT_EQ(c.process, "drivers");
  EXPECT_EQ(c.log_level, spdlog::level::debug);
  EXPECT_EQ(d.components[1].log_level, spdlog::level::warn);
  EXPECT_EQ(c.parameters.at("world").value.Scalar(), "/tmp/w.yaml");
  EXPECT_EQ(c.parameters.at("world").where.line, 10);
  EXPECT_EQ(c.parameters.at("nested.a").value.as<int>(), 1);
  EXPECT_EQ(c.remappings.at("image_raw"), "/camera/image_raw");
  EXPECT_EQ(c.qos_overrides.at("/camera/image_raw").depth, 1);
  EXPECT_EQ(d.processes(), (std::vector<std::string>{"drivers", ""}));
  EXPECT_EQ(d.components_of("drivers").size(), 1u);
}

TEST(Launch, YamlSyntaxErrorNamesTheLine) {
  const auto e = error_of("components:\n  - name: cam\n    class: [Cam\n");
  EXPECT_NE(e.find("/tmp/x.launch.yaml:"), std::string::npos) << e;
  EXPECT_NE(e.find("YAML error"), std::string::npos) << e;
}

TEST(Launch, UnknownClassNamesLineAndComponent) {
  const auto e = error_of("components:\n  - name: cam\n    class: Nope\n");
  EXPECT_NE(e.find("/tmp/x.launch.yaml:3"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown class 'Nope'"), std::string::npos) << e;
  EXPECT_NE(e.find("'cam'"), std::string::npos) << e;
}

TEST(Launch, UnknownKeysAreErrors) {
  auto e = error_of("components:\n  - name: cam\n    class: Cam\n    params: {a: 1}\n");
  EXPECT_NE(e.find(":4"), std::string::npos) << e;
  EXPECT_NE(e.find("components[0].params: unknown key"), std::string::npos) << e;
  e = error_of("component:\n  - name: cam\n");
  EXPECT_NE(e.find("component: unknown key"), std::string::npos) << e;
}

TEST(Launch, StructuralErrors) {
  EXPECT_NE(error_of("components: []").find("non-empty list"), std::string::npos);
  EXPECT_NE(error_of("components:\n  - class: Cam\n").find("without 'name'"), std::string::npos);
  EXPECT_NE(error_of("components:\n  - name: a\n    class: Cam\n  - name: a\n    class: Cam\n")
                .find("used twice"),
            std::string::npos);
  EXPECT_NE(error_of("domain_id: 999\ncomponents:\n  - {name: a, class: Cam}\n").find("domain_id"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, class: Cam, log_level: loud}\n").find("loud"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, class: Cam, remappings: {x: 'a//b'}}\n")
                .find("remapping"),
            std::string::npos);
  EXPECT_NE(error_of("components:\n  - {name: a, class: Cam, qos: {x: turbo}}\n").find("turbo"),
            std::string::npos);
  EXPECT_NE(
      error_of("executor: {threads: 0}\ncomponents:\n  - {name: a, class: Cam}\n").find("threads"),
      std::string::npos);
}

TEST(Launch, MissingFileIsAnError) {
  EXPECT_THROW(load_launch_file("/nonexistent/x.yaml"), LaunchError);
}

// What a first fuzzing run found (issue 21), each now a plain LaunchError naming the file: an
// alias cycle overflowed the stack, nested aliases blew up time and memory, a key that is a list
// escaped as yaml-cpp's bad conversion, and "$(dirname)" in the folder's own name looped forever.
TEST(Launch, FuzzFindingsAreErrors) {
  auto e = error_of("components:\n  - name: a\n    class: Cam\n    parameters: &p {x: *p}\n");
  EXPECT_NE(e.find("/tmp/x.launch.yaml: line 4: anchors and aliases"), std::string::npos) << e;
  e = error_of(
      "a: &a [1, 1, 1, 1]\nb: &b [*a, *a, *a, *a]\nc: [*b, *b, *b, *b]\n"
      "components:\n  - {name: a, class: Cam}\n");
  EXPECT_NE(e.find("anchors and aliases"), std::string::npos) << e;
  e = error_of("? [k]\n: 1\ncomponents:\n  - {name: a, class: Cam}\n");
  EXPECT_NE(e.find("/tmp/x.launch.yaml"), std::string::npos) << e;

  const auto dir = std::filesystem::temp_directory_path() / "lookout-$(dirname)-launch";
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "x.launch.yaml")
      << "components:\n  - {name: a, class: Cam, parameters: {file: '$(dirname)/w.yaml'}}\n";
  const auto d = load_launch_file((dir / "x.launch.yaml").string(),
                                  [](const std::string& c) { return c == "Cam"; });
  EXPECT_EQ(d.components[0].parameters.at("file").value.Scalar(), dir.string() + "/w.yaml");
  std::filesystem::remove_all(dir);
}

// The second fuzzing run (launch_scripts/fuzz.sh): yaml-cpp 0.7's parser gives ",/o" endless
// empty documents, and the alias check read documents until the end.
TEST(Launch, SecondFuzzFindingsAreErrors) {
  EXPECT_NE(error_of(",/o").find("/tmp/x.launch.yaml"), std::string::npos);
  EXPECT_NO_THROW(parse_parameter_argument("x:=,/o"));  // returns: it used to hang
}

TEST(Launch, CommandLineSetsNameTheirComponent) {
  auto d = parse_launch("components:\n  - {name: cam, class: Cam, parameters: {rate: 5}}\n",
                        "/tmp/x.launch.yaml");
  d.set_parameter("cam.rate:=10");
  EXPECT_EQ(d.components[0].parameters.at("rate").value.as<int>(), 10);
  for (const char* bad : {"nobody.rate:=1", "rate:=1"}) {
    try {
      d.set_parameter(bad);
      ADD_FAILURE() << bad;
    } catch (const LaunchError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("--set ") + bad), std::string::npos);
      EXPECT_NE(std::string(e.what()).find("/tmp/x.launch.yaml"), std::string::npos);
    }
  }
  EXPECT_THROW(d.set_parameter("cam.rate"), ParameterError);
  EXPECT_THROW(d.set_parameter("cam.:=1"), ParameterError);
  // A name with a NUL byte in it (the fuzzer's): refused, and shown escaped.
  try {
    d.set_parameter(std::string("cam.ra\0te:=1", 13));
    ADD_FAILURE() << "a NUL in a name";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("'cam.ra\\x00te' may hold only"), std::string::npos)
        << e.what();
  }
  try {
    parse_launch("components:\n  - {name: cam, class: Cam, parameters: {\"a b\": 5}}\n",
                 "/tmp/x.launch.yaml");
    ADD_FAILURE() << "a space in a name";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("/tmp/x.launch.yaml:"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("'a b' may hold only"), std::string::npos) << e.what();
  }
}

TEST(Parameters, CommandLineAliasesAreRefused) {
  EXPECT_THROW(parse_parameter_argument("x:=&a [*a]"), ParameterError);
}

TEST(Launch, RespawnIsAProcessSetting) {
  const auto d = parse_launch(
      "components:\n  - {name: a, class: Cam, process: p, respawn: true, respawn_delay: 1.5}\n"
      "  - {name: b, class: Cam, process: p, respawn: true, respawn_delay: 1.5}\n"
      "  - {name: c, class: Cam, process: q}\n",
      "/tmp/x.launch.yaml");
  EXPECT_TRUE(d.respawns("p"));
  EXPECT_DOUBLE_EQ(d.respawn_delay("p"), 1.5);
  EXPECT_FALSE(d.respawns("q"));
  auto e = error_of(
      "components:\n  - {name: a, class: Cam, process: p, respawn: true}\n"
      "  - {name: b, class: Cam, process: p}\n");
  EXPECT_NE(e.find(":3: component 'b': process 'p' is respawned as a whole"), std::string::npos)
      << e;
  e = error_of("components:\n  - {name: a, class: Cam, respawn: true}\n");
  EXPECT_NE(e.find("respawn needs a 'process'"), std::string::npos) << e;
  e = error_of("components:\n  - {name: a, class: Cam, process: p, respawn_delay: -1}\n");
  EXPECT_NE(e.find("'respawn_delay' must be 0 to 3600 seconds"), std::string::npos) << e;
  e = error_of("components:\n  - {name: a, class: Cam, process: p, respawn: sometimes}\n");
  EXPECT_NE(e.find("'respawn' must be true or false"), std::string::npos) << e;
}

// Every key once (Cartographer's rule): yaml-cpp keeps a repeated key and reads only the first.
TEST(Launch, KeysGivenTwiceAreErrors) {
  auto e = error_of("components:\n  - name: cam\n    class: Cam\n    name: other\n");
  EXPECT_NE(e.find("/tmp/x.launch.yaml:4: components[0].name: given twice (first on line 2)"),
            std::string::npos)
      << e;
  e = error_of("components:\n  - {name: cam, class: Cam, parameters: {rate: 1, rate: 2}}\n");
  EXPECT_NE(e.find("parameter 'rate' is given twice"), std::string::npos) << e;
  e = error_of("components:\n  - {name: cam, class: Cam, parameters: {a: {b: 1, b: 2}}}\n");
  EXPECT_NE(e.find("parameter 'a.b' is given twice"), std::string::npos) << e;
  e = error_of("executor: {threads: 1, threads: 2}\ncomponents:\n  - {name: cam, class: Cam}\n");
  EXPECT_NE(e.find("executor.threads: given twice"), std::string::npos) << e;
}

// A parameter file shared by launch files: sections by component name, "$(dirname)" its own
// folder, the launch file's own parameters winning; a section for no component is an error.
TEST(Launch, ParameterFilesAreSharedAndOverridden) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("lookout-params-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir / "sub");
  std::ofstream(dir / "sub" / "p.yaml") << "cam:\n  rate: 5\n  file: \"$(dirname)/w.yaml\"\n"
                                        << "  nested: {a: 1}\n";
  std::ofstream(dir / "x.launch.yaml")
      << "parameter_files: [\"$(dirname)/sub/p.yaml\"]\n"
      << "components:\n  - {name: cam, class: Cam, parameters: {rate: 7}}\n"
      << "  - {name: other, class: Cam}\n";
  const auto d = load_launch_file((dir / "x.launch.yaml").string(),
                                  [](const std::string& c) { return c == "Cam"; });
  const auto& p = d.components[0].parameters;
  EXPECT_EQ(p.at("rate").value.as<int>(), 7);
  EXPECT_EQ(p.at("file").value.Scalar(), (dir / "sub").string() + "/w.yaml");
  EXPECT_EQ(p.at("nested.a").value.as<int>(), 1);
  EXPECT_EQ(p.at("nested.a").where.str(), (dir / "sub" / "p.yaml").string() + ":4");
  EXPECT_TRUE(d.components[1].parameters.empty());

  std::ofstream(dir / "sub" / "p.yaml") << "camera:\n  rate: 5\n";
  try {
    load_launch_file((dir / "x.launch.yaml").string());
    ADD_FAILURE() << "a section for no component";
  } catch (const LaunchError& e) {
    EXPECT_NE(std::string(e.what()).find((dir / "sub" / "p.yaml").string() + ":1: camera: no "
                                                                             "component"),
              std::string::npos)
        << e.what();
  }
  std::ofstream(dir / "x.launch.yaml")
      << "parameter_files: [nowhere.yaml]\ncomponents:\n  - {name: cam, class: Cam}\n";
  try {
    load_launch_file((dir / "x.launch.yaml").string());
    ADD_FAILURE() << "a missing parameter file";
  } catch (const LaunchError& e) {
    EXPECT_NE(std::string(e.what()).find("parameter_files[0]: parameter file"), std::string::npos)
        << e.what();
    EXPECT_NE(std::string(e.what()).find("nowhere.yaml' does not exist"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// Several robots from one parameter file: a section by name reaches the component of that name
// in every namespace, one by full name only its own, and wins there.
TEST(Launch, ParameterFilesReachEveryNamespaceAndFullNamesWin) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("lookout-fleet-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::ofstream(dir / "p.yaml") << "/robot2/cam:\n  rate: 9\ncam:\n  rate: 5\n  size: 3\n";
  std::ofstream(dir / "x.launch.yaml")
      << "parameter_files: [p.yaml]\n"
      << "components:\n  - {name: cam, namespace: /robot1, class: Cam}\n"
      << "  - {name: cam, namespace: /robot2, class: Cam}\n";
  const auto d = load_launch_file((dir / "x.launch.yaml").string(),
                                  [](const std::string& c) { return c == "Cam"; });
  ASSERT_EQ(d.components.size(), 2u);
  EXPECT_EQ(d.components[0].parameters.at("rate").value.as<int>(), 5);
  EXPECT_EQ(d.components[0].parameters.at("size").value.as<int>(), 3);
  EXPECT_EQ(d.components[1].parameters.at("rate").value.as<int>(), 9);
  EXPECT_EQ(d.components[1].parameters.at("size").value.as<int>(), 3);

  std::ofstream(dir / "p.yaml") << "/robot3/cam:\n  rate: 9\n";
  try {
    load_launch_file((dir / "x.launch.yaml").string());
    ADD_FAILURE() << "a full name no component has";
  } catch (const LaunchError& e) {
    EXPECT_NE(std::string(e.what()).find("/robot3/cam: no component"), std::string::npos)
        << e.what();
  }
  std::filesystem::remove_all(dir);
}

// The two shipped search launch files are one search: the same components with the same
// parameters (from one parameter file), in one process or two.
TEST(Launch, ShippedSearchLaunchFilesShareTheirParameters) {
  const char* source = std::getenv("LOOKOUT_SOURCE_DIR");  // CTest sets it
  if (source == nullptr) GTEST_SKIP() << "LOOKOUT_SOURCE_DIR is not set (run through ctest)";
  const std::string dir = std::string(source) + "/launch_scripts/";
  const auto one = load_launch_file(dir + "sim_search.launch.yaml");
  const auto two = load_launch_file(dir + "sim_search_split.launch.yaml");
  ASSERT_EQ(one.components.size(), two.components.size());
  for (std::size_t i = 0; i < one.components.size(); ++i) {
    EXPECT_EQ(one.components[i].name, two.components[i].name);
    EXPECT_EQ(one.components[i].class_name, two.components[i].class_name);
    ASSERT_EQ(one.components[i].parameters.size(), two.components[i].parameters.size());
    for (const auto& [k, v] : one.components[i].parameters) {
      EXPECT_EQ(YAML::Dump(v.value), YAML::Dump(two.components[i].parameters.at(k).value)) << k;
    }
  }
  EXPECT_EQ(one.processes().size(), 1u);
  EXPECT_EQ(two.processes().size(), 2u);
  EXPECT_FALSE(one.components[1].parameters.empty());
}

// The robot's launch file searches as the simulated one does: the planner's, vision's and the
// search manager's parameters from search.params.yaml are the same in both (robot.launch.yaml
// sets its own files and drivers, not the search's tuning).
TEST(Launch, RobotLaunchFileSharesTheSearchParameters) {
  const char* source = std::getenv("LOOKOUT_SOURCE_DIR");  // CTest sets it
  if (source == nullptr) GTEST_SKIP() << "LOOKOUT_SOURCE_DIR is not set (run through ctest)";
  const std::string dir = std::string(source) + "/launch_scripts/";
  const auto sim = load_launch_file(dir + "sim_search.launch.yaml");
  const auto robot = load_launch_file(dir + "robot.launch.yaml");
  const YAML::Node shared = YAML::LoadFile(dir + "search.params.yaml");
  auto component = [](const LaunchDescription& d, const std::string& name) {
    for (const auto& c : d.components) {
      if (c.name == name) return &c;
    }
    return static_cast<const ComponentSpec*>(nullptr);
  };
  int compared = 0;
  for (const auto& section : shared) {
    const std::string name = section.first.as<std::string>();
    const ComponentSpec* a = component(sim, name);
    const ComponentSpec* b = component(robot, name);
    ASSERT_TRUE(a && b) << name;
    EXPECT_EQ(a->class_name, b->class_name);
    for (const auto& kv : section.second) {
      const std::string key = kv.first.as<std::string>();
      ASSERT_TRUE(a->parameters.count(key) && b->parameters.count(key)) << name << "." << key;
      EXPECT_EQ(YAML::Dump(a->parameters.at(key).value), YAML::Dump(b->parameters.at(key).value))
          << name << "." << key;
      ++compared;
    }
  }
  EXPECT_GT(compared, 0);
}
