#pragma once
// The prioritised constraint groups (docs/planner.md) and the constraint terms, each a separate
// piece that turns one robot state (or the jump at one event) into a non-negative, dimensionless
// violation, and the energy cost's integrand. The formulation (jump_formulation.hpp) names the
// terms and puts each constraint in its group; the evaluator (jump_evaluation.hpp) samples the
// jump on a time grid and applies them.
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

// Each returns the violation of one leg (or the body) at one sample; 0 when satisfied.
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

// What the terms checked once per jump see: the whole jump, and what the evaluator measured at
// touchdown.
struct JumpEventContext {
  const ConstraintContext* constraint = nullptr;
  const WholeBodyJump* jump = nullptr;
  double touchdown_attitude_error = 0;  // the trunk's turn off the plane axis at touchdown (rad)
};
// Once, when a stance foot left its leg's reach (the trunk cannot follow the plan from there on):
// graded by how far out of reach and how much of the jump was still to come.
double stance_reach_violation(const JumpEventContext& e);
// Once at touchdown: the landing pose must be reachable, the trunk must not still turn faster
// than the motion's limit about the plane axis (JumpSetup::motion; it tips over on the feet that
// hit first), and it must touch down within kMaxOffAxis of the target's attitude (the legs' swing
// carries momentum across the plane axis in a side-flip or a spin).
constexpr double kMaxOffAxis = 0.15;  // rad
double landing_reach_violation(const JumpEventContext& e);
double touchdown_pitch_rate_violation(const JumpEventContext& e);
double touchdown_attitude_violation(const JumpEventContext& e);
// Mechanical power Σ|τ q̇| of a stance leg (W): the energy cost term's integrand (ζ, J).
double leg_power(const ConstraintContext& c, const LegState& leg);

}  // namespace dlc
