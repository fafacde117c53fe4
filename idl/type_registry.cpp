#include "idl/type_registry.hpp"

#include <sstream>

#include "idl/validation.hpp"
#include "msg/all_types.hpp"

namespace lookout::idl {

const std::vector<TypeInfo>& all_types() {
  static const std::vector<TypeInfo> types = [] {
    std::vector<TypeInfo> out;
    for_each_message_type([&]<class T>() {
      using TS = TypeSupport<T>;
      TypeInfo info;
      info.type_name = TS::kTypeName;
      info.ros_name = TS::kRosName;
      info.descriptor = TS::descriptor();
      info.msg_definition = Ros2MessageDefinition<T>::kText;
      info.to_text = [](const void* c_sample, std::string* text, std::string* error) {
        T m;
        TS::from_c(*static_cast<const typename TS::CType*>(c_sample), m);
        std::string problem = validate(m);
        if (!problem.empty()) {
          if (error) *error = problem;
          return false;
        }
        std::ostringstream os;
        TS::print(os, m, 0);
        if (text) *text = os.str();
        return true;
      };
      out.push_back(std::move(info));
    });
    return out;
  }();
  return types;
}

const TypeInfo* find_type(const std::string& type_name) {
  for (const auto& t : all_types()) {
    if (t.type_name == type_name) return &t;
  }
  return nullptr;
}

const TypeInfo* find_ros_type(const std::string& ros_name) {
  for (const auto& t : all_types()) {
    if (t.ros_name == ros_name) return &t;
  }
  return nullptr;
}

}  // namespace lookout::idl
