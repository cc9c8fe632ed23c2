#pragma once
// Attitude feedback while the feet push: joint torques, added to the plan's feed-forward, that
// turn the body back towards the plan's attitude and rate. On one pair of feet (the last push of
// most jumps) the body's rotation about the foot line is an unheld inverted pendulum, and the
// joint PD alone does not see it: the simulated side jump and side-flip left with a roll error
// that grew over the stance. The corrective moment M = Kp·e + Kd·(ω_plan − ω) (e the rotation
// from the measured attitude to the plan's, world axes) is made by the least-norm change of the
// stance feet's forces with that moment about the CoM, mapped through the legs' Jacobians.
#include "dlc_robot/leg_geometry.hpp"
#include "dlc_robot/trajectory.hpp"

namespace dlc::robot {

struct AttitudeGains {
  double kp = 0;           // N·m/rad (0: no attitude term)
  double kd = 0;           // N·m·s/rad
  double max_moment = 15;  // N·m, bound on |M| (a bad IMU reading must not throw the legs)
  // CoM position and velocity relative to the stance feet, per unit mass (1/s², 1/s): on one
  // pair of feet the CoM falls sideways off the foot line, and the body's roll follows it.
  double kp_com = 100, kd_com = 15;
  double max_force = 40;  // N, bound on the net force change
};

// mass: the robot's (plan file); q, qd: joint encoders; rpy, gyro: IMU (gyro in the body frame);
// plan: the plan's sample now (its rpy, omega and contact). Zero torques for legs not in stance.
Joints stance_attitude_torques(const LegGeometry& geometry, const AttitudeGains& gains, double mass,
                               const Joints& q, const Joints& qd, const Vec3& rpy, const Vec3& gyro,
                               const TrajectorySample& plan);

}  // namespace dlc::robot
