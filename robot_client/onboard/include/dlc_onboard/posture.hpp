#pragma once
// Joint-space posture control for everything the robot does between jumps: standing up, holding
// the stand, crouching into a plan's start pose, getting back up after a landing. The motors'
// own PD (MotorCommand's kp, kd at the motor side's rate) tracks a target that moves smoothly
// from one pose to another, and the stance feet's share of the robot's weight is fed forward,
// so the joints do not sag by weight / kp.
#include "dlc_robot/leg_geometry.hpp"
#include "dlc_robot/robot_io.hpp"

namespace dlc::onboard {

using robot::Joints;

struct PostureGains {
  double kp = 60;   // N·m/rad: a stand that sags ~0.05 rad under a hard push
  double kd = 1.5;  // N·m·s/rad
};

// A joint target moving from `from` to `to` in `duration` seconds with a smooth (C¹) profile:
// zero joint rates at both ends.
class JointRamp {
 public:
  JointRamp() = default;
  JointRamp(const Joints& from, const Joints& to, double t0, double duration);
  // Target joints and rates at robot time t (held at `to` after the end).
  Joints at(double t, Joints* qd = nullptr) const;
  bool done(double t) const { return t >= t0_ + duration_; }
  const Joints& goal() const { return to_; }

 private:
  Joints from_{}, to_{};
  double t0_ = 0, duration_ = 0;
};

// The joint torques that make each foot with on_ground[leg] carry weight / (feet on the ground)
// upward, at joint angles q and trunk attitude R: τ = Jᵀ·(−Rᵀ·f).
Joints weight_torques(const robot::LegGeometry& geometry, const robot::Mat3& R, const Joints& q,
                      const std::array<bool, robot::kLegs>& on_ground, double weight);

// The motor command for a posture: PD to (q, qd) with the gains, plus tau_ff.
robot::MotorCommand posture_command(const Joints& q, const Joints& qd, const PostureGains& gains,
                                    const Joints& tau_ff);

// The same value on every leg (abad, hip, knee).
Joints all_legs(const std::array<double, 3>& leg);

}  // namespace dlc::onboard
