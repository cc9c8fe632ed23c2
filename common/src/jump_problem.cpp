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
  // The tables and windows are of the trunk pose relative to the stand; the waypoints are the
  // whole robot's CoM, which sits stand_com_offset from the trunk (at Θ = 0 for the bounds).
  const Eigen::Vector2d offset = com_offset_in_plane(0.0);
  const double origin[3] = {setup_.start.x + offset.x(), setup_.terrain.ground_start + offset.y(),
                            0.0};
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
    // The trunk where the CoM waypoint puts it with the legs in about the stand, projected into
    // the C-space, and the CoM again.
    double th = x[3 * wp + 2];
    const Eigen::Vector2d before = com_offset_in_plane(th);
    double rx = x[3 * wp] - before.x() - setup_.start.x, rz = x[3 * wp + 1] - before.y() - ground;
    cspace_->get(motion_.plane, motion_.waypoint_modes[wp]).project(&rx, &rz, &th);
    const Eigen::Vector2d after = com_offset_in_plane(th);
    x[3 * wp] = rx + setup_.start.x + after.x();
    x[3 * wp + 1] = rz + ground + after.y();
    x[3 * wp + 2] = th;
  }
}

Eigen::Vector2d JumpProblem::com_offset_in_plane(double theta) const {
  const Eigen::Vector3d d = setup_.plane.rotation(theta) * setup_.stand_com_offset;
  return {setup_.plane.u_of(d), d.z()};
}

Evaluation JumpProblem::evaluate(const optim::Vector& x, const EvaluationOptions& options,
                                 WholeBodyJump* jump_out) const {
  WholeBodyJump local;
  WholeBodyJump& jump = jump_out ? *jump_out : local;
  const double tolerance =
      options.dt > 0.005 ? options_.screen_attitude_tolerance : options_.final_attitude_tolerance;
  const std::string failure = build_whole_body_jump(
      model_, motion_, setup_, decode(x), evaluation_mask(setup_, options), options.dt, tolerance,
      &jump, options.dt < options_.screen_dt ? options_.screen_dt : 0.0);
  if (!failure.empty() || !jump.kinematics) {
    Evaluation ev;
    ev.transformed = false;
    ev.failure = failure;
    ev.violation[0] = 1.0;  // group 1: no transformation
    return ev;
  }
  return evaluate_jump(model_, setup_, jump, options);
}

double JumpProblem::fitness(const optim::Vector& x) const {
  return screened_fitness(x, nullptr, nullptr);
}

double JumpProblem::screened_fitness(const optim::Vector& x, Evaluation* fine_evaluation,
                                     WholeBodyJump* fine_jump) const {
  EvaluationOptions screen;
  screen.dt = options_.screen_dt;
  screen.margin.fraction = options_.screen_margin;
  const Evaluation coarse = evaluate(x, screen);
  if (!coarse.feasible()) return coarse.fitness(motion_.energy_ref);
  EvaluationOptions fine;
  fine.dt = options_.final_dt;
  if (fine_jump) {
    const Evaluation ev = evaluate(x, fine, fine_jump);
    if (fine_evaluation) *fine_evaluation = ev;
    return ev.fitness(motion_.energy_ref);
  }
  auto jump = std::make_unique<WholeBodyJump>();
  const Evaluation ev = evaluate(x, fine, jump.get());
  if (fine_evaluation) *fine_evaluation = ev;
  const double f = ev.fitness(motion_.energy_ref);
  keep_fine_result(x, ev, f, std::move(jump));
  return f;
}

void JumpProblem::keep_fine_result(const optim::Vector& x, const Evaluation& evaluation,
                                   double fitness, std::unique_ptr<WholeBodyJump> jump) const {
  const std::lock_guard<std::mutex> lock(fine_mutex_);
  // Ties keep the first stored; the search's result does not depend on which one is kept (a
  // candidate not kept is evaluated again).
  if (best_fine_.jump && !(fitness < best_fine_.fitness)) return;
  best_fine_.x = x;
  best_fine_.evaluation = evaluation;
  best_fine_.fitness = fitness;
  best_fine_.jump = std::move(jump);
}

bool JumpProblem::take_fine_result(const optim::Vector& x, Evaluation* evaluation,
                                   std::unique_ptr<WholeBodyJump>* jump) const {
  const std::lock_guard<std::mutex> lock(fine_mutex_);
  if (!best_fine_.jump || best_fine_.x != x) return false;
  *evaluation = best_fine_.evaluation;
  *jump = std::move(best_fine_.jump);
  best_fine_ = FineResult{};
  return true;
}

}  // namespace dlc
