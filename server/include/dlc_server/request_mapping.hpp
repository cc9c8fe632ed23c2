#pragma once
// PlanRequest -> the planner's motion and JumpRequest. The one place that knows which request
// fields the planner honours: target, terrain (ground heights, edge, heading, obstacles), seed and
// use_library; start states are not supported yet. Defaults are dlc_plan's
// (dlc/request_fields.hpp): a platform motion without ground_land and edge gets its own terrain.
#include <string>

#include "dlc.pb.h"
#include "dlc/planner.hpp"

namespace dlc::server {

struct MappedRequest {
  std::string motion;
  dlc::JumpRequest request;
  std::uint64_t seed = 1;
  bool use_library = false;
  std::string error;  // non-empty: answer STATUS_BAD_REQUEST with it
};

// Checks everything the planner would refuse (unknown motion, non-finite numbers, ranges, the
// plane, the terrain), so that plan_jump does not throw BadRequest for a mapped request.
MappedRequest map_request(const dlc::v1::PlanRequest& request, const dlc::PlannerContext& ctx);

}  // namespace dlc::server
