#pragma once
// A jump target as a request gives it (dlc_client's flags, a dlc_onboard script, the wire's
// Target): each field optional, a missing one takes the motion's default. The planner resolves it
// into its own full target (dlc/motion.hpp).
#include <optional>

namespace dlc::types {

struct TargetRequest {
  std::optional<double> x, y, z;           // m: landing trunk position from the start
  std::optional<double> roll, pitch, yaw;  // rad: landing attitude
  std::optional<double> apex;              // m: apex height (motions specified by their apex)
};

}  // namespace dlc::types
