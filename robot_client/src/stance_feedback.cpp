#include "dlc_robot/stance_feedback.hpp"

#include <cmath>
#include <utility>

#include "dlc_robot/rotation_math.hpp"

namespace dlc::robot {

using namespace rotation_math;

namespace {

using Vec6 = std::array<double, 6>;
using Mat6 = std::array<Vec6, 6>;

// Gaussian elimination with partial pivoting; M is regularised by the caller.
Vec6 solve6(Mat6 M, Vec6 b) {
  for (int c = 0; c < 6; ++c) {
    int p = c;
    for (int r = c + 1; r < 6; ++r)
      if (std::abs(M[r][c]) > std::abs(M[p][c])) p = r;
    std::swap(M[c], M[p]);
    std::swap(b[c], b[p]);
    for (int r = c + 1; r < 6; ++r) {
      const double f = M[r][c] / M[c][c];
      for (int k = c; k < 6; ++k) M[r][k] -= f * M[c][k];
      b[r] -= f * b[c];
    }
  }
  Vec6 x{};
  for (int r = 5; r >= 0; --r) {
    double v = b[r];
    for (int c = r + 1; c < 6; ++c) v -= M[r][c] * x[c];
    x[r] = v / M[r][r];
  }
  return x;
}

void limit(Vec3* v, double bound) {
  const double n = std::sqrt((*v)[0] * (*v)[0] + (*v)[1] * (*v)[1] + (*v)[2] * (*v)[2]);
  if (n > bound)
    for (double& x : *v) x *= bound / n;
}

}  // namespace

Joints stance_feedback_torques(const LegGeometry& g, const StanceFeedbackGains& k, double mass,
                               const Joints& q, const Joints& qd, const Vec3& rpy, const Vec3& gyro,
                               const PlanSample& plan) {
  Joints tau{};
  if (!(k.kp > 0 || k.kd > 0 || k.kp_com > 0 || k.kd_com > 0)) return tau;
  const Mat3 R = from_rpy(rpy);
  const Vec3 omega = times(R, gyro);

  // The stance feet from the CoM (world axes), and the CoM's offset and velocity relative to
  // them against the plan's (the feet at rest: the CoM moves at −(foot velocity from the CoM)).
  std::array<Vec3, kLegs> foot{};
  std::array<Mat3, kLegs> J{};
  Vec3 dc{}, dv{};
  int stance = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!plan.contact[leg]) continue;
    ++stance;
    const Vec3 ql = leg_joints(q, leg), qdl = leg_joints(qd, leg);
    foot[leg] = times(R, g.foot_from_trunk(leg, ql, &J[leg]));
    // The foot rolls: the point at rest is the sphere's lowest, r below its centre, moving
    // relative to the body with the centre plus the shank's turn about it.
    const Vec3 down{0.0, 0.0, -g.foot_radius};  // world
    const Vec3 rel_centre = times(R, times(J[leg], qdl));
    const Vec3 roll = cross(times(R, g.shank_spin(ql, qdl)), down);
    const Vec3 contact{foot[leg][0], foot[leg][1], foot[leg][2] - g.foot_radius};
    const Vec3 spin = cross(omega, contact);
    for (int a = 0; a < 3; ++a) {
      dc[a] += (plan.base_pos[a] - plan.foot_pos[leg][a]) + foot[leg][a];  // planned − measured
      dv[a] += plan.base_vel[a] + rel_centre[a] + roll[a] + spin[a];
    }
  }
  if (stance == 0) return tau;

  // The corrective wrench about the CoM.
  Vec3 F{}, M{};
  const Vec3 e = log_rotation(times_transpose(from_rpy(plan.base_rpy), R));  // measured → planned
  for (int a = 0; a < 3; ++a) {
    F[a] = mass * (k.kp_com * dc[a] + k.kd_com * dv[a]) / stance;
    M[a] = k.kp * e[a] + k.kd * (plan.base_omega[a] - omega[a]);
  }
  limit(&F, k.max_force);
  limit(&M, k.max_moment);

  // Least-norm foot force changes with that wrench: Δf = Aᵀ (A Aᵀ + εI)⁻¹ w, A_i = [I; [p_i]×].
  Mat6 AAt{};
  // A tiny ridge keeps a side pair solvable: the moment about its foot line is out of reach
  // (Aᵀ maps that direction to zero force), the rest of the wrench is made exactly.
  for (int r = 0; r < 6; ++r) AAt[r][r] = 1e-9;
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!plan.contact[leg]) continue;
    const Vec3& p = foot[leg];
    const Mat3 P = {{{0, -p[2], p[1]}, {p[2], 0, -p[0]}, {-p[1], p[0], 0}}};
    const double n2 = p[0] * p[0] + p[1] * p[1] + p[2] * p[2];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) {
        AAt[r][c] += r == c ? 1.0 : 0.0;
        AAt[r][3 + c] += P[c][r];                                // I · [p]×ᵀ
        AAt[3 + r][c] += P[r][c];                                // [p]× · I
        AAt[3 + r][3 + c] += (r == c ? n2 : 0.0) - p[r] * p[c];  // [p]× [p]×ᵀ
      }
  }
  const Vec6 lambda = solve6(AAt, {F[0], F[1], F[2], M[0], M[1], M[2]});
  const Vec3 lf{lambda[0], lambda[1], lambda[2]}, lm{lambda[3], lambda[4], lambda[5]};
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!plan.contact[leg]) continue;
    const Vec3 m_part = cross(lm, foot[leg]);  // [p]×ᵀ λ_m = λ_m × p
    const Vec3 df{lf[0] + m_part[0], lf[1] + m_part[1], lf[2] + m_part[2]};
    // The leg pushes the ground with −Δf: Δτ = Jᵀ (−Rᵀ Δf).
    const Vec3 fb = transpose_times(R, df);
    for (int j = 0; j < 3; ++j)
      tau[3 * leg + j] = -(J[leg][0][j] * fb[0] + J[leg][1][j] * fb[1] + J[leg][2][j] * fb[2]);
  }
  return tau;
}

}  // namespace dlc::robot
