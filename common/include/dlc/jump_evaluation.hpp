#pragma once
// Samples a jump on a time grid, applies the formulation's constraint and cost terms
// (jump_formulation.hpp) and combines them into the prioritised fitness (paper eq. 7): a violation
// of a higher group always outweighs any violation below it, and the costs count only below every
// violation.
#include <array>
#include <string>
#include <string_view>

#include "dlc/constraints.hpp"
#include "dlc/jump_formulation.hpp"
#include "dlc/jump_kinematics.hpp"

namespace dlc {

struct EvaluationOptions {
  // Grid step (s). Each phase is sampled at its start, every dt, and its end (both sides of every
  // phase boundary). The robot's control period (2 ms) is the finest that matters.
  double dt = 0.002;
  LimitMargin margin;
  // Evaluate one leg per left/right pair: in the sagittal plane the pair's legs mirror each other.
  bool mirror_pairs = true;
  // The constraint and cost terms to apply; nullptr: default_jump_formulation().
  const JumpFormulation* formulation = nullptr;
};

// One term's share of its group's violation (its own integral; the group sums the terms' samples
// in the order they are visited, so the shares add up to the group to rounding).
struct TermViolation {
  const char* name = "";
  ConstraintGroup group = ConstraintGroup::flight;
  double value = 0;
};

// One cost term's value (its integral over the jump, or its once-per-jump value).
struct TermCost {
  const char* name = "";
  double value = 0;
};

struct Evaluation {
  bool transformed = false;
  std::string failure;                                // why the transformation failed
  std::array<double, kConstraintGroups> violation{};  // index g-1 for group g
  // The trunk's attitude at touchdown against the target: the turn off the plane axis (rad; group
  // 5 allows 0.15) and the error about it (the attitude iteration's tolerance).
  double touchdown_attitude_error = 0, touchdown_axis_error = 0;
  double tolerance = 1e-9;
  // Per term of the formulation, in its order (none when the transformation failed).
  std::array<TermViolation, kMaxConstraintTerms> terms{};
  int term_count = 0;
  // Per cost term of the formulation, in its order (none when the transformation failed).
  std::array<TermCost, kMaxCostTerms> costs{};
  int cost_count = 0;

  int violated_group() const;  // highest-priority violated group (1..5), 0 when feasible
  bool feasible() const { return violated_group() == 0; }
  // Σ_violated w_g (1 + v_g/(1+v_g)) + c/(c + cost_ref), c = total_cost(); the motion's
  // energy_ref is cost_ref (the default cost is the energy).
  double fitness(double cost_ref) const;
  // The named constraint term's violation; 0 when the formulation has no such term.
  double term_violation(std::string_view name) const;
  // The named cost term's value; 0 when the formulation has no such term.
  double cost(std::string_view name) const;
  double total_cost() const;  // the costs' sum, in the formulation's order
  // ζ = ∫ Σ|τ q̇| dt over stance (J): the energy cost term (the plan file's energy).
  double energy() const { return cost(kEnergyCost); }
  // The terms with a positive share in the violated groups, by group from the highest priority:
  // "flight_clearance: swing_leg 0.031, body_clearance 0.002". Empty when feasible or when no
  // term was evaluated (the transformation failed: see failure).
  std::string violated_terms() const;
};

// Feasible plans have fitness < 1; fitness ≥ 10 means some group is violated.
constexpr double kFeasibleFitnessBound = 1.0;

// The legs the evaluation computes: one per mirrored pair when options.mirror_pairs.
std::array<bool, kLegs> evaluation_mask(const JumpSetup& setup, const EvaluationOptions& options);
// Samples a whole-body jump (built on the grid options.dt with evaluation_mask).
Evaluation evaluate_jump(const RobotModel& model, const JumpSetup& setup, const WholeBodyJump& jump,
                         const EvaluationOptions& options);

}  // namespace dlc
