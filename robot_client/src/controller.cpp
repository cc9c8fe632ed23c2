// JumpController: joint PD + feed-forward playback of a JointTrajectory, soft landing, torque
// clamping and the safe damping fallback.
#include "dlc_robot/controller.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <sstream>
#include <utility>

#include "dlc_robot/rolling_contact.hpp"
#include "dlc_types/constants.hpp"
#include "joint_names.hpp"

namespace dlc::robot {

const char* to_string(ControllerMode mode) {
  switch (mode) {
    case ControllerMode::idle:
      return "idle";
    case ControllerMode::tracking:
      return "tracking";
    case ControllerMode::landing:
      return "landing";
    case ControllerMode::safe_damping:
      return "safe_damping";
  }
  return "unknown";
}

struct JumpController::State {
  // Written by publish() from any thread, read by start(): only through std::atomic_store /
  // std::atomic_load.
  std::shared_ptr<const JointTrajectory> published;
  // The plan being played (control thread only); stays the same until the next start().
  std::shared_ptr<const JointTrajectory> playing;

  double t0 = 0;  // robot time of plan time 0
  // The IMU's yaw at start() less the plan's: the IMU's heading is its own (arbitrary, drifting),
  // the plan's is that of its own frame, so the stance feedback compares yaw relative to start.
  double yaw_offset = 0;
  bool have_prev = false;       // a previous update() / start() time is known
  double prev_time = 0;         // its robot time
  bool hold_set = false;        // idle: the posture to hold has been measured
  Joints hold_q{};              // idle: that posture
  Joints land_q{};              // landing: filtered joint target
  Joints land_goal{};           // landing: where land_q settles
  double touchdown_t = 0;       // landing: robot time it began
  bool touchdown_seen = false;  // the robot program reported the feet down (touchdown())
  bool in_flight = false;       // the last update's plan sample has no foot on the ground
  // Landing: the step from the last tracking torque to the landing PD's, decaying (bumpless
  // transfer); unset until the first landing update.
  Joints land_offset{};
  bool land_offset_set = false;
  Joints last_tau{};  // the previous command (after clamping)
  Joints limit{};     // effective torque limit of the current plan

