#pragma once
// Feedback while the feet push: joint torques, added to the plan's feed-forward, that bring the
// body back towards the plan. On one pair of feet (the last push of most jumps) the CoM's motion
// across the foot line is an unheld inverted pendulum that the joint PD does not see: without
// feedback the simulated side jump and side-flip fall sideways off the plan over that stance.
// The wrench is a
// force F = m·(Kp_c·Δc + Kd_c·Δv) on the CoM (Δc, Δv: the CoM's offset and velocity relative to
// the stance feet, planned − measured, from the legs and the IMU with the feet at rest) and a
// moment M = Kp·e + Kd·(ω_plan − ω) (e: the rotation from the measured attitude to the plan's,
// world axes), made by the least-norm change of the stance feet's forces, mapped through the
// legs' Jacobians.
#include "dlc_robot/leg_geometry.hpp"
#include "dlc_robot/trajectory.hpp"

namespace dlc::robot {

// The gains default to zero: no feedback. The controller holds one set per kind of pair
// (controller.hpp).
struct StanceFeedbackGains {
  double kp = 0;           // N·m/rad, attitude (0: no attitude term)
  double kd = 0;           // N·m·s/rad, body rate
  double max_moment = 15;  // N·m, bound on |M| (a bad IMU reading must not throw the legs)
  // CoM position and velocity relative to the stance feet, per unit mass (1/s², 1/s): on one
  // side pair the CoM falls sideways off the foot line, and the body's roll follows it.
  double kp_com = 0, kd_com = 0;
  double max_force = 40;  // N, bound on the net force change
};

// The shipped gains, chosen in the simulator on targets 1–8 of every motion and reported on the
// held-out targets 101–110 (docs/results/landing.md). End pair (front or rear): the attitude term,
// 100 N·m/rad, 5 N·m·s/rad, and the CoM velocity term, 45 s⁻¹ (on the simulator's stiff terrain
// contact lower gains land less precisely, higher ones no more precisely).
inline StanceFeedbackGains end_pair_default_gains() {
  StanceFeedbackGains g;
  g.kp = 100;
  g.kd = 5;
  g.kd_com = 45;
  return g;
}
// Side pair: the same attitude term and the CoM term, 100 s⁻², 15 s⁻¹.
inline StanceFeedbackGains side_pair_default_gains() {
  StanceFeedbackGains g = end_pair_default_gains();
  g.kp_com = 100;
  g.kd_com = 15;
  return g;
}
// Four feet: the CoM velocity term alone, 45 s⁻¹ (the attitude is held by the four feet).
inline StanceFeedbackGains four_feet_default_gains() {
  StanceFeedbackGains g;
  g.kd_com = 45;
  return g;
}

// mass: the robot's (plan file); q, qd: joint encoders; rpy, gyro: IMU (gyro in the body frame);
// plan: the plan's sample now (its body state and contact). Zero torques for legs not in stance.
Joints stance_feedback_torques(const LegGeometry& geometry, const StanceFeedbackGains& gains,
                               double mass, const Joints& q, const Joints& qd, const Vec3& rpy,
                               const Vec3& gyro, const PlanSample& plan);

}  // namespace dlc::robot
