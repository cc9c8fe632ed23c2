#include "dlc_onboard/posture.hpp"

#include <algorithm>

#include "dlc_robot/rotation_math.hpp"

namespace dlc::onboard {

JointRamp::JointRamp(const Joints& from, const Joints& to, double t0, double duration)
    : from_(from), to_(to), t0_(t0), duration_(std::max(duration, 0.0)) {}

Joints JointRamp::at(double t, Joints* qd) const {
  const double s = duration_ > 0 ? std::clamp((t - t0_) / duration_, 0.0, 1.0) : 1.0;
  // Smoothstep 3s² − 2s³ and its rate 6s(1 − s)/T.
  const double w = s * s * (3 - 2 * s);
  const double dw = duration_ > 0 ? 6 * s * (1 - s) / duration_ : 0.0;
  Joints q{};
  for (int j = 0; j < robot::kJoints; ++j) {
    q[j] = from_[j] + w * (to_[j] - from_[j]);
    if (qd) (*qd)[j] = dw * (to_[j] - from_[j]);
  }
  return q;
}

Joints weight_torques(const robot::LegGeometry& geometry, const robot::Mat3& R, const Joints& q,
                      const std::array<bool, robot::kLegs>& on_ground, double weight) {
  Joints tau{};
  const auto n = std::count(on_ground.begin(), on_ground.end(), true);
  if (n == 0) return tau;
  // The ground's force on each foot, in the body frame; the leg pushes with its opposite.
  const robot::Vec3 f_body =
      robot::rotation_math::transpose_times(R, {0, 0, weight / static_cast<double>(n)});
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    if (!on_ground[leg]) continue;
    robot::Mat3 J{};
    geometry.foot_position(leg, robot::leg_joints(q, leg), &J);
    for (int k = 0; k < 3; ++k)
      tau[3 * leg + k] = -(J[0][k] * f_body[0] + J[1][k] * f_body[1] + J[2][k] * f_body[2]);
  }
  return tau;
}

robot::MotorCommand posture_command(const Joints& q, const Joints& qd, const PostureGains& gains,
                                    const Joints& tau_ff) {
  robot::MotorCommand c;
  c.q_des = q;
  c.qd_des = qd;
  c.kp.fill(gains.kp);
  c.kd.fill(gains.kd);
  c.tau_ff = tau_ff;
  return c;
}

Joints all_legs(const std::array<double, 3>& leg) {
  Joints q{};
  for (int j = 0; j < robot::kJoints; ++j) q[j] = leg[j % 3];
  return q;
}

}  // namespace dlc::onboard
