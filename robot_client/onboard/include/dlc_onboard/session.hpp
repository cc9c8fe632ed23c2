#pragma once
// One session of the robot computer: from lying on the floor to the last command, one control
// period at a time (step()), as a state machine
//
//   passive → stand_up → stand ⇄ wait_plan → to_start → jump → landing → recover → stand …
//                          ⇅ restep (feet back to the stand footprint, before a plan is asked)
//                 ↑                                        │ fell (upright) │
//                 └────────────────────────────────────────┴────────────────┘
//   any fault (controller, sensors) → safe damping, then stand_up when the trunk is upright;
//   lying on its back or side → the session ends in a fault (exit 1).
//
// Each jump is asked from the server for the pose the robot stands in (its estimate), with the
// target corrected by how far that pose is from where the earlier targets said it would be;
// the robot jumps only on a verified feasible plan that came in time and while it stood still
// where it asked from. Everything it decides on comes from the sensors through the
// StateEstimator; ground truth (a simulator's), when given, is only compared for the report.
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dlc_onboard/jump_script.hpp"
#include "dlc_onboard/plan_source.hpp"
#include "dlc_onboard/posture.hpp"
#include "dlc_onboard/restep.hpp"
#include "dlc_onboard/state_estimator.hpp"
#include "dlc_robot/controller.hpp"
#include "dlc_robot/robot_description.hpp"
#include "dlc_robot/robot_io.hpp"

namespace dlc::onboard {

enum class Phase {
  passive,    // motors damping, the robot lying as it booted
  stand_up,   // tuck the feet under the body, then push up into the stand pose
  stand,      // holding the stand; takes the next command
  wait_plan,  // standing, the plan asked for
  to_start,   // crouching into the plan's first pose
  jump,       // the JumpController plays the plan (tracking, then landing)
  recover,    // from the landing pose back into the stand
  restep,     // standing, stepping the feet one at a time back to the stand footprint
  damping,    // after a fault or a fall: motors damping until the robot is still
  finished,   // every command done (or an unrecoverable fault)
};
const char* to_string(Phase p);

// Where the robot is in the horizontal plane (the estimator's frame).
struct Pose2 {
  double x = 0, y = 0, yaw = 0;
};

// The knobs of a session; the defaults are the simulated Mini Cheetah's.
struct SessionParameters {
  double passive_time = 0.5;  // s lying still before standing up
  // Stand-up: feet under the body (tuck_joints, per leg) in tuck_time, then up into the stand
  // pose in rise_time, then settle_time of holding before the robot counts as standing.
  std::array<double, 3> tuck_joints{0.0, -1.2, 2.5};
  double tuck_time = 0.8, rise_time = 1.2, settle_time = 0.6;
  PostureGains stand_gains{};
  double still_time = 0.3;    // s of standing still before a plan is asked for or started
  double still_speed = 0.03;  // m/s (estimated trunk speed): "still"
  double to_start_time = 0.5, start_hold = 0.2;  // s: crouch into the plan's first pose, hold
  double plan_timeout = 3.0;  // s of wall clock for an answer; later ones are dropped
  // A plan is for the pose it was asked from: the robot moving more than this before it starts
  // makes it stale (m).
  double max_pose_drift = 0.03;
  double landing_time = 1.0;       // s after touchdown before the landing is judged
  double recover_time = 0.6;       // s from the landing pose into the stand
  double damping_time = 1.0;       // s of damping after a fault or a fall before getting up
  double upright_tolerance = 0.5;  // rad of |roll|, |pitch| for "upright"
  double min_stand_height = 0.15;  // m of trunk above the feet for "standing"
  int max_stand_attempts = 3;      // stand-ups in a row that fail before the session gives up
  std::uint32_t deadline_ms = 0;   // planning deadline asked for (0: the server's)
  // Before a plan is asked for, feet farther than restep.tolerance from the stand footprint are
  // stepped back to it (restep.hpp); restep_enabled false: the robot jumps from where it stands.
  bool restep_enabled = true;
  RestepParameters restep;
  int restep_rounds = 2;                   // rounds of stepping at most per command
  robot::ControllerParameters controller;  // landing pose: the robot's stand pose (set by Session)
  EstimatorParameters estimator;
};

// The simulator's ground truth of one instant (for the report only; a real robot has none).
struct TruthSample {
  double time = 0;
  Vec3 pos{}, vel{}, rpy{};
};

struct JumpRecord {
  JumpCommand command;              // as the script gave it
  PlanAsk asked;                    // as it was asked (target corrected to the intended pose)
  bool correction_refused = false;  // the corrected target was out of the motion's range
  Pose2 start{};                    // estimated pose when it was asked
  Pose2 intended_start{};           // where the earlier targets said it would stand
  std::string plan_status;
  double plan_latency_ms = -1;
  bool jumped = false;
  double jump_time = -1;  // robot time the plan started playing
  Vec3 world_target{};    // the plan's touchdown trunk position (estimator frame)
  double world_target_yaw = 0;
  // m: largest horizontal distance of a foot from where the plan's first sample has it,
  // relative to the trunk, when the jump started (estimate).
  double start_footprint_error = -1;
  // The footprint error (joint angles against the stand pose, restep.hpp's footprint_error, m)
  // the robot stood with after its last landing, how many feet it then stepped back to the stand
  // footprint, and the error it asked for the plan with.
  double landed_footprint_error = -1;
  int feet_stepped = 0;
  double stand_footprint_error = -1;
  bool touchdown_seen = false;
  double touchdown_time = -1;           // robot time
  Vec3 touchdown_pos{};                 // estimated trunk position at touchdown
  std::optional<Vec3> touchdown_truth;  // ground truth of the same instant (estimator frame)
  bool landed = false;                  // upright on its feet landing_time after touchdown
  double peak_tau = 0;                  // N·m, largest |measured motor torque| of the jump
  std::string fault;                    // why it did not jump or did not land
};

// Estimator against ground truth (when the backend has it), after the first stand-up.
struct EstimatorErrors {
  std::size_t samples = 0;
  double position_sq = 0, position_max = 0;  // trunk position, m
  double height_sq = 0, height_max = 0;      // trunk height, m
  double velocity_sq = 0, velocity_max = 0;  // trunk velocity, m/s
  std::size_t flight_samples = 0;
  double flight_velocity_sq = 0;
};

class Session {
 public:
  Session(const robot::RobotDescription& robot, SessionParameters params, PlanSource& plans);

