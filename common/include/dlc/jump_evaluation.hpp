#pragma once
// Samples a jump on a time grid and combines the constraint groups into the prioritised fitness
// (paper eq. 7): a violation of a higher group always outweighs any violation below it, and the
// energy counts only below every violation.
#include <array>
#include <string>

#include "dlc/constraints.hpp"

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
  double tolerance = 1e-9;

  int violated_group() const;  // highest-priority violated group (1..5), 0 when feasible
  bool feasible() const { return violated_group() == 0; }
  double fitness(double energy_ref) const;
};

// Feasible plans have fitness < 1; fitness ≥ 10 means some group is violated.
constexpr double kFeasibleFitnessBound = 1.0;

// max_touchdown_pitch_rate: the motion's landing limit on the trunk pitch rate (group 5).
Evaluation evaluate_jump(const RobotModel& model, const JumpSetup& setup,
                         const LandingPose& landing, const JumpProfile& profile,
                         const EvaluationOptions& options, double max_touchdown_pitch_rate = 1e9);

}  // namespace dlc
