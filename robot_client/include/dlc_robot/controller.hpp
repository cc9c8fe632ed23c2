#pragma once
// The robot-side jump controller: plays a joint trajectory by time since start at the control rate
// (joint PD + feed-forward torque), switches to a soft landing controller at touchdown, clamps
// torques at the motor limits, and falls back to a safe damping mode when the plan is missing,
// invalid or late. Reads only what a real robot measures (joint encoders, IMU). No Eigen, no
// planner, no simulator: the same code runs on the robot computer and in the simulator.
#include <array>
#include <cstdint>
#include <memory>
#include <string>

#include "dlc_robot/stance_feedback.hpp"
#include "dlc_robot/trajectory.hpp"

namespace dlc::robot {

// What a Mini Cheetah measures, as one sample of the control loop (dlc_robot/robot_io.hpp reads
// it). The jump controller uses time, q, qd, rpy and gyro; the rest is for an estimator.
struct SensorData {
  double time = 0;               // s, the robot's monotonic clock
  Joints q{}, qd{};              // joint encoders (rad, rad/s), leg order FR FL HR HL
  std::array<double, 3> rpy{};   // IMU orientation, roll pitch yaw (rad)
  std::array<double, 3> gyro{};  // IMU angular velocity, body frame (rad/s)
  // IMU orientation as a unit quaternion (w, x, y, z), body to world: the same attitude as rpy,
  // without its singularity at pitch ±π/2.
  std::array<double, 4> quat{1, 0, 0, 0};
  // IMU accelerometer, body frame (m/s²): the specific force, as a real accelerometer measures it,
  // so a robot at rest reads +9.81 along the world's up axis (0 0 9.81 when level).
  std::array<double, 3> accel{};
  Joints tau_est{};  // motor torque estimate (N·m, from the motor currents); 0 where unknown
};

enum class ControllerMode {
  idle,          // not started: holds the current posture softly (PD to the measured start q)
  tracking,      // playing the plan: PD to (q, qd) of the plan + feed-forward τ
  landing,       // after touchdown: low gains, low-pass filtered targets and torques
  safe_damping,  // fault: pure joint damping, no position targets, until reset()
};
const char* to_string(ControllerMode mode);

struct ControllerParameters {
  // Tracking gains while the plan plays (per joint abad, hip, knee). Stiffer tracks the plan
  // better but makes the robot stiff at impacts; the feed-forward torque does most of the work.
  std::array<double, 3> kp_track{40.0, 40.0, 40.0};  // N·m/rad
  std::array<double, 3> kd_track{1.0, 1.0, 1.0};     // N·m·s/rad
  // Feedback while the feet push (stance_feedback.hpp), made by the stance feet, none in flight.
  // Needs a plan with the body state and leg geometry. The joint PD alone lets the body's velocity
  // drift from the plan by lift-off (the simulator's landing errors follow it), so every stance
  // has a CoM velocity term. One pair of feet also gets a moment towards the plan's
  // attitude and body rate: on one pair a roll-moment error of 1–2 N·m rolls the body off one
  // foot by take-off. A side pair (FR+HR or FL+HL, the coronal jumps) also gets a CoM position
  // term: across the foot line the CoM is an unheld pendulum.
  StanceFeedbackGains side_pair_feedback = side_pair_default_gains();
  // An end pair (FR+FL or HR+HL, the last push of the sagittal and turned-plane jumps).
  StanceFeedbackGains end_pair_feedback = end_pair_default_gains();
  // All four feet (the first phase of every jump, the whole push of some).
  StanceFeedbackGains four_feet_feedback = four_feet_default_gains();
  // Play the plan with rolling stance feet (rolling_contact.hpp): the stance legs' joints follow
  // the feet's rolling so the trunk keeps the plan's path. Needs the plan's body state and leg
  // geometry with a foot radius; without them the plan's joints are played as they are. Off by
  // default: in the simulator it makes the landings that succeed more precise but loses others
  // (the side-flips fall, and some plans are refused for corrected joint rates past the limit).
  bool rolling_feet = false;
  // A leg that lifts off within this many seconds plays its swing already (joints, rates and
  // feed-forward of the plan that far ahead): the ground contact takes some milliseconds to
  // unload, and a leg still pushing at the planned lift-off adds impulse the plan does not have.
  // Negative: the plan's (JointTrajectory::liftoff_lead_s, from the motion's catalogue row).
  double liftoff_lead_s = -1.0;
  // Landing: soft gains absorb the impact; the targets move from the plan's last pose to the
  // stand pose through a first-order filter.
  std::array<double, 3> kp_land{25.0, 25.0, 25.0};
  std::array<double, 3> kd_land{3.0, 3.0, 3.0};
  double landing_q_cutoff_hz = 4.0;  // low-pass on the landing joint targets
  // The landing targets stay at the plan's touchdown pose this long before the filter moves them
  // to landing_pose: a robot that flies a little higher than planned touches down late, and legs
  // already folding towards the stand pose would meet the ground with the knees (two-leg jump).
  double landing_hold_s = 0.0;
  // The step from the torque commanded before touchdown to the landing PD's fades with this
  // first-order cutoff (bumpless transfer; <= 0: the PD at once). The PD itself acts undelayed:
  // a low-pass on the whole command (what this was before) lagged the PD and took its damping,
  // and at 10 Hz about one held-out landing in six left the ground again for 30 ms or more
  // before it settled; with the fading step none of them does (docs/results/landing.md,
  // "hopped").
  double landing_tau_cutoff_hz = 10.0;
  // Where the landing controller settles (stand pose), within the plan's joint range (checked at
  // start()). All zero = unset: the landing targets stay at the plan's last (touchdown) pose.
  Joints landing_pose{};
  double damping_kd = 1.5;  // N·m·s/rad in safe_damping
  // Faults: a control period longer than this (a stalled loop) or a tracking error above this.
  double max_period = 0.02;         // s
  double max_tracking_error = 1.2;  // rad, any joint, while tracking
  // N·m per joint; commands are clamped here (motor limits). All zero = use the plan's limits
  // (the playing plan's, otherwise the newest published one's; none known: the command is 0).
  Joints torque_limit{};
};

struct JointCommand {
  Joints tau{};  // N·m, already clamped to torque_limit
  ControllerMode mode = ControllerMode::idle;
  bool saturated = false;  // some joint hit its torque limit this period
};

class JumpController {
 public:
  explicit JumpController(ControllerParameters params);

