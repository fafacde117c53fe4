#include "idl/names.hpp"

#include "msg/lookout_msgs.hpp"

namespace lookout::idl {

const char* distance_method_name(uint8_t method) {
  using H = lookout_msgs::msg::Hypothesis;
  switch (method) {
    case H::DISTANCE_NONE:
      return "none";
    case H::DISTANCE_VOTE_MATRIX:
      return "vote matrix";
    case H::DISTANCE_SIFT_ROUGH:
      return "SIFT (rough)";
    case H::DISTANCE_SIFT:
      return "SIFT";
  }
  return "unknown";
}

}  // namespace lookout::idl
