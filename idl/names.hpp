// Words for the enumerated fields of lookout_msgs, shared by the report (results.json, the
// console table) and the dashboard.
#pragma once

#include <cstdint>

namespace lookout::idl {

// Hypothesis::DISTANCE_*: "none", "vote matrix", "SIFT (rough)", "SIFT"; "unknown" otherwise.
const char* distance_method_name(uint8_t method);
// SearchStatus::state: "idle", "planning", "moving", "looking", "done", "failed", "cancelled";
// "unknown" otherwise.
const char* search_state_name(uint8_t state);

}  // namespace lookout::idl
