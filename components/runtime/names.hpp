// Topic and node names as in ROS 2: namespaces, relative and private names, remapping, and
// the DDS topic name ROS 2 would use ("/camera/image_raw" travels as "rt/camera/image_raw").
#pragma once

#include <map>
#include <string>

namespace lookout::runtime {

// Throws std::invalid_argument when `ns` is not "/" or an absolute name like "/robot1".
std::string normalize_namespace(const std::string& ns);

// Resolves a topic name as ROS 2 does: "/a" stays, "a" becomes "<ns>/a", "~/a" becomes
// "<ns>/<node>/a". Throws std::invalid_argument naming the topic when it is malformed.
std::string resolve_topic_name(const std::string& name, const std::string& node_namespace,
                               const std::string& node_name);

// Applies remapping rules: keys may be given as written in code ("image") or resolved
// ("/ns/image"); values are resolved in the node's namespace.
std::string remap_topic_name(const std::string& name, const std::string& node_namespace,
                             const std::string& node_name,
                             const std::map<std::string, std::string>& remappings);

// "/camera/image_raw" -> "rt/camera/image_raw", and back (empty string when not a ROS topic).
std::string dds_topic_name(const std::string& resolved_name);
std::string ros_topic_name(const std::string& dds_name);

}  // namespace lookout::runtime
