#include "dlc/jump_problem.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dlc {

JumpProblem::JumpProblem(const RobotModel& model, const MotionSpec& motion, const JumpSetup& setup,
                         const CSpaceSet* cspace, JumpProblemOptions options)
    : model_(model), motion_(motion), setup_(setup), cspace_(cspace), options_(options) {
  if (options_.use_cspace && !cspace_)
    throw std::invalid_argument("use_cspace needs C-space tables");
  // The motion's base-plane tables; a turned plane uses them as its search space (the exact
  // joint-range and ground checks along the jump decide feasibility).
  const PlaneKind plane = motion_.plane;
  const double origin[3] = {setup_.start.x, setup_.terrain.ground_start, 0.0};
  const CSpaceBox full =
      cspace_ ? cspace_->get(plane, ContactMode::four_feet).box() : default_cspace_box(plane);
  for (int wp = 0; wp < 3; ++wp) {
    const std::array<Interval, 3> box =
        options_.use_cspace ? cspace_->get(plane, motion_.waypoint_modes[wp]).feasible_bounds()
                            : full.axis;
    for (int a = 0; a < 3; ++a) {
      Interval r = box[a];
      if (options_.use_cspace && motion_.search_window[wp]) {
        r.min = std::max(r.min, (*motion_.search_window[wp])[a].min);
        r.max = std::min(r.max, (*motion_.search_window[wp])[a].max);
        if (r.min > r.max)
          throw std::invalid_argument(motion_.name + ": search window outside the C-space");
      }
      r.min += origin[a];
      r.max += origin[a];
      bounds_.lower.push_back(r.min);
      bounds_.upper.push_back(r.max);
    }
  }
  for (int i = 0; i < (motion_.uses_apex() ? 2 : 3); ++i) {
    bounds_.lower.push_back(motion_.t_space[i].min);
    bounds_.upper.push_back(motion_.t_space[i].max);
  }
}

LandingPose JumpProblem::landing_for(const JumpProfile& profile) const {
  // The flight's horizontal speed is set by s(t2), the target and T3; the ω iteration keeps it.
  return compute_landing_pose(model_, motion_, setup_, profile.takeoff.vx);
}

JumpWaypoints JumpProblem::decode(const optim::Vector& x) const {
  std::array<double, 12> d{};
  for (std::size_t i = 0; i < x.size() && i < 12; ++i) d[i] = x[i];
  if (motion_.uses_apex()) d[11] = 0.0;  // fixed by the apex in the transformation
  return JumpWaypoints::from_array(d);
}

optim::Vector JumpProblem::encode(const JumpWaypoints& w) const {
  const auto a = w.to_array();
  return optim::Vector(a.begin(), a.begin() + static_cast<long>(dimension()));
}

void JumpProblem::repair(optim::Vector& x) const {
  for (std::size_t i = 0; i < x.size(); ++i)
    x[i] = std::clamp(x[i], bounds_.lower[i], bounds_.upper[i]);
  if (!options_.use_cspace) return;
  for (int wp = 0; wp < 3; ++wp) {
    const double ground = setup_.terrain.ground_start;
    double rx = x[3 * wp] - setup_.start.x, rz = x[3 * wp + 1] - ground;
    double th = x[3 * wp + 2];
    cspace_->get(motion_.plane, motion_.waypoint_modes[wp]).project(&rx, &rz, &th);
    x[3 * wp] = rx + setup_.start.x;
    x[3 * wp + 1] = rz + ground;
    x[3 * wp + 2] = th;
  }
}

Evaluation JumpProblem::evaluate(const optim::Vector& x, const EvaluationOptions& options,
                                 JumpProfile* profile_out) const {
  JumpProfile local;
  JumpProfile& profile = profile_out ? *profile_out : local;
  std::string failure = build_jump_profile(model_, motion_, setup_, decode(x), &profile);
  const LandingPose landing = failure.empty() ? landing_for(profile) : LandingPose{};
  if (failure.empty() && options_.flight_leg_momentum) {
    // Integrate the flight at about twice the evaluation step (trapezoid on smooth swings).
    const double T3 = profile.t3 - profile.t2;
    // A motion with a fast leg swing asks for a finer table (MotionSpec::flight_refine).
    const int steps = std::clamp(static_cast<int>(std::ceil(T3 / (2 * options.dt))), 8, 200) *
                      motion_.flight_refine;
    // Screening (coarse grid) converges the take-off rate loosely; the fine check tightly.
    const double tolerance = options.dt > 0.005 ? 1e-2 : 1e-4;
    failure = apply_flight_momentum(model_, motion_, setup_, landing, &profile, steps, tolerance);
  }
  if (!failure.empty()) {
    Evaluation ev;
    ev.transformed = false;
    ev.failure = failure;
    ev.violation[0] = 1.0;  // group 1: no transformation
    return ev;
  }
  return evaluate_jump(model_, setup_, landing, profile, options, motion_.max_touchdown_pitch_rate);
}

double JumpProblem::fitness(const optim::Vector& x) const {
  EvaluationOptions screen;
  screen.dt = options_.screen_dt;
  screen.margin.fraction = options_.screen_margin;
  const Evaluation coarse = evaluate(x, screen);
  if (!coarse.feasible()) return coarse.fitness(motion_.energy_ref);
  EvaluationOptions fine;
  fine.dt = options_.final_dt;
  return evaluate(x, fine).fitness(motion_.energy_ref);
}

}  // namespace dlc
