#pragma once
// What the robot side knows of the robot it drives, as the server sends it (every plan's robot
// block; the status answer's before any plan) and as a plan file has it (robot): motor and joint
// limits, leg geometry, mass and the stand pose. JointTrajectory::robot holds the plan's.
#include <array>

#include "dlc_robot/leg_geometry.hpp"
#include "dlc_types/legs.hpp"

namespace dlc::robot {

using types::kJoints;
using types::kLegs;
using Joints = std::array<double, kJoints>;

struct RobotDescription {
  Joints torque_limit{};  // N·m per joint
  double velocity_limit = 0;
  Joints joint_min{}, joint_max{};       // rad per joint
  LegGeometry geometry;                  // invalid without legs (robot.links)
  double mass = 0;                       // kg (0 without legs)
  std::array<double, 3> stand_joints{};  // abad, hip, knee
  bool has_stand_joints = false;
  // Enough to stand up and estimate the state: legs, mass and stand pose.
  bool complete() const { return geometry.valid() && mass > 0 && has_stand_joints; }
};

}  // namespace dlc::robot
