#include "dlc_onboard/session.hpp"

#include <algorithm>
#include <cmath>

#include "dlc_robot/rotation_math.hpp"
#include "dlc_types/constants.hpp"

namespace dlc::onboard {
namespace rm = robot::rotation_math;

namespace {

constexpr double kGravity = 9.81;

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

double norm(const Vec3& v) {
  return std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
}

// (x, y) of b seen from pose a (a's frame: x along its heading).
std::array<double, 2> relative_xy(const Pose2& a, double bx, double by) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  const double dx = bx - a.x, dy = by - a.y;
  return {c * dx + s * dy, -s * dx + c * dy};
}

// The pose after moving by (dx, dy, dyaw) in a's frame.
Pose2 compose(const Pose2& a, double dx, double dy, double dyaw) {
  const double c = std::cos(a.yaw), s = std::sin(a.yaw);
  return {a.x + c * dx - s * dy, a.y + s * dx + c * dy, types::wrap_angle(a.yaw + dyaw)};
}

}  // namespace

const char* to_string(Phase p) {
  switch (p) {
    case Phase::passive:
      return "passive";
    case Phase::stand_up:
      return "stand_up";
    case Phase::stand:
      return "stand";
    case Phase::wait_plan:
      return "wait_plan";
    case Phase::to_start:
      return "to_start";
    case Phase::jump:
      return "jump";
    case Phase::recover:
      return "recover";
    case Phase::restep:
      return "restep";
    case Phase::damping:
      return "damping";
    case Phase::finished:
      return "finished";
  }
  return "?";
}

Session::Session(const robot::RobotDescription& robot, SessionParameters params, PlanSource& plans)
    : robot_(robot),
      p_(params),
      plans_(plans),
      estimator_(robot.geometry, p_.estimator),
      controller_([&] {
        robot::ControllerParameters c = p_.controller;
        c.landing_pose = all_legs(robot.stand_joints);
        c.torque_limit = robot.torque_limit;
        return c;
      }()),
      stand_q_(all_legs(robot.stand_joints)) {}

Pose2 Session::pose() const {
  const BodyEstimate& e = estimator_.estimate();
  return {e.pos[0], e.pos[1], e.rpy[2]};
}

void Session::enter(Phase p, double t) {
  phase_ = p;
  phase_t0_ = t;
  still_since_ = -1;
}

bool Session::upright(const robot::SensorData& s) const {
  return std::abs(s.rpy[0]) <= p_.upright_tolerance && std::abs(s.rpy[1]) <= p_.upright_tolerance;
}

double Session::kinematic_height(const robot::SensorData& s) const {
  return trunk_height_above_feet(robot_.geometry, rm::from_quaternion(s.quat), s.q);
}

robot::MotorCommand Session::hold(const robot::SensorData& s, const Joints& q, const Joints& qd,
                                  double weight_share) {
  std::array<bool, robot::kLegs> feet{};
  feet.fill(true);
  const Joints ff = weight_torques(robot_.geometry, rm::from_quaternion(s.quat), s.q, feet,
                                   weight_share * robot_.mass * kGravity);
  return posture_command(q, qd, p_.stand_gains, ff);
}

void Session::to_damping(const robot::SensorData& s, const std::string& why) {
  ++faults_;
  if (!jumps_.empty() && current().fault.empty() && phase_ != Phase::stand) current().fault = why;
  controller_.reset();
  enter(Phase::damping, s.time);
}

