#include "dlc/kinematics.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dlc_types/constants.hpp"

namespace dlc {
namespace {
using types::kPi;
double wrap_angle(double a) {
  while (a > kPi) a -= 2 * kPi;
  while (a < -kPi) a += 2 * kPi;
  return a;
}
}  // namespace

Eigen::Vector3d foot_position(const RobotModel& m, int leg, const Eigen::Vector3d& q) {
  return leg_points(m, leg, q).foot;
}

LegPoints leg_points(const RobotModel& m, int leg, const Eigen::Vector3d& q) {
  Eigen::Matrix3d J;  // a few multiplications; the sines and cosines dominate
  return leg_points_and_jacobian(m, leg, q, &J);
}

Eigen::Matrix3d foot_jacobian(const RobotModel& m, int leg, const Eigen::Vector3d& q) {
  Eigen::Matrix3d J;
  leg_points_and_jacobian(m, leg, q, &J);
  return J;
}

LegPoints leg_points_and_jacobian(const RobotModel& m, int leg, const Eigen::Vector3d& q,
                                  Eigen::Matrix3d* J) {
  const double side_hip = m.l1 * side_sign(leg);
  const double side_offset = (m.l1 + m.l4) * side_sign(leg);
  const double s0 = std::sin(q[0]), c0 = std::cos(q[0]);
  const double s1 = std::sin(q[1]), c1 = std::cos(q[1]);
  const double s12 = std::sin(q[1] + q[2]), c12 = std::cos(q[1] + q[2]);
  const double h = m.l3 * c12 + m.l2 * c1;
  const double px = m.l3 * s12 + m.l2 * s1;
  LegPoints out;
  out.hip = {0.0, side_hip * c0, side_hip * s0};
  const double hk = m.l2 * c1;
  out.knee = {m.l2 * s1, side_offset * c0 + hk * s0, side_offset * s0 - hk * c0};
  out.foot = {px, side_offset * c0 + h * s0, side_offset * s0 - h * c0};
  *J << 0.0, h, m.l3 * c12,                                    //
      -side_offset * s0 + h * c0, -s0 * px, -s0 * m.l3 * s12,  //
      side_offset * c0 + h * s0, c0 * px, c0 * m.l3 * s12;
  return out;
}

IkResult inverse_kinematics(const RobotModel& m, int leg, const Eigen::Vector3d& p) {
  IkResult r;
  const double L = (m.l1 + m.l4) * side_sign(leg);
  const double yz2 = p.y() * p.y() + p.z() * p.z();
  const double h2 = yz2 - L * L;
  // Knee: the distance hip-axis → foot fixes the knee angle (law of cosines).
  const double reach2 = p.x() * p.x() + std::max(h2, 0.0);
  const double cos_knee = (reach2 - m.l2 * m.l2 - m.l3 * m.l3) / (2 * m.l2 * m.l3);
  double excess = 0;
  if (h2 < 0) excess += -h2 / (L * L);
  if (cos_knee > 1) excess += cos_knee - 1;
  if (cos_knee < -1) excess += -1 - cos_knee;
  if (excess > 0) {
    r.excess = excess;
    return r;
  }
  // Abad: (y, z) = L(cos q0, sin q0) + h(sin q0, -cos q0). Both signs of h solve it; h < 0 is the
  // foot above the hip axis (a strongly pitched body). Take the branch with the smaller |q0| so
  // the abad joint stays continuous instead of flipping by ~π when the foot crosses the axis.
  const double q2 = std::acos(cos_knee);
  const double q0_below = wrap_angle(std::atan2(p.z(), p.y()) + std::atan2(std::sqrt(h2), L));
  const double q0_above = wrap_angle(std::atan2(p.z(), p.y()) + std::atan2(-std::sqrt(h2), L));
  const bool above = std::abs(q0_above) < std::abs(q0_below);
  const double h = above ? -std::sqrt(h2) : std::sqrt(h2);
  const double q0 = above ? q0_above : q0_below;
  // Hip: x = A sin q1 + B cos q1, h = A cos q1 - B sin q1 with A = l2 + l3 cos q2, B = l3 sin q2.
  const double A = m.l2 + m.l3 * std::cos(q2), B = m.l3 * std::sin(q2);
  const double q1 = wrap_angle(std::atan2(p.x(), h) - std::atan2(B, A));
  r.reachable = true;
  r.q = {q0, q1, q2};
  return r;
}

double joint_range_excess(const RobotModel& m, const Eigen::Vector3d& q, double shrink) {
  double v = 0;
  for (int j = 0; j < 3; ++j) {
    const double pad = shrink * (m.joint_max[j] - m.joint_min[j]);
    v += std::max(0.0, m.joint_min[j] + pad - q[j]) + std::max(0.0, q[j] - (m.joint_max[j] - pad));
  }
  return v;
}

Eigen::Matrix3d pitch_rotation(double theta) {
  const double c = std::cos(theta), s = std::sin(theta);
  Eigen::Matrix3d R;
  R << c, 0, s, 0, 1, 0, -s, 0, c;
  return R;
}

Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

}  // namespace dlc
