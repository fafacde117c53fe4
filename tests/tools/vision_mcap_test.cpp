// lookout detect and lookout recognize on frames of a recording (--mcap --topic --index): an
// MCAP file written here with the project's writer, its Images serialized as the recorder
// serializes them (Cyclone's sertype), holding OpenCV's box_in_scene photograph (bgr8) and box
// (rgb8); and the errors of a bad file, topic, index, type and image.
#include <dds/ddsi/ddsi_serdata.h>
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <chrono>
#include <string>
#include <vector>

#include "components/runtime/context.hpp"
#include "idl/type_registry.hpp"
#include "msg/nav_msgs.hpp"
#include "msg/sensor_msgs.hpp"
#include "tests/integration/child_process.hpp"
#include "tools/record/bag_dds.hpp"
#include "tools/record/mcap.hpp"

namespace {

using namespace lookout;
using namespace std::chrono_literals;

const std::string kData = "/usr/share/doc/opencv-doc/examples/data/";

// The message's CDR as the recorder writes it (encapsulation header included).
template <class T>
std::vector<uint8_t> cdr(dds_entity_t participant, const T& m) {
  using TS = idl::TypeSupport<T>;
  const ddsi_sertype* st = bag::sertype_of(participant, TS::descriptor(), TS::kRosName);
  idl::BorrowArena arena;
  typename TS::CType c{};
  TS::to_c(m, c, arena);
  ddsi_serdata* sd = ddsi_serdata_from_sample(st, SDK_DATA, &c);
  EXPECT_NE(sd, nullptr);
  std::vector<uint8_t> out(sd ? ddsi_serdata_size(sd) : 0);
  if (sd) {
    ddsi_serdata_to_ser(sd, 0, out.size(), out.data());
    ddsi_serdata_unref(sd);
  }
  return out;
}

sensor_msgs::msg::Image image_msg(const cv::Mat& bgr, const std::string& encoding) {
  cv::Mat px = bgr;
  if (encoding == "rgb8") cv::cvtColor(bgr, px, cv::COLOR_BGR2RGB);
  if (encoding == "mono8") cv::cvtColor(bgr, px, cv::COLOR_BGR2GRAY);
  sensor_msgs::msg::Image m;
  m.header.frame_id = "camera";
  m.height = static_cast<uint32_t>(px.rows);
  m.width = static_cast<uint32_t>(px.cols);
  m.encoding = encoding;
  m.step = static_cast<uint32_t>(px.cols * px.channels());
  const cv::Mat c = px.isContinuous() ? px : px.clone();
  m.data.assign(c.data, c.data + c.total() * c.elemSize());
  return m;
}

template <class T>
uint16_t add_channel(mcap::Writer& w, const std::string& topic) {
  const auto* type = idl::find_ros_type(idl::TypeSupport<T>::kRosName);
  EXPECT_NE(type, nullptr);
  const uint16_t schema = w.add_schema(type->ros_name, "ros2msg", type->msg_definition);
  return w.add_channel(schema, topic, "cdr", {{"offered_qos_profiles", "[]\n"}});
}

struct ToolRun {
  int code = -1;
  std::string out, err;
};

ToolRun run(std::vector<std::string> args) {
  lookout::testing::ChildProcess p(std::move(args));
  ToolRun r;
  const auto code = p.wait(120s);
  EXPECT_TRUE(code.has_value()) << "the tool did not end";
  r.code = code.value_or(-1);
  r.out = p.out();
  r.err = p.err();
  return r;
}

class VisionMcap : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new lookout::testing::TempDir("lookout-vision-mcap-test");
    const std::string tools = std::string(LOOKOUT_TOOLS_DIR);
    const ToolRun train =
        run({tools + "/lookout-train", "--name", "carton", "--image", kData + "box.png", "--width",
             "0.19", "--height", "0.13", "--db", (*dir_ / "db").string()});
    ASSERT_EQ(train.code, 0) << train.err;