robot::MotorCommand Session::step(const robot::SensorData& s, const TruthSample* truth) {
  if (phase_t0_ < 0) phase_t0_ = s.time;
  if (estimator_.initialised()) estimator_.update(s);
  if (truth) {
    last_truth_ = *truth;
    if (estimator_.initialised()) compare_with_truth(*truth);
  }
  if (phase_ == Phase::jump || phase_ == Phase::to_start) {
    for (int j = 0; j < robot::kJoints; ++j)
      current().peak_tau = std::max(current().peak_tau, std::abs(s.tau_est[j]));
  }
  const double since = s.time - phase_t0_;
  switch (phase_) {
    case Phase::passive:
      if (since >= p_.passive_time) get_up(s, "the robot is not lying on its belly");
      return robot::damping_command(robot::kFallbackDampingKd);
    case Phase::stand_up:
      return step_stand_up(s);
    case Phase::stand:
      return step_stand(s);
    case Phase::wait_plan:
      return step_wait_plan(s);
    case Phase::to_start:
      return step_to_start(s);
    case Phase::jump:
      return step_jump(s);
    case Phase::recover: {
      Joints qd{};
      const Joints q = ramp_.at(s.time, &qd);
      if (ramp_.done(s.time)) enter(Phase::stand, s.time);
      return hold(s, q, qd, 1.0);
    }
    case Phase::restep:
      return step_restep(s);
    case Phase::damping:
      if (since >= p_.damping_time) get_up(s, "the robot lies on its side or back");
      return robot::damping_command(robot::kFallbackDampingKd);
    case Phase::finished:
      break;
  }
  return robot::damping_command(robot::kFallbackDampingKd);
}

void Session::get_up(const robot::SensorData& s, const std::string& when_not_upright) {
  if (!upright(s)) {
    unrecoverable_ = when_not_upright + " (roll " + std::to_string(s.rpy[0]) + ", pitch " +
                     std::to_string(s.rpy[1]) + " rad): it cannot stand up";
    enter(Phase::finished, s.time);
    return;
  }
  enter(Phase::stand_up, s.time);
  ramp_ = JointRamp(s.q, all_legs(p_.tuck_joints), s.time, p_.tuck_time);
  second_ramp_ = false;
}

robot::MotorCommand Session::step_stand_up(const robot::SensorData& s) {
  Joints qd{};
  if (!second_ramp_) {
    const Joints q = ramp_.at(s.time, &qd);
    if (ramp_.done(s.time)) {
      second_ramp_ = true;
      ramp2_ = JointRamp(ramp_.goal(), stand_q_, s.time, p_.rise_time);
    }
    return posture_command(q, qd, p_.stand_gains, {});
  }
  const Joints q = ramp2_.at(s.time, &qd);
  // The weight is taken over by the feed-forward as the legs push up.
  const double share = std::clamp((s.time - phase_t0_ - p_.tuck_time) / p_.rise_time, 0.0, 1.0);
  if (s.time - phase_t0_ >= p_.tuck_time + p_.rise_time + p_.settle_time) {
    if (upright(s) && kinematic_height(s) >= p_.min_stand_height) {
      // The estimator starts (or restarts) here: on four feet, at rest.
      const Pose2 at = estimator_.initialised() ? pose() : Pose2{};
      estimator_.reset(s, at.x, at.y);
      ++stand_ups_;
      stand_attempts_ = 0;
      enter(Phase::stand, s.time);
    } else if (++stand_attempts_ >= p_.max_stand_attempts) {
      unrecoverable_ =
          "the robot did not stand up in " + std::to_string(stand_attempts_) + " attempts";
      enter(Phase::finished, s.time);
    } else {
      to_damping(s, "stand-up failed");
    }
  }
  return hold(s, q, qd, share);
}

robot::MotorCommand Session::step_stand(const robot::SensorData& s) {
  const BodyEstimate& e = estimator_.estimate();
  if (!upright(s)) {
    to_damping(s, "fell while standing");
    return robot::damping_command(robot::kFallbackDampingKd);
  }
  const bool still = norm(e.vel) < p_.still_speed;
  if (!still)
    still_since_ = -1;
  else if (still_since_ < 0)
    still_since_ = s.time;
  const bool settled = still_since_ >= 0 && s.time - still_since_ >= p_.still_time;
  if (settled) {
    if (next_command_ < queue_.size() && p_.restep_enabled) {
      if (restepped_for_ != next_command_) {
        restepped_for_ = next_command_;
        restep_rounds_ = 0;
        restep_feet_ = 0;
        restep_error_ = footprint_error(robot_.geometry, s.q, stand_q_);
      }
      // Steps again while a foot is still off (a foot lands short of its goal, the stance feet
      // give): each round about halves the error.
      if (restep_rounds_ < p_.restep_rounds) {
        restep_ = Restep(robot_.geometry, s.q, stand_q_, p_.restep, s.time);
        if (restep_.steps() > 0) {
          ++restep_rounds_;
          restep_feet_ += restep_.steps();
          enter(Phase::restep, s.time);
          return step_restep(s);
        }
        restep_rounds_ = p_.restep_rounds;
      }
    }
    if (next_command_ < queue_.size()) {
      ask_for_plan(s);
    } else if (closed_) {
      enter(Phase::finished, s.time);
    }
  }
  return hold(s, stand_q_, {}, 1.0);
}

