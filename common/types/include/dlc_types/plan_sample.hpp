#pragma once
// The trajectory sample, in plain numbers (no Eigen, no JSON): the planner's output, the plan
// file's samples (plan_file.hpp) and the samples the robot plays (dlc::robot::JointTrajectory).
// The wire schema's Sample (dlc.proto) is a codec target, converted to and from this type.
#include <array>

#include "dlc_types/legs.hpp"

namespace dlc::types {

// One control period of a plan, world frame (docs/plan-format.md, "Each sample").
struct PlanSample {
  double t = 0;
  // The trunk frame: origin, roll-pitch-yaw (the plane's angle unwrapped), quaternion (w, x, y,
  // z), velocity and angular velocity.
  std::array<double, 3> base_pos{}, base_rpy{};
  std::array<double, 4> base_quat{1, 0, 0, 0};
  std::array<double, 3> base_vel{}, base_omega{};
  // The whole robot: CoM, its velocity, angular momentum about it.
  std::array<double, 3> com_pos{}, com_vel{}, h_ang{};
  std::array<bool, kLegs> contact{};
  std::array<std::array<double, 3>, kLegs> foot_pos{};
  std::array<std::array<double, 3>, kLegs> grf{};  // zero for legs in the air
  // Per leg FR, FL, HR, HL: abad, hip, knee. tau is zero for legs in the air.
  std::array<double, kJoints> q{}, qd{}, tau{};
};

}  // namespace dlc::types
