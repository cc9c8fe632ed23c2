#pragma once
// PlanRequest -> the planner's motion and target. The one place that knows which request fields
// the planner can honour (terrain, heading, obstacles and start states are not supported yet).
#include <optional>
#include <string>

#include "dlc.pb.h"
#include "dlc/motion.hpp"

namespace dlc::server {

struct MappedRequest {
  std::string motion;
  dlc::Target target;
  std::uint64_t seed = 1;
  std::string error;  // non-empty: answer STATUS_BAD_REQUEST with it
};

MappedRequest map_request(const dlc::v1::PlanRequest& request,
                          const dlc::MotionCatalogue& catalogue);

}  // namespace dlc::server