  void add_command(const JumpCommand& c) { queue_.push_back(c); }
  // No more commands will come: the session finishes when the queue is done.
  void close_commands() { closed_ = true; }
  // One control period: the motor command for this sensor sample. truth: the simulator's
  // ground truth of the same instant, or null.
  robot::MotorCommand step(const robot::SensorData& s, const TruthSample* truth = nullptr);

  Phase phase() const { return phase_; }
  bool finished() const { return phase_ == Phase::finished; }
  bool unrecoverable() const { return !unrecoverable_.empty(); }
  const std::string& unrecoverable_reason() const { return unrecoverable_; }
  const std::vector<JumpRecord>& jumps() const { return jumps_; }
  const EstimatorErrors& estimator_errors() const { return errors_; }
  const BodyEstimate& estimate() const { return estimator_.estimate(); }
  bool estimating() const { return estimator_.initialised(); }
  Pose2 intended() const { return intended_; }
  Pose2 pose() const;  // estimated
  int stand_ups() const { return stand_ups_; }
  int faults() const { return faults_; }
  std::optional<Vec3> truth_position() const;  // latest ground truth in the estimator frame

 private:
  void enter(Phase p, double t);
  robot::MotorCommand hold(const robot::SensorData& s, const Joints& q, const Joints& qd,
                           double weight_share);
  // Upright: starts the stand-up; otherwise the session ends (it cannot get up from there).
  void get_up(const robot::SensorData& s, const std::string& when_not_upright);
  robot::MotorCommand step_stand_up(const robot::SensorData& s);
  robot::MotorCommand step_stand(const robot::SensorData& s);
  robot::MotorCommand step_restep(const robot::SensorData& s);
  robot::MotorCommand step_wait_plan(const robot::SensorData& s);
  robot::MotorCommand step_to_start(const robot::SensorData& s);
  robot::MotorCommand step_jump(const robot::SensorData& s);
  void ask_for_plan(const robot::SensorData& s);
  void judge_landing(const robot::SensorData& s);
  void to_damping(const robot::SensorData& s, const std::string& why);
  bool upright(const robot::SensorData& s) const;
  double kinematic_height(const robot::SensorData& s) const;
  void compare_with_truth(const TruthSample& truth);

  robot::RobotDescription robot_;
  SessionParameters p_;
  PlanSource& plans_;
  StateEstimator estimator_;
  robot::JumpController controller_;
  std::vector<JumpCommand> queue_;
  std::size_t next_command_ = 0;
  bool closed_ = false;

  Phase phase_ = Phase::passive;
  double phase_t0_ = -1;
  JointRamp ramp_, ramp2_;
  Restep restep_;
  // The command the feet were last stepped for, its footprint error before, feet stepped and
  // rounds (at most SessionParameters::restep_rounds: a foot that keeps slipping does not keep
  // the robot stepping).
  std::size_t restepped_for_ = static_cast<std::size_t>(-1);
  double restep_error_ = -1;
  int restep_feet_ = 0, restep_rounds_ = 0;
  bool second_ramp_ = false;
  Joints stand_q_{};
  double still_since_ = -1;
  int stand_attempts_ = 0, stand_ups_ = 0, faults_ = 0;
  std::string unrecoverable_;

  Pose2 intended_{};
  std::uint64_t next_id_ = 1;
  std::chrono::steady_clock::time_point asked_at_{};
  std::shared_ptr<const robot::JointTrajectory> plan_;
  Joints start_tau_from_{};
  double flight_since_ = -1;
  bool airborne_ = false;
  std::vector<JumpRecord> jumps_;
  JumpRecord& current() { return jumps_.back(); }

  // Ground truth alignment: the truth and the estimate of the first stand (report only).
  bool aligned_ = false;
  Vec3 truth_origin_{}, est_origin_{};
  double truth_yaw0_ = 0, est_yaw0_ = 0;
  std::optional<TruthSample> last_truth_;
  EstimatorErrors errors_;
};

}  // namespace dlc::onboard
