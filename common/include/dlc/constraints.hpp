#pragma once
// The prioritised constraint groups (docs/planner.md), each a separate named piece that turns one
// robot state into a non-negative, dimensionless violation, plus the energy integrand. The
// evaluator (jump_evaluation.hpp) samples the jump on a time grid and combines them.
#include <array>
#include <string>

#include "dlc/jump_kinematics.hpp"

namespace dlc {

enum class ConstraintGroup : int {
  kinematic_reach = 1,  // the transformation exists and every contact leg reaches its foot (IK)
  configuration = 2,    // joint ranges, hip and knee above the ground during stance (C-space)
  contact_force = 3,    // unilateral contact and friction cone
  actuator = 4,         // joint torque and speed limits
  flight = 5,           // clearance of body and legs, swing within limits, landing reachable
};
constexpr int kConstraintGroups = 5;
const char* to_string(ConstraintGroup g);

// Tightening applied while screening candidates on a coarse grid, so that what passes the coarse
// check passes the exact 2 ms check almost always. 0 = the real limits.
struct LimitMargin {
  double fraction = 0;  // shrinks torque, speed, friction limits and joint ranges by this share
};

struct ConstraintContext {
  const RobotModel* model = nullptr;
  const JumpSetup* setup = nullptr;
  LimitMargin margin;
};

// Each returns the violation of one leg (or the body) at one sample; 0 when satisfied. (Group 1,
// a stance foot out of its leg's reach, ends the trunk's recovery: the evaluator grades it by how
// long before touchdown that happens.)
double configuration_violation(const ConstraintContext& c, const LegState& leg);
double contact_force_violation(const ConstraintContext& c, const LegState& leg);
double actuator_violation(const ConstraintContext& c, const LegState& leg);
// Flight: a leg in the air must keep foot, knee and links clear of the terrain (the ground under
// them, platforms, obstacles) and stay within its joint range and speed limit; the body box must
// clear the terrain at every sample.
double swing_leg_violation(const ConstraintContext& c, const LegState& leg);
// The leg's thigh and shank, as segments grown by the leg radius plus the motion's obstacle
// clearance, against the obstacles (part of swing_leg_violation; alone near touchdown).
double leg_obstacle_violation(const ConstraintContext& c, const LegState& leg);
double body_clearance_violation(const ConstraintContext& c, const RobotState& s);
// Mechanical power Σ|τ q̇| of a leg (W), integrated to the energy ζ.
double leg_power(const LegState& leg);

}  // namespace dlc
