// Every message type of the project by its DDS type name, for tools that learn a topic's type
// at run time (`lookout topic echo`): its descriptor, and how to print and validate a sample.
#pragma once

#include <dds/dds.h>

#include <functional>
#include <string>
#include <vector>

namespace lookout::idl {

struct TypeInfo {
  std::string type_name;  // on the wire: "sensor_msgs::msg::dds_::Image_"
  std::string ros_name;   // for people: "sensor_msgs/msg/Image"
  const dds_topic_descriptor_t* descriptor = nullptr;
  // The ROS 2 .msg text with its dependencies, as rosbag2 writes an MCAP schema (ros2msg).
  const char* msg_definition = "";
  // Prints a C sample (as taken from a reader of this type) the way `topic echo` shows it;
  // returns false, with the reason in *error, when the sample fails validation.
  std::function<bool(const void* c_sample, std::string* text, std::string* error)> to_text;
};

// nullptr when the type is not one of the project's.
const TypeInfo* find_type(const std::string& type_name);
// By the ROS name ("sensor_msgs/msg/Image"), as an MCAP schema names the type.
const TypeInfo* find_ros_type(const std::string& ros_name);
const std::vector<TypeInfo>& all_types();

}  // namespace lookout::idl
