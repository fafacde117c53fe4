// Generated type support: C++ <-> C conversion, printing, and validation of samples.
#include <gtest/gtest.h>

#include <limits>

#include <cmath>
#include <sstream>

#include "idl/type_registry.hpp"
#include "idl/validation.hpp"
#include "msg/all_types.hpp"

using namespace lookout::idl;

template <class T>
T round_trip(const T& m) {
  typename TypeSupport<T>::CType c{};
  BorrowArena arena;
  TypeSupport<T>::to_c(m, c, arena);
  T back;
  TypeSupport<T>::from_c(c, back);
  return back;
}

TEST(TypeSupport, RoundTripsEveryKindOfField) {
  lookout_msgs::msg::NavGraph g;
  g.header.frame_id = "map";
  g.header.stamp.sec = 5;
  g.nodes = {{1, 0.5, 1.5, false, 0}, {2, 3.0, 1.0, true, -1}};
  g.edges = {{1, 2}};
  EXPECT_EQ(round_trip(g), g);

  sensor_msgs::msg::CameraInfo info;
  info.k = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  info.d = {0.1, 0.2};
  info.roi.do_rectify = true;
  EXPECT_EQ(round_trip(info), info);

  lookout_msgs::msg::SearchStatus s;
  s.objects_left = {"book", "cup"};
  s.message = "looking";
  EXPECT_EQ(round_trip(s), s);
}

TEST(TypeSupport, ToCBorrowsLargeBuffersWithoutCopying) {
  sensor_msgs::msg::Image img;
  img.data.assign(1000, 1);
  TypeSupport<sensor_msgs::msg::Image>::CType c{};
  BorrowArena arena;
  TypeSupport<sensor_msgs::msg::Image>::to_c(img, c, arena);
  EXPECT_EQ(c.data._buffer, img.data.data());
  EXPECT_EQ(c.data._length, 1000u);
  EXPECT_FALSE(c.data._release);
}

TEST(TypeSupport, NamesFollowRos2Mangling) {
  EXPECT_STREQ(TypeSupport<sensor_msgs::msg::Image>::kTypeName, "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(TypeSupport<sensor_msgs::msg::Image>::descriptor()->m_typename,
               "sensor_msgs::msg::dds_::Image_");
  EXPECT_STREQ(TypeSupport<lookout_msgs::msg::ObjectFound>::kRosName,
               "lookout_msgs/msg/ObjectFound");
  EXPECT_EQ(lookout_msgs::msg::BaseState::ARRIVED, 2);
  ASSERT_NE(find_type("nav_msgs::msg::dds_::OccupancyGrid_"), nullptr);
  EXPECT_EQ(find_type("nope::Type_"), nullptr);
}

TEST(TypeSupport, PrintSummarisesImagesInsteadOfDumpingThem) {
  sensor_msgs::msg::Image img;
  img.width = 320;
  img.height = 240;
  img.encoding = "rgb8";
  img.data.assign(230400, 3);
  std::ostringstream os;
  TypeSupport<sensor_msgs::msg::Image>::print(os, img, 0);
  const std::string s = os.str();
  EXPECT_NE(s.find("width: 320"), std::string::npos) << s;
  EXPECT_NE(s.find("encoding: 'rgb8'"), std::string::npos) << s;
  EXPECT_NE(s.find("(230400 elements)"), std::string::npos) << s;
  EXPECT_LT(s.size(), 400u);
}

TEST(Validation, ImageDataMustBeStepTimesHeight) {
  sensor_msgs::msg::Image img;
  img.width = 4;
  img.height = 2;
  img.encoding = "rgb8";
  img.step = 12;
  img.data.resize(24);
  EXPECT_EQ(validate(img), "");
  img.data.resize(23);
  EXPECT_NE(validate(img).find("23 bytes"), std::string::npos);
  img.data.resize(24);
  img.encoding = "rgb9";
  EXPECT_NE(validate(img).find("unknown image encoding"), std::string::npos);
  img.encoding = "rgb8";
  img.step = 8;
  EXPECT_NE(validate(img).find("step"), std::string::npos);
}

TEST(Validation, OtherTypes) {
  nav_msgs::msg::OccupancyGrid grid;
  grid.info.width = 3;
  grid.info.height = 2;
  grid.info.resolution = 0.5f;
  grid.data.resize(6);
  EXPECT_EQ(validate(grid), "");
  grid.data.resize(5);
  EXPECT_NE(validate(grid), "");

  lookout_msgs::msg::NavGraph g;
  g.nodes = {{1, 0, 0, false, 0}};
  g.edges = {{1, 7}};
  EXPECT_NE(validate(g).find("does not exist"), std::string::npos);
  g.nodes.push_back({1, 1, 1, false, 0});
  g.edges.clear();
  EXPECT_NE(validate(g).find("used twice"), std::string::npos);

  sensor_msgs::msg::LaserScan scan;
  scan.angle_min = -1.5f;
  scan.angle_max = 1.5f;
  scan.angle_increment = 0.5f;
  scan.ranges.resize(7);
  EXPECT_EQ(validate(scan), "");
  scan.ranges.resize(3);
  EXPECT_NE(validate(scan), "");

  lookout_msgs::msg::PtzCommand cmd;
  cmd.zoom = 1;
  EXPECT_EQ(validate(cmd), "");
  cmd.pan = std::nan("");
  EXPECT_NE(validate(cmd), "");

  lookout_msgs::msg::CameraFrameInfo frame;
  frame.ptz.zoom_min = 1;
  frame.ptz.zoom_max = 13;
  EXPECT_EQ(validate(frame), "");
  frame.ptz.tilt_max = std::numeric_limits<double>::infinity();
  EXPECT_NE(validate(frame).find("ptz: "), std::string::npos);
  frame.ptz.tilt_max = 1;
  frame.ptz.zoom_min = 20;
  EXPECT_NE(validate(frame.ptz).find("minimum exceeds"), std::string::npos);

  octomap_msgs::msg::Octomap map;
  map.id = "OcTree";
  map.resolution = 0.05;
  EXPECT_EQ(validate(map), "");
  map.resolution = -1;
  EXPECT_NE(validate(map), "");
}

TEST(TypeRegistry, PrintsAndValidatesCSamples) {
  const TypeInfo* info = find_type("sensor_msgs::msg::dds_::Image_");
  ASSERT_NE(info, nullptr);
  sensor_msgs::msg::Image img;
  img.width = 1;
  img.height = 1;
  img.encoding = "mono8";
  img.step = 1;
  img.data = {5};
  TypeSupport<sensor_msgs::msg::Image>::CType c{};
  BorrowArena arena;
  TypeSupport<sensor_msgs::msg::Image>::to_c(img, c, arena);
  std::string text, error;
  EXPECT_TRUE(info->to_text(&c, &text, &error));
  EXPECT_NE(text.find("mono8"), std::string::npos);
  c.height = 2;  // now the data is too short
  EXPECT_FALSE(info->to_text(&c, &text, &error));
  EXPECT_NE(error.find("step x height"), std::string::npos);
}
