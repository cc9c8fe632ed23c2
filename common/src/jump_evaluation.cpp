#include "dlc/jump_evaluation.hpp"

#include <algorithm>
#include <cmath>

namespace dlc {
namespace {
// Group weights: each is 10× the next, and a violated group contributes w·(1 + v/(1+v)) ∈ [w, 2w),
// so the sum of all lower groups (< 2·Σ lower w ≤ 0.23 w) never reaches a higher one.
constexpr std::array<double, kConstraintGroups> kWeights = {1e5, 1e4, 1e3, 1e2, 1e1};
}  // namespace

int Evaluation::violated_group() const {
  if (!transformed) return 1;
  for (int g = 0; g < kConstraintGroups; ++g)
    if (violation[g] > tolerance) return g + 1;
  return 0;
}

double Evaluation::fitness(double energy_ref) const {
  if (!transformed) return 2 * kWeights[0];
  double f = 0;
  for (int g = 0; g < kConstraintGroups; ++g)
    if (violation[g] > tolerance) f += kWeights[g] * (1.0 + violation[g] / (1.0 + violation[g]));
  return f + energy / (energy + energy_ref);
}

Evaluation evaluate_jump(const RobotModel& model, const JumpSetup& setup,
                         const LandingPose& landing, const JumpProfile& profile,
                         const EvaluationOptions& options, double max_touchdown_pitch_rate) {
  Evaluation ev;
  ev.transformed = true;
  const std::array<bool, kLegs> symmetric = setup.mirror_mask();
  const bool mirrored = options.mirror_pairs && symmetric != std::array<bool, kLegs>{1, 1, 1, 1};
  const std::array<bool, kLegs> mask =
      mirrored ? symmetric : std::array<bool, kLegs>{true, true, true, true};
  const double leg_weight = mirrored ? 2.0 : 1.0;
  const JumpKinematics kin(model, setup, profile, landing, mask);
  ConstraintContext ctx{&model, &setup, options.margin};
  auto& v = ev.violation;

  auto visit = [&](const RobotState& s, double weight, bool in_flight) {
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!mask[leg]) continue;
      const LegState& ls = s.legs[leg];
      if (ls.contact) {
        v[0] += kinematic_reach_violation(ls) * weight;
        v[1] += configuration_violation(ctx, ls) * weight;
        v[2] += contact_force_violation(ctx, ls) * weight;
        v[3] += actuator_violation(ctx, ls) * weight;
        ev.energy += leg_weight * leg_power(ls) * weight;
      } else if (!in_flight || s.t < profile.t3 - 0.01) {
        // Near touchdown the legs reach for the ground; their landing is checked separately.
        v[4] += swing_leg_violation(ctx, ls) * weight;
      }
    }
    v[4] += body_clearance_violation(ctx, s) * weight;
  };

  // Stance phases: trapezoid weights on each phase's own grid, boundaries included on both sides.
  const StancePhase* phases[2] = {&profile.phase1, &profile.phase2};
  for (int p = 0; p < 2; ++p) {
    const double T = phases[p]->T;
    const int n = std::max(1, static_cast<int>(std::ceil(T / options.dt - 1e-9)));
    for (int k = 0; k <= n; ++k) {
      const double tau = std::min(T, k * options.dt);
      const double next = std::min(T, (k + 1) * options.dt),
                   prev = std::max(0.0, (k - 1) * options.dt);
      const double w = 0.5 * ((k < n ? next - tau : 0.0) + (k > 0 ? tau - prev : 0.0));
      visit(kin.at(phases[p]->t0 + tau, p), w, false);
    }
  }
  // Flight.
  const double T3 = profile.t3 - profile.t2;
  const int n = std::max(1, static_cast<int>(std::ceil(T3 / options.dt - 1e-9)));
  for (int k = 1; k <= n; ++k) {
    const double tau = std::min(T3, k * options.dt);
    visit(kin.at(profile.t2 + tau, 2), options.dt, true);
  }
  if (!landing.reachable) v[4] += 1.0 + landing.excess;
  // A landing that still pitches fast tips over on the feet that hit first.
  const double touchdown_rate = std::abs(profile.state(profile.t3).omega);
  if (touchdown_rate > max_touchdown_pitch_rate)
    v[4] += (touchdown_rate - max_touchdown_pitch_rate) / max_touchdown_pitch_rate;
  return ev;
}

}  // namespace dlc
