// One leg's kinematics on plain arrays, the planner's convention (common/src/kinematics.cpp):
// the robot library stays free of Eigen and of the planner.
#include "dlc_robot/leg_geometry.hpp"

#include <algorithm>
#include <cmath>

#include "dlc_robot/rotation_math.hpp"

namespace dlc::robot {
namespace {

// Legs FR FL HR HL: FR and HR are on the right (−y), FR and FL in front (+x).
double side_sign(int leg) {
  return (leg == 0 || leg == 2) ? -1.0 : 1.0;
}
bool is_front(int leg) {
  return leg == 0 || leg == 1;
}

}  // namespace

bool LegGeometry::valid() const {
  auto positive = [](double v) { return std::isfinite(v) && v > 0; };
  return positive(abad_link) && std::isfinite(knee_offset_y) && positive(thigh) &&
         std::isfinite(foot_radius) && foot_radius >= 0 && positive(shank) &&
         std::isfinite(hip_offset[0]) && std::isfinite(hip_offset[1]) &&
         std::isfinite(hip_offset[2]);
}

Vec3 LegGeometry::abad_position(int leg) const {
  return {is_front(leg) ? hip_offset[0] : -hip_offset[0], side_sign(leg) * hip_offset[1],
          hip_offset[2]};
}

Vec3 LegGeometry::foot_position(int leg, const Vec3& q, Mat3* J) const {
  const double side = (abad_link + knee_offset_y) * side_sign(leg);
  const double s0 = std::sin(q[0]), c0 = std::cos(q[0]);
  const double s1 = std::sin(q[1]), c1 = std::cos(q[1]);
  const double s12 = std::sin(q[1] + q[2]), c12 = std::cos(q[1] + q[2]);
  const double h = shank * c12 + thigh * c1;
  const double x = shank * s12 + thigh * s1;
  if (J)
    *J = {{{0.0, h, shank * c12},
           {-side * s0 + h * c0, -s0 * x, -s0 * shank * s12},
           {side * c0 + h * s0, c0 * x, c0 * shank * s12}}};
  return {x, side * c0 + h * s0, side * s0 - h * c0};
}

Vec3 LegGeometry::foot_from_trunk(int leg, const Vec3& q, Mat3* J) const {
  const Vec3 a = abad_position(leg), p = foot_position(leg, q, J);
  return {a[0] + p[0], a[1] + p[1], a[2] + p[2]};
}

bool LegGeometry::joints_for_foot(int leg, const Vec3& foot, Vec3& q) const {
  Vec3 x = q;
  for (int iteration = 0; iteration < 30; ++iteration) {
    Mat3 J{};
    const Vec3 p = foot_from_trunk(leg, x, &J);
    const Vec3 e{foot[0] - p[0], foot[1] - p[1], foot[2] - p[2]};
    if (std::sqrt(e[0] * e[0] + e[1] * e[1] + e[2] * e[2]) < 1e-4) {
      q = x;
      return true;
    }
    Vec3 dx{};
    if (!rotation_math::solve3(J, e, &dx)) return false;
    for (int c = 0; c < 3; ++c) x[c] += std::clamp(dx[c], -0.3, 0.3);  // a damped step
  }
  return false;
}

Vec3 LegGeometry::shank_spin(const Vec3& q, const Vec3& qd) const {
  const double hinge_rate = qd[1] + qd[2];
  return {qd[0], -std::cos(q[0]) * hinge_rate, -std::sin(q[0]) * hinge_rate};
}

}  // namespace dlc::robot
