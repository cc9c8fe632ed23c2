#pragma once
// Samples a jump on a time grid and combines the constraint groups into the prioritised fitness
// (paper eq. 7): a violation of a higher group always outweighs any violation below it, and the
// energy counts only below every violation.
#include <array>
#include <string>

#include "dlc/constraints.hpp"
#include "dlc/jump_kinematics.hpp"

namespace dlc {

struct EvaluationOptions {
  // Grid step (s). Each phase is sampled at its start, every dt, and its end (both sides of every
  // phase boundary). The robot's control period (2 ms) is the finest that matters.
  double dt = 0.002;
  LimitMargin margin;
  // Evaluate one leg per left/right pair: in the sagittal plane the pair's legs mirror each other.
  bool mirror_pairs = true;
};

struct Evaluation {
  bool transformed = false;
  std::string failure;                                // why the transformation failed
  std::array<double, kConstraintGroups> violation{};  // index g-1 for group g
  double energy = 0;                                  // ζ = ∫ Σ|τ q̇| dt over stance (J)
  // The trunk's attitude at touchdown against the target: the turn off the plane axis (rad; group
  // 5 allows 0.15) and the error about it (the attitude iteration's tolerance).
  double touchdown_attitude_error = 0, touchdown_axis_error = 0;
  double tolerance = 1e-9;

  int violated_group() const;  // highest-priority violated group (1..5), 0 when feasible
  bool feasible() const { return violated_group() == 0; }
  double fitness(double energy_ref) const;
};

// Feasible plans have fitness < 1; fitness ≥ 10 means some group is violated.
constexpr double kFeasibleFitnessBound = 1.0;

// The legs the evaluation computes: one per mirrored pair when options.mirror_pairs.
std::array<bool, kLegs> evaluation_mask(const JumpSetup& setup, const EvaluationOptions& options);
// Samples a whole-body jump (built on the grid options.dt with evaluation_mask).
// max_touchdown_pitch_rate: the motion's landing limit on the trunk's rate about the plane axis
// (group 5).
Evaluation evaluate_jump(const RobotModel& model, const JumpSetup& setup, const WholeBodyJump& jump,
                         const EvaluationOptions& options, double max_touchdown_pitch_rate = 1e9);

}  // namespace dlc
