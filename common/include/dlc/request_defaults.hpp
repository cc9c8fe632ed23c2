#pragma once
// A jump request as a user gives it, every field optional, and the one rule that fills in the
// motion's defaults. dlc_plan's flags and the server's PlanRequest both go through it, so the same
// fields give the same planner request.
#include <optional>
#include <vector>

#include "dlc/jump_profile.hpp"

namespace dlc {

struct RequestFields {
  // Target CoM state at touchdown (world frame; z and apex are world heights).
  std::optional<double> x, y, z, roll, pitch, yaw, apex;
  std::optional<double> heading;      // yaw of the jump plane; absent = the motion's own plane
  double ground_start = 0;            // world z of the start ground
  std::optional<double> ground_land;  // world z of the landing ground; absent = see below
  std::optional<double> edge;         // u where the landing ground begins
  std::vector<Obstacle> obstacles;
  bool enforce_ranges = true;
};

// The planner request of fields for motion:
//  * neither ground_land nor edge given: a platform motion (desk_jump, platform_backflip) brings
//    its own terrain (its default landing height above ground_start, and its edge); any other
//    motion lands on the start ground;
//  * the default target is the motion's, raised onto the landing ground (z and apex);
//  * every target field given overrides it.
// Nothing is checked here: make_jump_setup / plan_jump check ranges, the plane and the terrain
// (e.g. a landing ground at another height without an edge).
JumpRequest resolve_request(const MotionSpec& motion, const RequestFields& fields);

}  // namespace dlc
