#include "dlc/jump_evaluation.hpp"

#include <Eigen/Geometry>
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

std::array<bool, kLegs> evaluation_mask(const JumpSetup& setup, const EvaluationOptions& options) {
  // Only the sagittal plane's left/right mirror is exact for the whole robot: in the coronal plane
  // the legs' swing pitches the trunk a little, so the hind legs no longer repeat the front ones.
  const std::array<bool, kLegs> sagittal{true, false, true, false};
  const bool mirrored = options.mirror_pairs && setup.mirror_mask() == sagittal;
  return mirrored ? sagittal : std::array<bool, kLegs>{true, true, true, true};
}

Evaluation evaluate_jump(const RobotModel& model, const JumpSetup& setup, const WholeBodyJump& jump,
                         const EvaluationOptions& options, double max_touchdown_pitch_rate) {
  Evaluation ev;
  ev.transformed = true;
  const std::array<bool, kLegs> mask = evaluation_mask(setup, options);
  double legs_counted = 0;
  for (bool m : mask) legs_counted += m ? 1.0 : 0.0;
  const double leg_weight = kLegs / legs_counted;
  const JumpKinematics& kin = *jump.kinematics;
  const JumpProfile& profile = jump.profile;
  ConstraintContext ctx{&model, &setup, options.margin};
  auto& v = ev.violation;

  auto visit = [&](const RobotState& s, double weight, bool in_flight) {
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!mask[leg]) continue;
      const LegState& ls = s.legs[leg];
      if (ls.contact) {
        v[1] += configuration_violation(ctx, ls) * weight;
        v[2] += contact_force_violation(ctx, ls) * weight;
        v[3] += actuator_violation(ctx, ls) * weight;
        ev.energy += leg_weight * leg_power(ls) * weight;
      } else if (!in_flight || s.t < profile.t3 - 0.01) {
        v[4] += swing_leg_violation(ctx, ls) * weight;
      } else {
        // Near touchdown the legs reach for the ground (their landing is checked separately),
        // but must still clear the obstacles.
        v[4] += leg_obstacle_violation(ctx, ls) * weight;
      }
    }
    v[4] += body_clearance_violation(ctx, s) * weight;
  };

  // Stance phases: trapezoid weights on each phase's own grid, boundaries included on both sides.
  for (int p = 0; p < 2; ++p) {
    const std::vector<RobotState>& nodes = kin.nodes(p);
    for (std::size_t k = 0; k < nodes.size(); ++k) {
      const double next = k + 1 < nodes.size() ? nodes[k + 1].t - nodes[k].t : 0.0;
      const double prev = k > 0 ? nodes[k].t - nodes[k - 1].t : 0.0;
      visit(nodes[k], 0.5 * (next + prev), false);
    }
  }
  // Flight.
  const std::vector<RobotState>& flight = kin.nodes(2);
  for (std::size_t k = 1; k < flight.size(); ++k)
    visit(flight[k], flight[k].t - flight[k - 1].t, true);
  if (!kin.ok()) {
    // A stance foot left its leg's reach: the trunk cannot follow the plan from there on. Graded
    // by how far out of reach and how much of the jump was still to come.
    v[0] += (1.0 + kin.reach_excess()) * (1.0 + (profile.t3 - kin.failure_time()) / profile.t3);
    return ev;
  }
  if (!jump.landing.reachable) v[4] += 1.0 + jump.landing.excess;
  const RobotState& td = kin.touchdown();
  // A landing that still turns fast tips over on the feet that hit first.
  const double touchdown_rate = std::abs(setup.plane.axis().dot(td.trunk.omega));
  if (touchdown_rate > max_touchdown_pitch_rate)
    v[4] += (touchdown_rate - max_touchdown_pitch_rate) / max_touchdown_pitch_rate;
  // The legs' swing also turns the trunk off the plane axis (a side-flip's or a spin's legs carry
  // momentum across it): the trunk must still touch down within kMaxOffAxis of the target.
  const PlanarState& target = setup.target_plane;
  const Eigen::Matrix3d R_target = setup.plane.rotation(target.theta);
  const Eigen::AngleAxisd error(R_target.transpose() * td.trunk.R);
  const Eigen::Vector3d turn = error.angle() * error.axis();  // trunk frame at the target
  const Eigen::Vector3d a = setup.plane.axis();
  ev.touchdown_attitude_error = (turn - turn.dot(a) * a).norm();
  ev.touchdown_axis_error = turn.dot(a);
  constexpr double kMaxOffAxis = 0.15;  // rad
  if (ev.touchdown_attitude_error > kMaxOffAxis)
    v[4] += (ev.touchdown_attitude_error - kMaxOffAxis) / kMaxOffAxis;
  return ev;
}

}  // namespace dlc