    auto context = runtime::Context::create();
    const dds_entity_t pp = context->participant();
    const cv::Mat scene = cv::imread(kData + "box_in_scene.png", cv::IMREAD_COLOR);
    const cv::Mat box = cv::imread(kData + "box.png", cv::IMREAD_COLOR);
    ASSERT_FALSE(scene.empty());
    ASSERT_FALSE(box.empty());
    mcap::Writer w((*dir_ / "run.mcap").string());
    const uint16_t camera = add_channel<sensor_msgs::msg::Image>(w, "/camera/image_raw");
    const uint16_t bad = add_channel<sensor_msgs::msg::Image>(w, "/camera/bad");
    const uint16_t map = add_channel<nav_msgs::msg::OccupancyGrid>(w, "/map");
    auto put = [&](uint16_t ch, uint64_t t, const std::vector<uint8_t>& bytes) {
      w.write(ch, t, t, bytes.data(), bytes.size());
    };
    put(map, 1, cdr(pp, nav_msgs::msg::OccupancyGrid{}));
    put(camera, 2, cdr(pp, image_msg(scene, "bgr8")));
    auto short_data = image_msg(box, "mono8");
    short_data.data.resize(short_data.data.size() - 7);
    put(bad, 3, cdr(pp, short_data));
    put(camera, 4, cdr(pp, image_msg(box, "rgb8")));
    w.close();
    lookout::testing::write_file(*dir_ / "not.mcap", "not an MCAP file\n");
  }
  static void TearDownTestSuite() {
    delete dir_;
    dir_ = nullptr;
  }

  static ToolRun tool(const std::string& verb, std::vector<std::string> more) {
    std::vector<std::string> args = {std::string(LOOKOUT_TOOLS_DIR) + "/lookout-" + verb, "--db",
                                     (*dir_ / "db").string()};
    args.insert(args.end(), more.begin(), more.end());
    return run(args);
  }
  static std::string file() { return (*dir_ / "run.mcap").string(); }

  static lookout::testing::TempDir* dir_;
};
lookout::testing::TempDir* VisionMcap::dir_ = nullptr;

TEST_F(VisionMcap, DetectFindsTheCartonInARecordedFrame) {
  const ToolRun r =
      tool("detect", {"--mcap", file(), "--topic", "/camera/image_raw", "--index", "0"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["image"], file() + " /camera/image_raw [0]");
  EXPECT_EQ(j["width_px"], 320);
  EXPECT_EQ(j["height_px"], 240);
  const auto& o = j["objects"][0];
  EXPECT_EQ(o["name"], "carton");
  EXPECT_FALSE(o["hypotheses"].empty());
  EXPECT_NE(o["decision"], "no_hypothesis");
}

TEST_F(VisionMcap, RecognizeTheSecondFrameRgb8WithTheDdsName) {
  // The second message: the carton itself, rgb8, its topic named as DDS names it.
  const ToolRun r =
      tool("recognize", {"--mcap", file(), "--topic", "rt/camera/image_raw", "--index", "1"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["image"], file() + " /camera/image_raw [1]");
  EXPECT_TRUE(j["objects"][0]["found"]) << j.dump();
}

TEST_F(VisionMcap, Errors) {
  ToolRun r = tool("detect", {"--mcap", file(), "--topic", "/camera/missing"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no topic /camera/missing recorded (topics: /camera/bad, "
                       "/camera/image_raw, /map)"),
            std::string::npos)
      << r.err;

  r = tool("detect", {"--mcap", file(), "--topic", "/camera/image_raw", "--index", "2"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("no message 2 on /camera/image_raw: it has 2 messages"), std::string::npos)
      << r.err;

  r = tool("recognize", {"--mcap", file(), "--topic", "/map"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("/map holds nav_msgs/msg/OccupancyGrid, not sensor_msgs/msg/Image"),
            std::string::npos)
      << r.err;

  r = tool("detect", {"--mcap", file(), "--topic", "/camera/bad"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("data has"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("step x height"), std::string::npos) << r.err;

  r = tool("detect", {"--mcap", (*dir_ / "not.mcap").string(), "--topic", "/camera/image_raw"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("not.mcap"), std::string::npos) << r.err;

  // A recorder killed mid-way: the reader reads up to the last whole chunk, here none.
  {
    const std::string whole = lookout::testing::read_file(file());
    lookout::testing::write_file(*dir_ / "cut.mcap", whole.substr(0, whole.size() / 2));
  }
  r = tool("detect", {"--mcap", (*dir_ / "cut.mcap").string(), "--topic", "/camera/image_raw"});
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.err.find("it has 0 messages"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("cut short"), std::string::npos) << r.err;

  // Bad arguments: usage, status 2.
  r = tool("detect", {"--mcap", file()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--mcap needs --topic"), std::string::npos) << r.err;
  r = tool("detect", {"--mcap", file(), "--topic", "/camera/image_raw", "--index", "-1"});
  EXPECT_EQ(r.code, 2);
  r = tool("detect", {"--image", kData + "box.png", "--mcap", file(), "--topic", "/x"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("--image and --mcap exclude each other"), std::string::npos) << r.err;
}

}  // namespace
