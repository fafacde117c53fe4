#include "tools/record/bag_image.hpp"

#include <dds/dds.h>
#include <dds/ddsi/ddsi_serdata.h>

#include <set>
#include <stdexcept>
#include <vector>

#include "components/runtime/context.hpp"
#include "components/runtime/names.hpp"
#include "tools/record/bag_dds.hpp"
#include "tools/record/mcap.hpp"

namespace lookout::bag {

namespace {

using TS = idl::TypeSupport<sensor_msgs::msg::Image>;

}  // namespace

std::string recorded_topic_name(const std::string& name) {
  if (const std::string ros = runtime::ros_topic_name(name); !ros.empty()) return ros;
  return !name.empty() && name[0] == '/' ? name : "/" + name;
}

RecordedImage read_recorded_image(const std::string& file, const std::string& topic,
                                  std::size_t index) {
  mcap::Reader reader(file);
  RecordedImage out;
  out.topic = recorded_topic_name(topic);
  std::set<uint16_t> channels;
  std::set<std::string> recorded;
  for (const auto& [id, channel] : reader.channels()) {
    recorded.insert(channel.topic);
    if (channel.topic != out.topic) continue;
    const auto schema = reader.schemas().find(channel.schema_id);
    const std::string type = schema == reader.schemas().end() ? "" : schema->second.name;
    if (type != TS::kRosName) {
      throw std::runtime_error(file + ": " + out.topic + " holds " +
                               (type.empty() ? std::string("messages without a schema") : type) +
                               ", not " + TS::kRosName);
    }
    if (channel.message_encoding != "cdr") {
      throw std::runtime_error(file + ": " + out.topic + " is encoded as '" +
                               channel.message_encoding + "', not cdr");
    }
    channels.insert(id);
  }
  if (channels.empty()) {
    std::string list;
    for (const auto& t : recorded) list += (list.empty() ? "" : ", ") + t;
    throw std::runtime_error(file + ": no topic " + out.topic +
                             " recorded (topics: " + (list.empty() ? "none" : list) + ")");
  }
  std::vector<uint8_t> cdr;
  bool found = false;
  reader.read_messages([&](const mcap::Message& m) {
    if (!channels.count(m.channel_id)) return true;
    if (out.count++ == index) {
      cdr.assign(m.data, m.data + m.size);
      out.log_time = m.log_time;
      found = true;
    }
    return !found;  // not found: on to the end, where the count says how many there are
  });
  if (!found) {
    std::string cut =
        reader.truncation().empty() ? "" : " (the file is cut short, " + reader.truncation() + ")";
    throw std::runtime_error(file + ": no message " + std::to_string(index) + " on " + out.topic +
                             ": it has " + std::to_string(out.count) + " message" +
                             (out.count == 1 ? "" : "s") + ", indexes from 0" + cut);
  }
  auto context = runtime::Context::create();
  auto image = from_cdr<sensor_msgs::msg::Image>(context->participant(), cdr.data(), cdr.size());
  if (!image) {
    throw std::runtime_error(file + ": message " + std::to_string(index) + " on " + out.topic +
                             " is not a sensor_msgs/msg/Image Cyclone can deserialize (" +
                             std::to_string(cdr.size()) + " bytes)");
  }
  out.image = std::move(*image);
  return out;
}

}  // namespace lookout::bag