robot::MotorCommand Session::step_restep(const robot::SensorData& s) {
  if (!upright(s)) {
    to_damping(s, "fell while stepping");
    return robot::damping_command(robot::kFallbackDampingKd);
  }
  const Restep::Target target = restep_.at(s.time, s.q);
  if (!target.reachable) {
    // A foot it cannot reach: stand where it is (the jump starts from this footprint).
    enter(Phase::stand, s.time);
    return hold(s, stand_q_, {}, 1.0);
  }
  if (restep_.done(s.time)) enter(Phase::stand, s.time);
  const Joints ff = weight_torques(robot_.geometry, rm::from_quaternion(s.quat), s.q, target.stance,
                                   robot_.mass * kGravity);
  return posture_command(target.q, target.qd, p_.stand_gains, ff);
}

void Session::ask_for_plan(const robot::SensorData& s) {
  JumpRecord r;
  if (restepped_for_ == next_command_) {
    r.landed_footprint_error = restep_error_;
    r.feet_stepped = restep_feet_;
  }
  r.stand_footprint_error = footprint_error(robot_.geometry, s.q, stand_q_);
  r.command = queue_[next_command_++];
  r.start = pose();
  r.intended_start = intended_;
  r.asked.id = next_id_++;
  r.asked.motion = r.command.motion;
  r.asked.target = r.command.target;
  r.asked.heading = r.command.heading;
  r.asked.seed = r.command.seed.value_or(1);
  r.asked.deadline_ms = p_.deadline_ms;
  // The target is where the earlier targets say the robot stands, plus this one; asked from
  // where the robot really stands. Only the fields the script gives are corrected.
  const JumpTarget& t = r.command.target;
  if (t.x || t.y) {
    const Pose2 goal = compose(intended_, t.x.value_or(0), t.y.value_or(0), 0);
    const auto xy = relative_xy(r.start, goal.x, goal.y);
    r.asked.target.x = xy[0];
    r.asked.target.y = xy[1];
  }
  if (t.yaw) r.asked.target.yaw = types::wrap_angle(intended_.yaw + *t.yaw - r.start.yaw);
  if (r.command.heading)
    r.asked.heading = types::wrap_angle(*r.command.heading + intended_.yaw - r.start.yaw);
  jumps_.push_back(r);
  plans_.submit(current().asked);
  asked_at_ = std::chrono::steady_clock::now();
  enter(Phase::wait_plan, s.time);
}

robot::MotorCommand Session::step_wait_plan(const robot::SensorData& s) {
  JumpRecord& r = current();
  const robot::MotorCommand cmd = hold(s, stand_q_, {}, 1.0);
  std::optional<PlanAnswer> a = plans_.poll();
  if (a && a->id != r.asked.id) a.reset();  // an answer to an earlier request
  if (!a) {
    if (seconds_since(asked_at_) > p_.plan_timeout) {
      r.plan_status = "timeout";
      r.fault = "no plan within " + std::to_string(p_.plan_timeout) + " s: stayed standing";
      enter(Phase::stand, s.time);
    }
    return cmd;
  }
  r.plan_latency_ms = a->latency_ms;
  r.plan_status = a->status;
  if (!a->plan && a->out_of_range && !r.correction_refused &&
      (r.asked.target.x != r.command.target.x || r.asked.target.y != r.command.target.y ||
       r.asked.target.yaw != r.command.target.yaw)) {
    // The corrected target is outside the motion's range: ask for the script's own.
    r.correction_refused = true;
    r.asked.id = next_id_++;
    r.asked.target = r.command.target;
    r.asked.heading = r.command.heading;
    plans_.submit(r.asked);
    asked_at_ = std::chrono::steady_clock::now();
    return cmd;
  }
  if (!a->plan) {
    r.fault = a->error;
    enter(Phase::stand, s.time);
    return cmd;
  }
  if (seconds_since(asked_at_) > p_.plan_timeout) {
    r.fault = "the plan came after the timeout: not used";
    enter(Phase::stand, s.time);
    return cmd;
  }
  const Pose2 now = pose();
  if (std::hypot(now.x - r.start.x, now.y - r.start.y) > p_.max_pose_drift) {
    r.fault = "the robot moved since it asked: the plan is stale, not used";
    enter(Phase::stand, s.time);
    return cmd;
  }
  plan_ = a->plan;
  const robot::PlanSample& first = plan_->samples.front();
  ramp_ = JointRamp(s.q, first.q, s.time, p_.to_start_time);
  start_tau_from_ = cmd.tau_ff;
  enter(Phase::to_start, s.time);
  return cmd;
}

