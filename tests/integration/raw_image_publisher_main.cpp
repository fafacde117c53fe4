// Test helper: writes sensor_msgs/Image samples with the raw Cyclone DDS C API, as a foreign
// (possibly buggy) publisher would: some malformed, some valid. Used to prove that invalid
// samples are dropped before any callback sees them; or, with `oversized`, a 640x480 rgb8 image
// (921600 bytes of pixels) then a valid 4x3 one, over and over, to prove size limits; or, with
// `best_effort`, valid 4x3 images from a best-effort writer, to prove QoS mismatch warnings.
//   lookout_test_raw_image_publisher TOPIC SECONDS [oversized|best_effort]
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "sensor_msgs.h"

int main(int argc, char** argv) {
  const std::string mode = argc == 4 ? argv[3] : "";
  if ((argc != 3 && argc != 4) || (argc == 4 && mode != "oversized" && mode != "best_effort")) {
    std::fprintf(stderr, "usage: %s TOPIC SECONDS [oversized|best_effort]\n", argv[0]);
    return 2;
  }
  const bool oversized = mode == "oversized";
  const bool best_effort = mode == "best_effort";
  const char* env = std::getenv("LOOKOUT_DOMAIN_ID");
  const dds_domainid_t domain = env ? static_cast<dds_domainid_t>(std::atoi(env)) : 0;
  const dds_entity_t pp = dds_create_participant(domain, nullptr, nullptr);
  const std::string name = std::string("rt") + argv[1];
  const dds_entity_t topic =
      dds_create_topic(pp, &sensor_msgs_msg_dds__Image__desc, name.c_str(), nullptr, nullptr);
  dds_qos_t* q = dds_create_qos();
  dds_qset_reliability(q, best_effort ? DDS_RELIABILITY_BEST_EFFORT : DDS_RELIABILITY_RELIABLE,
                       DDS_SECS(1));
  const dds_entity_t writer = dds_create_writer(pp, topic, q, nullptr);
  dds_delete_qos(q);
  if (writer < 0) return 1;

  std::vector<uint8_t> pixels(640 * 480 * 3, 0);
  auto sample = [&](const char* encoding, uint32_t step, uint32_t bytes, uint32_t width = 4,
                    uint32_t height = 3) {
    sensor_msgs_msg_dds__Image_ m{};
    m.header.frame_id = const_cast<char*>("camera");
    m.height = height;
    m.width = width;
    m.encoding = const_cast<char*>(encoding);
    m.step = step;
    m.data._buffer = pixels.data();
    m.data._length = m.data._maximum = bytes;
    m.data._release = false;
    dds_write(writer, &m);
  };
  const auto until =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(std::atof(argv[2]));
  while (oversized && std::chrono::steady_clock::now() < until) {
    sample("rgb8", 640 * 3, 640 * 480 * 3, 640, 480);
    sample("rgb8", 12, 36);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  while (best_effort && std::chrono::steady_clock::now() < until) {
    sample("rgb8", 12, 36);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  while (mode.empty() && std::chrono::steady_clock::now() < until) {
    sample("rgb8", 12, 20);  // data shorter than step x height
    sample("rgb9", 12, 36);  // unknown encoding
    sample("rgb8", 6, 18);   // step below width x 3
    sample("rgb8", 12, 36);  // valid
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  dds_delete(pp);
  return 0;
}
