#include "components/runtime/names.hpp"

#include <gtest/gtest.h>

using namespace lookout::runtime;

TEST(Names, ResolvesAbsoluteRelativeAndPrivateNames) {
  EXPECT_EQ(resolve_topic_name("/camera/image_raw", "/robot1", "camera"), "/camera/image_raw");
  EXPECT_EQ(resolve_topic_name("image_raw", "/robot1", "camera"), "/robot1/image_raw");
  EXPECT_EQ(resolve_topic_name("image_raw", "/", "camera"), "/image_raw");
  EXPECT_EQ(resolve_topic_name("~/state", "/robot1", "ptz"), "/robot1/ptz/state");
  EXPECT_EQ(resolve_topic_name("~/state", "/", "ptz"), "/ptz/state");
}

TEST(Names, RejectsMalformedNames) {
  EXPECT_THROW(resolve_topic_name("", "/", "n"), std::invalid_argument);
  EXPECT_THROW(resolve_topic_name("a//b", "/", "n"), std::invalid_argument);
  EXPECT_THROW(resolve_topic_name("a/b/", "/", "n"), std::invalid_argument);
  EXPECT_THROW(resolve_topic_name("9lives", "/", "n"), std::invalid_argument);
  EXPECT_THROW(resolve_topic_name("a-b", "/", "n"), std::invalid_argument);
  EXPECT_THROW(resolve_topic_name("~x", "/", "n"), std::invalid_argument);
  EXPECT_THROW(normalize_namespace("/a//b"), std::invalid_argument);
}

TEST(Names, NormalizesNamespaces) {
  EXPECT_EQ(normalize_namespace(""), "/");
  EXPECT_EQ(normalize_namespace("robot1"), "/robot1");
  EXPECT_EQ(normalize_namespace("/robot1/"), "/robot1");
}

TEST(Names, RemapsByWrittenOrResolvedName) {
  const std::map<std::string, std::string> rules = {{"image", "/camera/image_raw"},
                                                    {"/robot1/scan", "laser"}};
  EXPECT_EQ(remap_topic_name("image", "/robot1", "vision", rules), "/camera/image_raw");
  EXPECT_EQ(remap_topic_name("scan", "/robot1", "vision", rules), "/robot1/laser");
  EXPECT_EQ(remap_topic_name("other", "/robot1", "vision", rules), "/robot1/other");
}

TEST(Names, MangleAsRos2DoesOnTheWire) {
  EXPECT_EQ(dds_topic_name("/camera/image_raw"), "rt/camera/image_raw");
  EXPECT_EQ(ros_topic_name("rt/camera/image_raw"), "/camera/image_raw");
  EXPECT_EQ(ros_topic_name("DCPSParticipant"), "");
}