robot::MotorCommand Session::step_to_start(const robot::SensorData& s) {
  JumpRecord& r = current();
  const robot::PlanSample& first = plan_->samples.front();
  Joints qd{};
  const Joints q = ramp_.at(s.time, &qd);
  // The feed-forward moves from the stand's weight share to the plan's first torques.
  const double w = std::clamp((s.time - phase_t0_) / p_.to_start_time, 0.0, 1.0);
  Joints ff{};
  for (int j = 0; j < robot::kJoints; ++j) ff[j] = (1 - w) * start_tau_from_[j] + w * first.tau[j];
  if (s.time - phase_t0_ < p_.to_start_time + p_.start_hold)
    return posture_command(q, qd, p_.stand_gains, ff);
  // Go: the plan's origin is the trunk's pose now.
  const Pose2 at = pose();
  const BodyEstimate& e = estimator_.estimate();
  const robot::PlanSample& last = plan_->samples.back();
  const double turn = at.yaw - first.base_rpy[2];
  const double dx = last.base_pos[0] - first.base_pos[0], dy = last.base_pos[1] - first.base_pos[1];
  const double c = std::cos(turn), sn = std::sin(turn);
  r.world_target = {at.x + c * dx - sn * dy, at.y + sn * dx + c * dy,
                    e.pos[2] + last.base_pos[2] - first.base_pos[2]};
  r.world_target_yaw = types::wrap_angle(at.yaw + last.base_rpy[2] - first.base_rpy[2]);
  // How far the feet stand from where the plan starts them (relative to the trunk, horizontal):
  // what is left after the steps of restep (or of a landing, when stepping is off).
  r.start_footprint_error = 0;
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    const double px = first.foot_pos[leg][0] - first.base_pos[0],
                 py = first.foot_pos[leg][1] - first.base_pos[1];
    const double wx = c * px - sn * py, wy = sn * px + c * py;
    r.start_footprint_error =
        std::max(r.start_footprint_error,
                 std::hypot(e.foot[leg][0] - e.pos[0] - wx, e.foot[leg][1] - e.pos[1] - wy));
  }
  controller_.reset();
  controller_.publish(plan_);
  if (!controller_.start(s)) {
    r.fault = "the controller refused the plan: " + controller_.fault();
    to_damping(s, r.fault);
    return robot::damping_command(robot::kFallbackDampingKd);
  }
  r.jumped = true;
  r.jump_time = s.time;
  airborne_ = false;
  flight_since_ = -1;
  enter(Phase::jump, s.time);
  return robot::torque_command(controller_.update(s).tau);
}

robot::MotorCommand Session::step_jump(const robot::SensorData& s) {
  JumpRecord& r = current();
  const robot::JointCommand cmd = controller_.update(s);
  if (cmd.mode == robot::ControllerMode::safe_damping) {
    to_damping(s, "controller fault: " + controller_.fault());
    return robot::damping_command(robot::kFallbackDampingKd);
  }
  const BodyEstimate& e = estimator_.estimate();
  // Flight: no foot on the ground for a while; touchdown: two feet again after it.
  if (!r.touchdown_seen) {
    if (e.feet_on_ground == 0) {
      if (flight_since_ < 0) flight_since_ = s.time;
      if (s.time - flight_since_ > 0.03) airborne_ = true;
    } else {
      flight_since_ = -1;
    }
    if (airborne_ && e.feet_on_ground >= 2) {
      r.touchdown_seen = true;
      r.touchdown_time = s.time;
      r.touchdown_pos = e.pos;
      r.touchdown_truth = truth_position();
      controller_.touchdown();  // a touchdown before the plan's: land now
    }
  }
  // Judged landing_time after the touchdown; a touchdown the estimator missed counts from the
  // plan's end.
  const double reference = r.touchdown_seen ? r.touchdown_time : r.jump_time + plan_->duration();
  if (s.time - reference >= p_.landing_time) judge_landing(s);
  return robot::torque_command(cmd.tau);
}

