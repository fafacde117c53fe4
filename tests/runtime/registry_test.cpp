#include "components/runtime/registry.hpp"

#include <gtest/gtest.h>

using namespace lookout::runtime;

namespace {

class Probe : public Node {
 public:
  explicit Probe(const NodeOptions& o) : Node(o) { gain = declare_parameter<double>("gain", 1.0); }
  double gain;
};

}  // namespace

LOOKOUT_REGISTER_COMPONENT(Probe, "test::Probe", "a component for the registry test")

TEST(Registry, CreatesRegisteredComponentsWithParameters) {
  auto& r = ComponentRegistry::instance();
  ASSERT_TRUE(r.contains("test::Probe"));
  EXPECT_EQ(r.description("test::Probe"), "a component for the registry test");
  NodeOptions o;
  o.context = Context::create();
  o.name = "probe";
  o.parameters = flatten_parameters(YAML::Load("{gain: 2.5}"), "t.yaml");
  auto node = r.create("test::Probe", o);
  EXPECT_EQ(node->name(), "probe");
  EXPECT_DOUBLE_EQ(dynamic_cast<Probe&>(*node).gain, 2.5);
}

TEST(Registry, UnknownClassListsKnownOnes) {
  NodeOptions o;
  o.context = Context::create();
  o.name = "x";
  try {
    ComponentRegistry::instance().create("test::Nope", o);
    FAIL();
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("test::Probe"), std::string::npos);
  }
}

TEST(Registry, UnknownParameterFailsCreation) {
  NodeOptions o;
  o.context = Context::create();
  o.name = "probe";
  o.parameters = flatten_parameters(YAML::Load("{gian: 2.5}"), "t.yaml");
  try {
    ComponentRegistry::instance().create("test::Probe", o);
    FAIL();
  } catch (const ParameterError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("t.yaml:1"), std::string::npos) << m;
    EXPECT_NE(m.find("component 'probe' (test::Probe)"), std::string::npos) << m;
    EXPECT_NE(m.find("'gian'"), std::string::npos) << m;
  }
}

TEST(Registry, NodeNamesAreChecked) {
  NodeOptions o;
  o.context = Context::create();
  o.name = "bad name";
  EXPECT_THROW(ComponentRegistry::instance().create("test::Probe", o), std::invalid_argument);
}
