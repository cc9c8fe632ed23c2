#include "dlc/jump_evaluation.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>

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

double Evaluation::term_violation(std::string_view name) const {
  for (int i = 0; i < term_count; ++i)
    if (name == terms[i].name) return terms[i].value;
  return 0.0;
}

std::string Evaluation::violated_terms() const {
  std::string out;
  for (int g = 1; g <= kConstraintGroups; ++g) {
    if (!(violation[g - 1] > tolerance)) continue;
    // The group's terms over the tolerance; when none is (many small shares), every positive one.
    std::string names;
    for (int pass = 0; pass < 2 && names.empty(); ++pass) {
      const double floor = pass == 0 ? tolerance : 0.0;
      for (int i = 0; i < term_count; ++i) {
        const TermViolation& t = terms[i];
        if (static_cast<int>(t.group) != g || !(t.value > floor)) continue;
        char value[32];
        std::snprintf(value, sizeof value, " %.3g", t.value);
        names += names.empty() ? "" : ", ";
        names += t.name;
        names += value;
      }
    }
    if (names.empty()) continue;  // no terms evaluated (the transformation failed)
    out += out.empty() ? "" : "; ";
    out += to_string(static_cast<ConstraintGroup>(g));
    out += ": ";
    out += names;
  }
  return out;
}

double Evaluation::cost(std::string_view name) const {
  for (int i = 0; i < cost_count; ++i)
    if (name == costs[i].name) return costs[i].value;
  return 0.0;
}

double Evaluation::total_cost() const {
  double c = 0;
  for (int i = 0; i < cost_count; ++i) c += costs[i].value;
  return c;
}

double Evaluation::fitness(double cost_ref) const {
  if (!transformed) return 2 * kWeights[0];
  double f = 0;
  for (int g = 0; g < kConstraintGroups; ++g)
    if (violation[g] > tolerance) f += kWeights[g] * (1.0 + violation[g] / (1.0 + violation[g]));
  const double c = total_cost();
  return f + c / (c + cost_ref);
}

std::array<bool, kLegs> evaluation_mask(const JumpSetup& setup, const EvaluationOptions& options) {
  // Only the sagittal plane's left/right mirror is exact for the whole robot: in the coronal plane
  // the legs' swing pitches the trunk a little, so the hind legs no longer repeat the front ones.
  const std::array<bool, kLegs> sagittal{true, false, true, false};
  const bool mirrored = options.mirror_pairs && setup.mirror_mask() == sagittal;
  return mirrored ? sagittal : std::array<bool, kLegs>{true, true, true, true};
}

Evaluation evaluate_jump(const RobotModel& model, const JumpSetup& setup, const WholeBodyJump& jump,
                         const EvaluationOptions& options) {
  Evaluation ev;
  ev.transformed = true;
  const JumpFormulation& terms =
      options.formulation ? *options.formulation : default_jump_formulation();
  const std::array<bool, kLegs> mask = evaluation_mask(setup, options);
  double legs_counted = 0;
  for (bool m : mask) legs_counted += m ? 1.0 : 0.0;
  const double leg_weight = kLegs / legs_counted;
  const JumpKinematics& kin = *jump.kinematics;
  const JumpProfile& profile = jump.profile;
  ConstraintContext ctx{&model, &setup, options.margin};
  auto& v = ev.violation;
  std::array<double, kMaxConstraintTerms> share{};  // per term, in the formulation's order
  // A term's violation goes into its group's sum and its own, each in the order of the samples.
  auto add = [&](int i, double x) {
    v[static_cast<int>(terms[i].group) - 1] += x;
    share[i] += x;
  };
  const JumpFormulation::CostTerms& costs = terms.costs();
  std::array<double, kMaxCostTerms> cost{};  // per cost term, summed in the order of the samples
  const SiteTerms stance = terms.at(TermSite::stance_leg);
  const SiteTerms swing = terms.at(TermSite::swing_leg);
  const SiteTerms near_touchdown = terms.at(TermSite::swing_leg_near_touchdown);
  const SiteTerms body = terms.at(TermSite::body);
  const SiteTerms stance_costs = costs.at(TermSite::stance_leg);
  const SiteTerms swing_costs = costs.at(TermSite::swing_leg);
  const SiteTerms near_touchdown_costs = costs.at(TermSite::swing_leg_near_touchdown);
  const SiteTerms body_costs = costs.at(TermSite::body);

  auto visit = [&](const RobotState& s, double weight, bool in_flight) {
    // Near touchdown the legs reach for the ground (their landing is checked once, at
    // touchdown), but must still clear the obstacles.
    const bool near = in_flight && !(s.t < profile.t3 - 0.01);
    const SiteTerms& swinging = near ? near_touchdown : swing;
    const SiteTerms& swinging_costs = near ? near_touchdown_costs : swing_costs;
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!mask[leg]) continue;
      const LegState& ls = s.legs[leg];
      // A leg's cost counts for the legs it stands for; its violations once.
      if (ls.contact) {
        for (const std::uint8_t i : stance) add(i, terms[i].leg(ctx, ls) * weight);
        for (const std::uint8_t i : stance_costs)
          cost[i] += leg_weight * costs[i].leg(ctx, ls) * weight;
      } else {
        for (const std::uint8_t i : swinging) add(i, terms[i].leg(ctx, ls) * weight);
        for (const std::uint8_t i : swinging_costs)
          cost[i] += leg_weight * costs[i].leg(ctx, ls) * weight;
      }
    }
    for (const std::uint8_t i : body) add(i, terms[i].body(ctx, s) * weight);
    for (const std::uint8_t i : body_costs) cost[i] += costs[i].body(ctx, s) * weight;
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

  JumpEventContext event{&ctx, &jump, 0.0};
  if (kin.ok()) {
    // The trunk's attitude at touchdown against the target, reported with the evaluation.
    const RobotState& td = kin.touchdown();
    const PlanarState& target = setup.target_plane;
    const Eigen::Matrix3d R_target = setup.plane.rotation(target.theta);
    const Eigen::AngleAxisd error(R_target.transpose() * td.trunk.R);
    const Eigen::Vector3d turn = error.angle() * error.axis();  // trunk frame at the target
    const Eigen::Vector3d a = setup.plane.axis();
    ev.touchdown_attitude_error = (turn - turn.dot(a) * a).norm();
    ev.touchdown_axis_error = turn.dot(a);
    event.touchdown_attitude_error = ev.touchdown_attitude_error;
  }
  // Once per jump: where a stance foot left its reach the jump ends, else at touchdown.
  const TermSite end = kin.ok() ? TermSite::touchdown : TermSite::reach_failure;
  for (const std::uint8_t i : terms.at(end)) add(i, terms[i].event(event));
  for (const std::uint8_t i : costs.at(end)) cost[i] += costs[i].event(event);

  ev.term_count = terms.size();
  for (int i = 0; i < terms.size(); ++i) ev.terms[i] = {terms[i].name, terms[i].group, share[i]};
  ev.cost_count = costs.size();
  for (int i = 0; i < costs.size(); ++i) ev.costs[i] = {costs[i].name, cost[i]};
  return ev;
}

}  // namespace dlc