void Session::judge_landing(const robot::SensorData& s) {
  JumpRecord& r = current();
  const BodyEstimate& e = estimator_.estimate();
  r.landed = r.touchdown_seen && upright(s) && kinematic_height(s) >= p_.min_stand_height &&
             e.feet_on_ground >= 3;
  if (!r.touchdown_seen && r.fault.empty()) r.fault = "no touchdown seen";
  // The intended pose moves on by what the script asked (fields it left out: the plan's own).
  const robot::PlanSample& first = plan_->samples.front();
  const robot::PlanSample& last = plan_->samples.back();
  const JumpTarget& t = r.command.target;
  const double plan_dx = last.base_pos[0] - first.base_pos[0],
               plan_dy = last.base_pos[1] - first.base_pos[1];
  const double plan_dyaw = last.base_rpy[2] - first.base_rpy[2];
  intended_ = compose(intended_, t.x ? *t.x : (t.y ? 0.0 : plan_dx),
                      t.y ? *t.y : (t.x ? 0.0 : plan_dy), t.yaw ? *t.yaw : plan_dyaw);
  controller_.reset();
  if (r.landed) {
    ramp_ = JointRamp(s.q, stand_q_, s.time, p_.recover_time);
    enter(Phase::recover, s.time);
  } else {
    if (r.fault.empty()) r.fault = upright(s) ? "did not land on its feet" : "fell";
    to_damping(s, r.fault);
  }
}

std::optional<Vec3> Session::truth_position() const {
  if (!last_truth_ || !aligned_) return std::nullopt;
  const double turn = est_yaw0_ - truth_yaw0_;
  const double c = std::cos(turn), s = std::sin(turn);
  const Vec3 d{last_truth_->pos[0] - truth_origin_[0], last_truth_->pos[1] - truth_origin_[1],
               last_truth_->pos[2] - truth_origin_[2]};
  return Vec3{est_origin_[0] + c * d[0] - s * d[1], est_origin_[1] + s * d[0] + c * d[1],
              est_origin_[2] + d[2]};
}

void Session::compare_with_truth(const TruthSample& truth) {
  const BodyEstimate& e = estimator_.estimate();
  if (!aligned_) {
    aligned_ = true;
    truth_origin_ = truth.pos;
    truth_yaw0_ = truth.rpy[2];
    est_origin_ = e.pos;
    est_yaw0_ = e.rpy[2];
  }
  const std::optional<Vec3> p = truth_position();
  const double turn = est_yaw0_ - truth_yaw0_;
  const double c = std::cos(turn), sn = std::sin(turn);
  const Vec3 v{c * truth.vel[0] - sn * truth.vel[1], sn * truth.vel[0] + c * truth.vel[1],
               truth.vel[2]};
  const Vec3 dp{e.pos[0] - (*p)[0], e.pos[1] - (*p)[1], e.pos[2] - (*p)[2]};
  const Vec3 dv{e.vel[0] - v[0], e.vel[1] - v[1], e.vel[2] - v[2]};
  EstimatorErrors& x = errors_;
  ++x.samples;
  const double ep = norm(dp), ev = norm(dv);
  x.position_sq += ep * ep;
  x.position_max = std::max(x.position_max, ep);
  x.height_sq += dp[2] * dp[2];
  x.height_max = std::max(x.height_max, std::abs(dp[2]));
  x.velocity_sq += ev * ev;
  x.velocity_max = std::max(x.velocity_max, ev);
  if (e.feet_on_ground == 0) {
    ++x.flight_samples;
    x.flight_velocity_sq += ev * ev;
  }
}

}  // namespace dlc::onboard
