#include "dlc_robot/rolling_contact.hpp"

#include <cmath>
#include <vector>

#include "dlc_robot/rotation_math.hpp"

namespace dlc::robot {

using namespace rotation_math;

namespace {

constexpr double kFade = 0.1;  // s

}  // namespace

JointTrajectory with_rolling_feet(const JointTrajectory& plan) {
  const double r = plan.robot.geometry.foot_radius;
  if (!plan.has_stance_model() || !(r > 0) || plan.samples.size() < 2) return plan;
  JointTrajectory out = plan;
  const std::size_t n = plan.samples.size();
  for (int leg = 0; leg < kLegs; ++leg) {
    // The joint change per sample (zero outside stance), for the rates afterwards.
    std::vector<Vec3> dq(n, Vec3{});
    Vec3 d{}, v_prev{};
    bool in_stance = false;
    // After lift-off the correction fades out over kFade, so the swing starts without a step.
    Vec3 dq_liftoff{};
    double t_liftoff = -1;
    for (std::size_t k = 0; k < n; ++k) {
      const PlanSample& s = plan.samples[k];
      if (!s.contact[leg]) {
        if (in_stance && k > 0) {
          dq_liftoff = dq[k - 1];
          t_liftoff = plan.samples[k - 1].t;
        }
        in_stance = false;
        const double u = t_liftoff >= 0 ? (s.t - t_liftoff) / kFade : 1.0;
        if (u < 1.0)
          for (int j = 0; j < 3; ++j) {
            dq[k][j] = (1.0 - u) * dq_liftoff[j];
            out.samples[k].q[3 * leg + j] += dq[k][j];
          }
        continue;
      }
      const Mat3 R = from_rpy(s.base_rpy);
      const Vec3 q = leg_joints(s.q, leg), qd = leg_joints(s.qd, leg);
      const Vec3 spin = times(R, plan.robot.geometry.shank_spin(q, qd));
      const Vec3 w{s.base_omega[0] + spin[0], s.base_omega[1] + spin[1], s.base_omega[2] + spin[2]};
      const Vec3 v = cross(w, {0.0, 0.0, r});  // the centre's velocity over the point at rest
      if (!in_stance) {
        d = {0.0, 0.0, 0.0};  // a stance starts where the plan puts the foot
        in_stance = true;
      } else {
        const double h = s.t - plan.samples[k - 1].t;
        for (int a = 0; a < 3; ++a) d[a] += 0.5 * h * (v[a] + v_prev[a]);
      }
      v_prev = v;
      // The leg reaches for the moved centre: p(q') = p(q) + Rᵀ d (body frame, from the abad).
      const Vec3 shift = transpose_times(R, d);
      const Vec3 p0 = plan.robot.geometry.foot_position(leg, q);
      const Vec3 goal{p0[0] + shift[0], p0[1] + shift[1], p0[2] + shift[2]};
      Vec3 qn = q;
      for (int it = 0; it < 4; ++it) {
        Mat3 J{};
        const Vec3 p = plan.robot.geometry.foot_position(leg, qn, &J);
        Vec3 step{};
        if (!solve3(J, {goal[0] - p[0], goal[1] - p[1], goal[2] - p[2]}, &step)) break;
        for (int j = 0; j < 3; ++j) qn[j] += step[j];
      }
      PlanSample& o = out.samples[k];
      for (int j = 0; j < 3; ++j) {
        dq[k][j] = qn[j] - q[j];
        o.q[3 * leg + j] = qn[j];
      }
      for (int a = 0; a < 3; ++a) o.foot_pos[leg][a] += d[a];
    }
    // Rates: the plan's plus the change of the correction (central differences inside, one-sided
    // at the ends of the samples; zero where the correction is zero on both sides).
    for (std::size_t k = 0; k < n; ++k) {
      const std::size_t a = k > 0 ? k - 1 : k, b = k + 1 < n ? k + 1 : k;
      const double span = plan.samples[b].t - plan.samples[a].t;
      if (!(span > 0)) continue;
      for (int j = 0; j < 3; ++j) out.samples[k].qd[3 * leg + j] += (dq[b][j] - dq[a][j]) / span;
    }
  }
  return out;
}

}  // namespace dlc::robot
