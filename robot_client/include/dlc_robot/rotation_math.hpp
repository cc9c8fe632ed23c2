#pragma once
// 3-vectors and 3×3 rotations on plain arrays for the robot side (which has no Eigen).
#include <algorithm>
#include <array>
#include <cmath>

#include "dlc_robot/leg_geometry.hpp"

namespace dlc::robot::rotation_math {

// R = Rz(yaw) Ry(pitch) Rx(roll): body → world, the convention of the plan and the IMU.
inline Mat3 from_rpy(const Vec3& rpy) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]);
  const double cp = std::cos(rpy[1]), sp = std::sin(rpy[1]);
  const double cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  return {{{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
           {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
           {-sp, cp * sr, cp * cr}}};
}

// R of a unit quaternion (w, x, y, z), body → world (the IMU's SensorData::quat).
inline Mat3 from_quaternion(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {{{1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)},
           {2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)},
           {2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)}}};
}

inline Vec3 times(const Mat3& a, const Vec3& v) {
  return {a[0][0] * v[0] + a[0][1] * v[1] + a[0][2] * v[2],
          a[1][0] * v[0] + a[1][1] * v[1] + a[1][2] * v[2],
          a[2][0] * v[0] + a[2][1] * v[1] + a[2][2] * v[2]};
}

inline Vec3 transpose_times(const Mat3& a, const Vec3& v) {
  return {a[0][0] * v[0] + a[1][0] * v[1] + a[2][0] * v[2],
          a[0][1] * v[0] + a[1][1] * v[1] + a[2][1] * v[2],
          a[0][2] * v[0] + a[1][2] * v[1] + a[2][2] * v[2]};
}

inline Mat3 times_transpose(const Mat3& a, const Mat3& b) {  // a bᵀ
  Mat3 r{};
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k) r[i][j] += a[i][k] * b[j][k];
  return r;
}

inline Vec3 cross(const Vec3& a, const Vec3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

inline Mat3 transposed(const Mat3& a) {
  return {{{a[0][0], a[1][0], a[2][0]}, {a[0][1], a[1][1], a[2][1]}, {a[0][2], a[1][2], a[2][2]}}};
}

// x with A x = b (Cramer's rule); false when A is singular.
inline bool solve3(const Mat3& A, const Vec3& b, Vec3* x) {
  const Vec3 c0{A[0][0], A[1][0], A[2][0]}, c1{A[0][1], A[1][1], A[2][1]},
      c2{A[0][2], A[1][2], A[2][2]};
  auto dot = [](const Vec3& u, const Vec3& v) { return u[0] * v[0] + u[1] * v[1] + u[2] * v[2]; };
  const double det = dot(c0, cross(c1, c2));
  if (!(std::abs(det) > 1e-12)) return false;
  *x = {dot(b, cross(c1, c2)) / det, dot(c0, cross(b, c2)) / det, dot(c0, cross(c1, b)) / det};
  return true;
}

// Rotation vector (axis · angle) of R; zero near a half turn, where the axis is ill-defined.
inline Vec3 log_rotation(const Mat3& R) {
  const double c = std::clamp((R[0][0] + R[1][1] + R[2][2] - 1) / 2, -1.0, 1.0);
  const double angle = std::acos(c);
  const double s = std::sin(angle);
  if (angle < 1e-9 || s < 1e-6) return {0, 0, 0};
  const double k = angle / (2 * s);
  return {k * (R[2][1] - R[1][2]), k * (R[0][2] - R[2][0]), k * (R[1][0] - R[0][1])};
}

}  // namespace dlc::robot::rotation_math
