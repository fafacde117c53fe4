#include "components/runtime/parameters.hpp"

#include <gtest/gtest.h>

using namespace lookout::runtime;

namespace {

ParameterStore store_from(const std::string& yaml) {
  return ParameterStore("component 'cam' (Camera)", flatten_parameters(YAML::Load(yaml), "x.yaml"),
                        SourceLocation{"x.yaml", 1});
}

std::string error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(Parameters, DefaultsWhenNotGiven) {
  auto s = store_from("{}");
  EXPECT_EQ(s.declare<int>("width", 320), 320);
  EXPECT_DOUBLE_EQ(s.declare<double>("rate", 30.0), 30.0);
  EXPECT_EQ(s.declare<std::string>("frame", "camera"), "camera");
  EXPECT_EQ(s.declare<bool>("on", true), true);
  EXPECT_EQ(s.get<int>("width"), 320);
}

TEST(Parameters, TypedValuesFromYamlIncludingNestedAndLists) {
  auto s = store_from(
      "{width: 640, rate: 15, name: cam, on: false, cam: {fov: 0.8},\n"
      " ids: [1, 2], gains: [0.5, 1], names: [a, b]}");
  EXPECT_EQ(s.declare<int>("width", 320), 640);
  EXPECT_DOUBLE_EQ(s.declare<double>("rate", 30.0), 15.0);  // an integer is a valid number
  EXPECT_EQ(s.declare<std::string>("name", "x"), "cam");
  EXPECT_FALSE(s.declare<bool>("on", true));
  EXPECT_DOUBLE_EQ(s.declare<double>("cam.fov", 1.0), 0.8);
  EXPECT_EQ(s.declare<std::vector<int64_t>>("ids", {}), (std::vector<int64_t>{1, 2}));
  EXPECT_EQ(s.declare<std::vector<double>>("gains", {}), (std::vector<double>{0.5, 1.0}));
  EXPECT_EQ(s.declare<std::vector<std::string>>("names", {}), (std::vector<std::string>{"a", "b"}));
  EXPECT_NO_THROW(s.check_all_used());
}

TEST(Parameters, WrongTypeNamesFileLineComponentAndKey) {
  auto s = store_from("{a: 1,\n rate: fast}");
  const std::string e = error_of([&] { s.declare<double>("rate", 30.0); });
  EXPECT_NE(e.find("x.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("component 'cam'"), std::string::npos) << e;
  EXPECT_NE(e.find("'rate'"), std::string::npos) << e;
  EXPECT_NE(e.find("expected a number"), std::string::npos) << e;
  EXPECT_NE(e.find("fast"), std::string::npos) << e;
}

TEST(Parameters, RejectedByTheComponentNamesTheLineThatGaveTheValue) {
  auto s = store_from("{a: 1,\n world: missing.yaml}");
  s.declare<std::string>("world", "");
  s.declare<std::string>("models", "");
  const std::string given = error_of([&] { s.reject("world", "cannot open it"); });
  EXPECT_EQ(given, "x.yaml:2: component 'cam' (Camera): parameter 'world': cannot open it");
  // Not given: the component's own line.
  const std::string absent = error_of([&] { s.reject("models", "is required"); });
  EXPECT_EQ(absent, "x.yaml:1: component 'cam' (Camera): parameter 'models': is required");
}

TEST(Parameters, OutOfRangeIsAnError) {
  auto s = store_from("{rate: 5000, width: -1}");
  EXPECT_NE(error_of([&] {
              s.declare<double>("rate", 30.0, {"fps", 0.1, 1000.0});
            }).find("in [0.1, 1000]"),
            std::string::npos);
  EXPECT_NE(error_of([&] {
              s.declare<int>("width", 320, {"px", 1, 8192});
            }).find("got -1"),
            std::string::npos);
}

TEST(Parameters, IntegerRejectsFractions) {
  auto s = store_from("{width: 3.5}");
  EXPECT_FALSE(error_of([&] { s.declare<int>("width", 320); }).empty());
}

TEST(Parameters, ChoicesAreEnforced) {
  auto s = store_from("{planner: fancy}");
  const std::string e = error_of([&] {
    s.declare<std::string>("planner", "grid", {"which", {"grid", "octomap"}});
  });
  EXPECT_NE(e.find("one of grid, octomap"), std::string::npos) << e;
}

TEST(Parameters, UnknownKeyNamesLineAndKnownKeys) {
  auto s = store_from("{rate: 10,\n rat: 5}");
  s.declare<double>("rate", 30.0);
  const std::string e = error_of([&] { s.check_all_used(); });
  EXPECT_NE(e.find("x.yaml:2"), std::string::npos) << e;
  EXPECT_NE(e.find("'rat'"), std::string::npos) << e;
  EXPECT_NE(e.find("unknown parameter"), std::string::npos) << e;
  EXPECT_NE(e.find("rate"), std::string::npos) << e;
}

TEST(Parameters, DeclaringTwiceIsAnError) {
  auto s = store_from("{}");
  s.declare<int>("a", 1);
  EXPECT_THROW(s.declare<int>("a", 2), ParameterError);
}

TEST(Parameters, SetAtRunTimeIsChecked) {
  auto s = store_from("{}");
  s.declare<double>("rate", 30.0, {"fps", 1.0, 100.0});
  s.set("rate", YAML::Load("50"), {"cli", 0});
  EXPECT_DOUBLE_EQ(s.get<double>("rate"), 50.0);
  EXPECT_THROW(s.set("rate", YAML::Load("500"), {"cli", 0}), ParameterError);
  EXPECT_THROW(s.set("nope", YAML::Load("1"), {"cli", 0}), ParameterError);
}

TEST(Parameters, CommandLineArguments) {
  auto [k, v] = parse_parameter_argument("rate:=12.5");
  EXPECT_EQ(k, "rate");
  EXPECT_DOUBLE_EQ(v.value.as<double>(), 12.5);
  auto [k2, v2] = parse_parameter_argument("names=[a, b]");
  EXPECT_EQ(k2, "names");
  EXPECT_TRUE(v2.value.IsSequence());
  EXPECT_THROW(parse_parameter_argument("novalue"), ParameterError);
}
