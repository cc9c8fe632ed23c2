// JointTrajectory: time-indexed lookup and validation against the plan's own limits (the plan
// file reader is plan_file.cpp).
#include "dlc_robot/trajectory.hpp"

#include <algorithm>
#include <array>
#include <cmath>

#include "joint_names.hpp"

namespace dlc::robot {

namespace {

constexpr double kRelTol = 1e-6;  // limits are checked with this relative slack
constexpr double kAbsTol = 1e-6;  // joint ranges (rad) and the dt grid (fraction of dt)

std::string num(double v) {
  return message_number(v);
}

std::string where(std::size_t i, double t) {
  return "sample " + std::to_string(i) + " (t = " + num(t) + " s)";
}

template <std::size_t N>
std::array<double, N> lerp(const std::array<double, N>& a, const std::array<double, N>& b,
                           double w) {
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) out[k] = a[k] + w * (b[k] - a[k]);
  return out;
}

// The normalised linear blend of two unit quaternions (w, x, y, z), b taken on a's side (q and -q
// are the same rotation): close to the rotation between them at a sample's spacing.
std::array<double, 4> nlerp(const std::array<double, 4>& a, std::array<double, 4> b, double w) {
  if (a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] < 0.0)
    for (double& x : b) x = -x;
  std::array<double, 4> q = lerp(a, b, w);
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0.0)
    for (double& x : q) x /= n;
  return q;
}

}  // namespace

PlanSample JointTrajectory::at(double t) const {
  if (samples.empty()) return PlanSample{};
  const std::size_t n = samples.size();
  if (!(t > 0.0)) t = 0.0;  // also NaN
  if (t > samples.back().t) t = samples.back().t;
  if (n == 1) {
    PlanSample s = samples.front();
    s.t = t;
    return s;
  }
  // Samples sit on the uniform dt grid, except the last, which may be closer to its predecessor:
  // a direct index, then a bounded correction for rounding and the short last interval.
  std::size_t i = 0;
  if (dt > 0.0 && std::isfinite(dt)) {
    const double k = std::floor(t / dt);
    i = k <= 0.0 ? 0 : std::min(static_cast<std::size_t>(k), n - 2);
  }
  while (i > 0 && samples[i].t > t) --i;
  while (i + 2 < n && samples[i + 1].t <= t) ++i;

  const PlanSample& a = samples[i];
  const PlanSample& b = samples[i + 1];
  const double span = b.t - a.t;
  double w = span > 0.0 ? (t - a.t) / span : 1.0;
  w = std::clamp(w, 0.0, 1.0);

  PlanSample s;
  s.t = t;
  s.base_pos = lerp(a.base_pos, b.base_pos, w);
  s.base_rpy = lerp(a.base_rpy, b.base_rpy, w);
  s.base_quat = nlerp(a.base_quat, b.base_quat, w);
  s.base_vel = lerp(a.base_vel, b.base_vel, w);
  s.base_omega = lerp(a.base_omega, b.base_omega, w);
  s.com_pos = lerp(a.com_pos, b.com_pos, w);
  s.com_vel = lerp(a.com_vel, b.com_vel, w);
  s.h_ang = lerp(a.h_ang, b.h_ang, w);
  for (int leg = 0; leg < kLegs; ++leg) {
    s.foot_pos[leg] = lerp(a.foot_pos[leg], b.foot_pos[leg], w);
    s.grf[leg] = lerp(a.grf[leg], b.grf[leg], w);
  }
  s.q = lerp(a.q, b.q, w);
  s.qd = lerp(a.qd, b.qd, w);
  s.tau = lerp(a.tau, b.tau, w);
  s.contact = (t >= b.t) ? b.contact : a.contact;
  return s;
}