  // Double buffer: the network or file side publishes a plan at any time; the control loop picks
  // up the newest one atomically when the jump is started. Thread-safe against update().
  void publish(std::shared_ptr<const JointTrajectory> plan);
  // Arms the jump: the newest published plan is played from `now`. Fails (safe_damping, with a
  // reason) when there is no plan, it is invalid, or its start pose is far from the measured one.
  // Allowed from idle and landing; refused (false, mode unchanged) while tracking or in
  // safe_damping. `now` counts as an update for the period check.
  bool start(const SensorData& now);
  // One control period. Never throws; any fault switches to safe_damping.
  JointCommand update(const SensorData& sensors);
  // The robot program's contact estimate says the feet are down. While the plan is in its flight
  // phase the landing controller takes over at the next update() instead of at the plan's
  // touchdown time (a robot that flies lower or shorter than planned lands early); at any other
  // time it changes nothing. Without it the landing starts at the plan's touchdown time.
  void touchdown();
  void reset();  // back to idle (clears a fault); idle re-measures the posture to hold
  // Except publish(), call everything from the control thread.

  ControllerMode mode() const { return mode_; }
  const std::string& fault() const { return fault_; }
  double touchdown_time() const;  // plan time of touchdown, or -1 without a plan

 private:
  // implementation-defined members
  struct State;
  ControllerParameters params_;
  ControllerMode mode_ = ControllerMode::idle;
  std::string fault_;
  std::shared_ptr<State> state_;
};

}  // namespace dlc::robot
