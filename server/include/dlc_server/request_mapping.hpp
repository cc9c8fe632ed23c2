#pragma once
// PlanRequest -> the planner's motion and JumpRequest. The one place that knows which request
// fields the planner honours: target, terrain (ground heights, edge, heading, obstacles),
// beyond_range, seed and use_library. The planner plans from a standing start only, so a start
// state is accepted when it is the standing start within the tolerances below and refused
// otherwise. Defaults are dlc_plan's (dlc/request_fields.hpp): a platform motion without
// ground_land and edge gets its own terrain.
#include <string>

#include "dlc.pb.h"
#include "dlc/planner.hpp"

namespace dlc::server {

// How far a request's start state may be from the standing start (CoM at x = y = 0 and the stand
// height above terrain.ground_start, roll = pitch = yaw = 0, the stand joint angles): what a robot
// standing still measures of itself, not a different start.
constexpr double kStartPositionTolerance = 0.02;  // m, x, y and z
constexpr double kStartAngleTolerance = 0.05;     // rad, roll, pitch, yaw and each joint
// Obstacle rectangles a request may carry: every fitness evaluation checks the flight against
// each of them, so their number bounds the work of a solve.
constexpr std::size_t kMaxObstacles = 64;

struct MappedRequest {
  std::string motion;
  dlc::JumpRequest request;
  dlc::JumpSetup setup;  // made and checked from request (what the planner plans with)
  std::uint64_t seed = 1;
  bool use_library = false;
  std::string error;  // non-empty: answer STATUS_BAD_REQUEST with it
};

// Checks everything the planner would refuse (unknown motion, non-finite numbers, ranges, the
// plane, the terrain), so that plan_jump does not throw BadRequest for a mapped request.
MappedRequest map_request(const dlc::v1::PlanRequest& request, const dlc::PlannerContext& ctx);

}  // namespace dlc::server