std::string JointTrajectory::validate() const {
  if (samples.empty()) return "the trajectory has no samples";
  if (!std::isfinite(dt) || dt <= 0.0) return "dt = " + num(dt) + " must be a number > 0";
  for (int j = 0; j < kJoints; ++j) {
    const std::string jn = "joint " + std::to_string(j) + " (" + joint_name(j) + ")";
    if (!std::isfinite(robot.torque_limit[j]) || robot.torque_limit[j] <= 0.0)
      return "torque limit of " + jn + " = " + num(robot.torque_limit[j]) + " must be a number > 0";
    if (!std::isfinite(robot.joint_min[j]) || !std::isfinite(robot.joint_max[j]) ||
        robot.joint_min[j] > robot.joint_max[j])
      return "joint range of " + jn + " [" + num(robot.joint_min[j]) + ", " +
             num(robot.joint_max[j]) + "] is not a finite interval";
  }
  if (!std::isfinite(robot.velocity_limit) || robot.velocity_limit <= 0.0)
    return "velocity limit = " + num(robot.velocity_limit) + " must be a number > 0";
  if (samples.front().t != 0.0)
    return "sample 0: t = " + num(samples.front().t) + " s, the first sample must be at t = 0";

  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const PlanSample& s = samples[i];
    if (!std::isfinite(s.t)) return where(i, s.t) + ": t is not a finite number";
    if (i > 0 && !(s.t > samples[i - 1].t))
      return where(i, s.t) +
             ": time does not increase (previous sample at t = " + num(samples[i - 1].t) + " s)";
    // The uniform grid that at() indexes: t_i = i·dt, the last sample at most dt after the
    // previous one.
    const double grid = static_cast<double>(i) * dt;
    if (i + 1 < n || n == 1) {
      if (std::abs(s.t - grid) > kAbsTol * dt)
        return where(i, s.t) + ": t is not on the dt grid (expected " + num(grid) + " s)";
    } else if (s.t > grid + kAbsTol * dt) {
      return where(i, s.t) + ": the last sample is more than dt = " + num(dt) +
             " s after the previous one";
    }
    if (has_body_state) {
      bool finite = true;
      for (const Vec3* v : {&s.base_rpy, &s.base_omega, &s.base_pos, &s.base_vel, &s.foot_pos[0],
                            &s.foot_pos[1], &s.foot_pos[2], &s.foot_pos[3]})
        for (double x : *v) finite = finite && std::isfinite(x);
      if (!finite)
        return where(i, s.t) + ": the trunk state and foot_pos are not all finite numbers";
    }
    for (int j = 0; j < kJoints; ++j) {
      // Built only for a failure: the checks of a whole plan then allocate nothing.
      auto jn = [&] { return ", joint " + std::to_string(j) + " (" + joint_name(j) + ")"; };
      if (!std::isfinite(s.q[j])) return where(i, s.t) + jn() + ": q is not a finite number";
      if (!std::isfinite(s.qd[j])) return where(i, s.t) + jn() + ": qd is not a finite number";
      if (!std::isfinite(s.tau[j])) return where(i, s.t) + jn() + ": tau is not a finite number";
      if (std::abs(s.tau[j]) > robot.torque_limit[j] * (1.0 + kRelTol))
        return where(i, s.t) + jn() + ": tau = " + num(s.tau[j]) +
               " N·m exceeds the torque limit " + num(robot.torque_limit[j]);
      if (std::abs(s.qd[j]) > robot.velocity_limit * (1.0 + kRelTol))
        return where(i, s.t) + jn() + ": qd = " + num(s.qd[j]) +
               " rad/s exceeds the velocity limit " + num(robot.velocity_limit);
      if (s.q[j] < robot.joint_min[j] - kAbsTol || s.q[j] > robot.joint_max[j] + kAbsTol)
        return where(i, s.t) + jn() + ": q = " + num(s.q[j]) + " rad is outside the joint range [" +
               num(robot.joint_min[j]) + ", " + num(robot.joint_max[j]) + "]";
    }
  }
  return "";
}

}  // namespace dlc::robot
