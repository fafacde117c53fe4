// Images for the page: the occupancy grid as a PNG (free white, occupied black, unknown grey;
// row 0 is the map's origin row, as in the message), and camera frames re-encoded as JPEG on
// the encoder's own thread at a bounded rate, dropping frames that come faster, so the
// dashboard never holds up whoever publishes them.
#pragma once

#include <spdlog/spdlog.h>

#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dashboard/dashboard_state.hpp"
#include "msg/all_types.hpp"

namespace lookout::dashboard {

// Throws std::invalid_argument when the grid's data does not match its size.
std::shared_ptr<const std::string> encode_map_png(const nav_msgs::msg::OccupancyGrid& grid);

// JPEG of a sensor_msgs/Image (bgr8, rgb8, bgra8, rgba8, mono8); throws std::invalid_argument
// naming the problem for any other encoding or a size that does not add up.
std::string encode_jpeg(const sensor_msgs::msg::Image& image, int quality = 80);

class FrameEncoder {
 public:
  using Sink = std::function<void(EncodedFrame)>;
  // rate_hz > 0: at most that many encodes per second.
  FrameEncoder(double rate_hz, Sink sink, std::shared_ptr<spdlog::logger> log);
  ~FrameEncoder();
  FrameEncoder(const FrameEncoder&) = delete;
  FrameEncoder& operator=(const FrameEncoder&) = delete;

  // Never blocks on encoding: replaces the frame waiting to be encoded, if any.
  void submit(std::shared_ptr<const sensor_msgs::msg::Image> image);
  uint64_t submitted() const;
  uint64_t encoded() const;
  uint64_t dropped() const;

 private:
  void run();

  const double rate_hz_;
  Sink sink_;
  std::shared_ptr<spdlog::logger> log_;
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::shared_ptr<const sensor_msgs::msg::Image> pending_;
  bool stop_ = false;
  uint64_t submitted_ = 0, encoded_ = 0, dropped_ = 0, failed_ = 0;
  std::thread thread_;
};

}  // namespace lookout::dashboard
