// A recorded camera frame read back: the N-th sensor_msgs/Image message on a topic of an MCAP
// file (as `lookout record` writes it, or any ros2-profile file), its CDR deserialized by
// Cyclone's own sertype for the type, so `lookout detect` and `lookout recognize` can study a
// frame of a recorded search offline.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "msg/sensor_msgs.hpp"

namespace lookout::bag {

struct RecordedImage {
  sensor_msgs::msg::Image image;
  std::string topic;      // as recorded: /camera/image_raw
  uint64_t log_time = 0;  // nanoseconds since the Unix epoch
  std::size_t count = 0;  // messages on the topic, as far as they were read
};

// "/camera/image_raw", "camera/image_raw" and "rt/camera/image_raw" all name /camera/image_raw.
std::string recorded_topic_name(const std::string& name);

// The `index`-th (0-based) message on `topic` in log-time order. Throws std::runtime_error
// naming the file: the reader's error for a file that is not MCAP or is malformed, no such topic
// (listing the topics recorded), an index past the end (saying how many there are), a channel
// that is not cdr-encoded sensor_msgs/msg/Image, a message Cyclone cannot deserialize. The
// image's size and encoding are not checked here. Creates a DDS participant (on
// $LOOKOUT_DOMAIN_ID, as the other tools) for the type's sertype; it publishes nothing.
RecordedImage read_recorded_image(const std::string& file, const std::string& topic,
                                  std::size_t index);

}  // namespace lookout::bag
