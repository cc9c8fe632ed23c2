#pragma once
// A jump request as a user writes it (command-line flags, a sequence file, a network request):
// optional target fields over the motion's defaults, optional terrain. One place decides the
// defaults, so every front end plans the same jump for the same fields.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dlc/jump_profile.hpp"
#include "dlc_types/target_request.hpp"

namespace dlc {

struct RequestFields {
  types::TargetRequest target;              // world target fields, each optional
  std::optional<double> heading;            // jump plane yaw
  double ground_start = 0;                  // world z of the start ground
  std::optional<double> ground_land, edge;  // world z of the landing ground; u of its edge
  std::vector<Obstacle> obstacles;
  bool beyond_range = false;                   // plan targets outside the documented range
  std::optional<std::uint64_t> random_target;  // draw unset fields from the motion's range
};

// Defaults: the motion's default target, on its own terrain (platform motions: their landing
// height above the start ground and their edge) unless a landing height or an edge is given, and
// with its own obstacles (a window motion) unless obstacles are given; the default height is above
// the landing ground; explicit fields override. Nothing is checked (random_target is ignored).
JumpRequest resolve_request(const MotionSpec& motion, const RequestFields& fields);
// resolve_request with random_target applied, then checked against the motion and the robot
// (make_jump_setup). Returns an empty string on success, else what is wrong (field and why).
std::string build_request(const RobotModel& model, const MotionSpec& motion,
                          const RequestFields& fields, JumpRequest* out);

}  // namespace dlc
