#include "components/runtime/qos.hpp"

#include <gtest/gtest.h>

#include "components/runtime/launch.hpp"

using namespace lookout::runtime;

TEST(Qos, NamedProfilesHaveRos2Semantics) {
  auto s = QosProfile::by_name("sensor_data");
  EXPECT_EQ(s.reliability, Reliability::kBestEffort);
  EXPECT_EQ(s.durability, Durability::kVolatile);
  EXPECT_EQ(s.depth, 5);
  auto d = QosProfile::by_name("default");
  EXPECT_EQ(d.reliability, Reliability::kReliable);
  EXPECT_EQ(d.depth, 10);
  auto l = QosProfile::by_name("latched");
  EXPECT_EQ(l.reliability, Reliability::kReliable);
  EXPECT_EQ(l.durability, Durability::kTransientLocal);
  EXPECT_THROW(QosProfile::by_name("fast"), std::invalid_argument);
}

TEST(Qos, MapsToCycloneQos) {
  dds_qos_t* q = QosProfile::latched(3).to_dds();
  dds_reliability_kind_t rel;
  dds_duration_t blocking;
  ASSERT_TRUE(dds_qget_reliability(q, &rel, &blocking));
  EXPECT_EQ(rel, DDS_RELIABILITY_RELIABLE);
  dds_durability_kind_t dur;
  ASSERT_TRUE(dds_qget_durability(q, &dur));
  EXPECT_EQ(dur, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_history_kind_t hist;
  int32_t depth;
  ASSERT_TRUE(dds_qget_history(q, &hist, &depth));
  EXPECT_EQ(hist, DDS_HISTORY_KEEP_LAST);
  EXPECT_EQ(depth, 3);
  dds_ignorelocal_kind_t ignore;
  ASSERT_TRUE(dds_qget_ignorelocal(q, &ignore));
  EXPECT_EQ(ignore, DDS_IGNORELOCAL_PROCESS);
  dds_delete_qos(q);

  q = QosProfile::sensor_data().to_dds();
  ASSERT_TRUE(dds_qget_reliability(q, &rel, &blocking));
  EXPECT_EQ(rel, DDS_RELIABILITY_BEST_EFFORT);
  dds_delete_qos(q);
}

TEST(Qos, ParsesOverridesFromYaml) {
  auto q = parse_qos(YAML::Load("{profile: sensor_data, depth: 2}"), "f:1");
  EXPECT_EQ(q.reliability, Reliability::kBestEffort);
  EXPECT_EQ(q.depth, 2);
  q = parse_qos(YAML::Load("{durability: transient_local, history: keep_all}"), "f:1");
  EXPECT_EQ(q.durability, Durability::kTransientLocal);
  EXPECT_EQ(q.history, History::kKeepAll);
  EXPECT_EQ(parse_qos(YAML::Load("latched"), "f:1"), QosProfile::latched());
  EXPECT_THROW(parse_qos(YAML::Load("{reliability: maybe}"), "f:1"), LaunchError);
  EXPECT_THROW(parse_qos(YAML::Load("{depth: 0}"), "f:1"), LaunchError);
  EXPECT_THROW(parse_qos(YAML::Load("{speed: 3}"), "f:1"), LaunchError);
}
