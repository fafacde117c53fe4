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

const char* search_state_name(uint8_t state) {
  using S = lookout_msgs::msg::SearchStatus;
  switch (state) {
    case S::IDLE:
      return "idle";
    case S::PLANNING:
      return "planning";
    case S::MOVING:
      return "moving";
    case S::LOOKING:
      return "looking";
    case S::DONE:
      return "done";
    case S::FAILED:
      return "failed";
    case S::CANCELLED:
      return "cancelled";
  }
  return "unknown";
}

}  // namespace lookout::idl