  // The landing controller's torques for sensors s, h after the previous update.
  Joints landing_torques(const ControllerParameters& params, const SensorData& s, double h);
};

namespace {

using types::kPi;

std::string num(double v) {
  std::ostringstream s;
  s.precision(6);
  s << v;
  return s.str();
}

bool all_zero(const Joints& v) {
  return std::all_of(v.begin(), v.end(), [](double x) { return x == 0.0; });
}

// Per-joint limits: the parameters when any is set, otherwise the plan's; unusable entries
// (negative, non-finite) become 0, so the command there is 0.
Joints effective_limit(const Joints& params, const JointTrajectory* plan) {
  Joints lim{};
  const Joints* src = all_zero(params) ? (plan ? &plan->robot.torque_limit : nullptr) : &params;
  if (src == nullptr) return lim;
  for (int j = 0; j < kJoints; ++j) {
    const double v = (*src)[j];
    lim[j] = (std::isfinite(v) && v > 0.0) ? v : 0.0;
  }
  return lim;
}

// Discrete first-order low-pass gain for a cutoff fc over a step h (exact for a constant input).
double lowpass_gain(double fc, double h) {
  if (!(h > 0.0)) return 0.0;
  if (!(fc > 0.0)) return 1.0;  // no filtering
  return 1.0 - std::exp(-2.0 * kPi * fc * h);
}

template <std::size_t N>
int first_non_finite(const std::array<double, N>& v) {
  for (std::size_t k = 0; k < N; ++k)
    if (!std::isfinite(v[k])) return static_cast<int>(k);
  return -1;
}

std::string sensor_fault(const SensorData& s) {
  if (!std::isfinite(s.time)) return "sensor: time is not a finite number";
  int k = first_non_finite(s.q);
  if (k >= 0)
    return std::string("sensor: q of joint ") + std::to_string(k) + " (" + joint_name(k) +
           ") is not a finite number";
  k = first_non_finite(s.qd);
  if (k >= 0)
    return std::string("sensor: qd of joint ") + std::to_string(k) + " (" + joint_name(k) +
           ") is not a finite number";
  k = first_non_finite(s.rpy);
  if (k >= 0) return "sensor: IMU rpy[" + std::to_string(k) + "] is not a finite number";
  k = first_non_finite(s.gyro);
  if (k >= 0) return "sensor: IMU gyro[" + std::to_string(k) + "] is not a finite number";
  return "";
}

// The joint whose |a - b| is largest, and that difference.
std::pair<int, double> max_error(const Joints& a, const Joints& b) {
  int worst = 0;
  double e = 0;
  for (int j = 0; j < kJoints; ++j) {
    const double d = std::abs(a[j] - b[j]);
    if (d > e || !std::isfinite(d)) {
      e = d;
      worst = j;
      if (!std::isfinite(d)) break;
    }
  }
  return {worst, e};
}

// The feedback gains for a stance of one pair of feet or all four (legs FR, FL, HR, HL), or none.
const StanceFeedbackGains* stance_gains(const ControllerParameters& p,
                                        const std::array<bool, kLegs>& contact) {
  using Contact = std::array<bool, kLegs>;
  if (contact == Contact{true, false, true, false} || contact == Contact{false, true, false, true})
    return &p.side_pair_feedback;
  if (contact == Contact{true, true, false, false} || contact == Contact{false, false, true, true})
    return &p.end_pair_feedback;
  if (contact == Contact{true, true, true, true}) return &p.four_feet_feedback;
  return nullptr;
}

}  // namespace

Joints JumpController::State::landing_torques(const ControllerParameters& params,
                                              const SensorData& s, double h) {
  const double since_touchdown = s.time - touchdown_t;
  const double aq =
      since_touchdown < params.landing_hold_s ? 0.0 : lowpass_gain(params.landing_q_cutoff_hz, h);
  const double at = lowpass_gain(params.landing_tau_cutoff_hz, h);
  Joints tau{};
  for (int j = 0; j < kJoints; ++j) {
    const int k = j % 3;
    land_q[j] += aq * (land_goal[j] - land_q[j]);
    const double pd = params.kp_land[k] * (land_q[j] - s.q[j]) - params.kd_land[k] * s.qd[j];
    // The PD acts at once (its damping is what stops the landing bouncing); only the step
    // from the torque commanded before touchdown fades, so the command does not jump.
    if (!land_offset_set) land_offset[j] = last_tau[j] - pd;
    land_offset[j] -= at * land_offset[j];
    tau[j] = pd + land_offset[j];
  }
  land_offset_set = true;
  return tau;
}

JumpController::JumpController(ControllerParameters params)
    : params_(params), state_(std::make_shared<State>()) {}

void JumpController::publish(std::shared_ptr<const JointTrajectory> plan) {
  std::atomic_store(&state_->published, std::move(plan));
}

double JumpController::touchdown_time() const {
  std::shared_ptr<const JointTrajectory> plan = state_->playing;
  if (!plan) plan = std::atomic_load(&state_->published);
  if (!plan || plan->samples.empty()) return -1.0;
  return plan->duration();
}

void JumpController::touchdown() {
  // Only in the flight phase (as of the last update): a contact in stance is no touchdown.
  if (mode_ == ControllerMode::tracking && state_->in_flight) state_->touchdown_seen = true;
}

void JumpController::reset() {
  State& st = *state_;
  st.touchdown_seen = false;
  mode_ = ControllerMode::idle;
  fault_.clear();
  st.playing.reset();
  st.have_prev = false;
  st.hold_set = false;
  st.last_tau.fill(0.0);
}

bool JumpController::start(const SensorData& now) {
  State& st = *state_;
  if (mode_ == ControllerMode::safe_damping) return false;  // a fault stays until reset()
  if (mode_ == ControllerMode::tracking) return false;      // never interrupt a playing jump

  auto refuse = [&](std::string why) {
    mode_ = ControllerMode::safe_damping;
    fault_ = std::move(why);
    st.playing.reset();
    return false;
  };
  try {
    const std::string sf = sensor_fault(now);
    if (!sf.empty()) return refuse(sf);
    std::shared_ptr<const JointTrajectory> plan = std::atomic_load(&st.published);
    if (!plan) return refuse("start: no plan has been published");
    const std::string invalid = plan->validate();
    if (!invalid.empty()) return refuse("start: invalid plan: " + invalid);
    const auto [j, e] = max_error(plan->samples.front().q, now.q);
    if (e > params_.max_tracking_error)
      return refuse("start: the measured pose is " + num(e) +
                    " rad from the plan's start at joint " + std::to_string(j) + " (" +
                    joint_name(j) + "), more than max_tracking_error " +
                    num(params_.max_tracking_error));
    if (!all_zero(params_.landing_pose)) {
      for (int k = 0; k < kJoints; ++k)
        if (!std::isfinite(params_.landing_pose[k]) ||
            params_.landing_pose[k] < plan->robot.joint_min[k] ||
            params_.landing_pose[k] > plan->robot.joint_max[k])
          return refuse("start: landing_pose of joint " + std::to_string(k) + " (" + joint_name(k) +
                        ") = " + num(params_.landing_pose[k]) +
                        " is outside the plan's joint range [" + num(plan->robot.joint_min[k]) +
                        ", " + num(plan->robot.joint_max[k]) + "]");
    }
    st.playing = params_.rolling_feet && plan->has_stance_model()
                     ? std::make_shared<const JointTrajectory>(with_rolling_feet(*plan))
                     : std::move(plan);
    st.limit = effective_limit(params_.torque_limit, st.playing.get());
    st.t0 = now.time;
    st.touchdown_seen = false;
    st.in_flight = false;
    st.yaw_offset = now.rpy[2] - st.playing->samples.front().base_rpy[2];
    st.have_prev = true;
    st.prev_time = now.time;
    mode_ = ControllerMode::tracking;
    fault_.clear();
    return true;
  } catch (const std::exception& ex) {
    return refuse(std::string("start: ") + ex.what());
  } catch (...) {
    return refuse("start: unknown error");
  }
}

JointCommand JumpController::update(const SensorData& s) {
  State& st = *state_;
  JointCommand cmd;
  auto to_fault = [&](std::string why) {
    if (mode_ != ControllerMode::safe_damping) {
      mode_ = ControllerMode::safe_damping;
      fault_ = std::move(why);
    }
  };

  try {
    // Sensor and timing checks.
    const std::string sf = sensor_fault(s);
    if (!sf.empty()) {
      to_fault(sf);
    } else if (st.have_prev) {
      const double h = s.time - st.prev_time;
      if (h < 0.0) {
        to_fault("time went backwards by " + num(-h) + " s");
      } else if (h > params_.max_period &&
                 (mode_ == ControllerMode::tracking || mode_ == ControllerMode::landing)) {
        to_fault("late: " + num(h) + " s since the previous update, more than max_period " +
                 num(params_.max_period) + " s");
      }
    }
    const double h = (st.have_prev && std::isfinite(s.time)) ? s.time - st.prev_time : 0.0;

    Joints tau{};
    if (mode_ == ControllerMode::idle) {
      if (!st.hold_set) {
        st.hold_q = s.q;
        st.hold_set = true;
      }
      for (int j = 0; j < kJoints; ++j) {
        const int k = j % 3;
        tau[j] = params_.kp_land[k] * (st.hold_q[j] - s.q[j]) - params_.kd_land[k] * s.qd[j];
      }
    }

    if (mode_ == ControllerMode::tracking) {
      const JointTrajectory& plan = *st.playing;
      const double t_plan = s.time - st.t0;
      const PlanSample ref = plan.at(std::min(t_plan, plan.duration()));
      const bool in_flight =
          std::none_of(ref.contact.begin(), ref.contact.end(), [](bool c) { return c; });
      // The feet are down before the plan's touchdown (the robot program's contact estimate):
      // land now, not when the plan says.
      st.in_flight = in_flight;
      const bool early_touchdown = st.touchdown_seen && in_flight;
      if (t_plan < plan.duration() && !early_touchdown) {
        const auto [j, e] = max_error(ref.q, s.q);
        if (e > params_.max_tracking_error) {
          to_fault("tracking error " + num(e) + " rad at joint " + std::to_string(j) + " (" +
                   joint_name(j) + ") at plan time " + num(t_plan) +
                   " s, more than max_tracking_error " + num(params_.max_tracking_error));
        } else {
          // The tracking law: PD on the reference's joints plus its feed-forward.
          auto track = [&](const PlanSample& r, int m) {
            const int k = m % 3;
            return params_.kp_track[k] * (r.q[m] - s.q[m]) +
                   params_.kd_track[k] * (r.qd[m] - s.qd[m]) + r.tau[m];
          };
          for (int m = 0; m < kJoints; ++m) tau[m] = track(ref, m);
          // Each kind of stance has its own gains (ControllerParameters): one pair of feet holds
          // the body least, about the foot line and, for a side pair, about the long axis whose
          // inertia is a quarter of the pitch inertia.
          const StanceFeedbackGains* gains = stance_gains(params_, ref.contact);
          if (gains && plan.has_stance_model()) {
            const Vec3 rpy_in_plan{s.rpy[0], s.rpy[1], s.rpy[2] - st.yaw_offset};
            const Joints fb = stance_feedback_torques(plan.robot.geometry, *gains, plan.robot.mass,
                                                      s.q, s.qd, rpy_in_plan, s.gyro, ref);
            for (int m = 0; m < kJoints; ++m) tau[m] += fb[m];
          }
          const double lead =
              params_.liftoff_lead_s >= 0 ? params_.liftoff_lead_s : plan.liftoff_lead_s;
          if (lead > 0 && t_plan + lead < plan.duration()) {
            const PlanSample ahead = plan.at(t_plan + lead);
            for (int leg = 0; leg < kLegs; ++leg) {
              if (!ref.contact[leg] || ahead.contact[leg]) continue;
              for (int m = 3 * leg; m < 3 * leg + 3; ++m) tau[m] = track(ahead, m);
            }
          }
        }
      } else {
        // Touchdown: hand over to the landing controller, starting from the plan's pose of now
        // (its last one at the planned touchdown) and from the torque just commanded, so there
        // is no step.
        mode_ = ControllerMode::landing;
        st.land_q = ref.q;
        st.touchdown_t = s.time;
        st.land_goal =
            all_zero(params_.landing_pose) ? plan.samples.back().q : params_.landing_pose;
        st.land_offset_set = false;
      }
    }

    if (mode_ == ControllerMode::landing) tau = st.landing_torques(params_, s, h);

    if (mode_ != ControllerMode::safe_damping && first_non_finite(tau) >= 0)
      to_fault("non-finite torque command (check the controller parameters)");
    if (mode_ == ControllerMode::safe_damping) {
      for (int j = 0; j < kJoints; ++j)
        tau[j] = std::isfinite(s.qd[j]) ? -params_.damping_kd * s.qd[j] : 0.0;
    }

    // Clamp at the motor limits: those of the plan being played, otherwise (idle, or a fault
    // before any jump) those of the newest published plan, unless the parameters set them.
    if (!st.playing) {
      const std::shared_ptr<const JointTrajectory> newest = std::atomic_load(&st.published);
      st.limit = effective_limit(params_.torque_limit, newest.get());
    }
    for (int j = 0; j < kJoints; ++j) {
      double v = std::isfinite(tau[j]) ? tau[j] : 0.0;
      if (v > st.limit[j]) {
        v = st.limit[j];
        cmd.saturated = true;
      } else if (v < -st.limit[j]) {
        v = -st.limit[j];
        cmd.saturated = true;
      }
      cmd.tau[j] = v;
    }
  } catch (...) {
    to_fault("internal error in update");
    cmd.tau.fill(0.0);
  }

  if (std::isfinite(s.time)) {
    st.prev_time = s.time;
    st.have_prev = true;
  }
  st.last_tau = cmd.tau;
  cmd.mode = mode_;
  return cmd;
}

}  // namespace dlc::robot
