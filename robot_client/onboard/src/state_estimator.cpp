#include "dlc_onboard/state_estimator.hpp"

#include <cmath>

#include "dlc_robot/rotation_math.hpp"

namespace dlc::onboard {
namespace rm = robot::rotation_math;

namespace {

Vec3 add(const Vec3& a, const Vec3& b) {
  return {a[0] + b[0], a[1] + b[1], a[2] + b[2]};
}
Vec3 sub(const Vec3& a, const Vec3& b) {
  return {a[0] - b[0], a[1] - b[1], a[2] - b[2]};
}
Vec3 scale(const Vec3& a, double k) {
  return {a[0] * k, a[1] * k, a[2] * k};
}
Vec3 leg_of(const robot::Joints& j, int leg) {
  return {j[3 * leg], j[3 * leg + 1], j[3 * leg + 2]};
}

// x with Jᵀ·x = b (Cramer's rule); false when J is singular (a leg stretched straight).
bool solve_transposed(const Mat3& J, const Vec3& b, Vec3* x) {
  // A = Jᵀ: A[i][j] = J[j][i].
  auto a = [&](int i, int j) { return J[j][i]; };
  const double det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1)) -
                     a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0)) +
                     a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
  if (!(std::abs(det) > 1e-9)) return false;
  for (int c = 0; c < 3; ++c) {
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = (j == c) ? b[i] : a(i, j);
    const double d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
                     m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
                     m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
    (*x)[c] = d / det;
  }
  return true;
}

}  // namespace

StateEstimator::StateEstimator(const robot::LegGeometry& geometry, EstimatorParameters params)
    : geo_(geometry), p_(params) {}

Vec3 StateEstimator::foot_in_body(int leg, const robot::Joints& q, Mat3* J) const {
  return add(geo_.abad_position(leg), geo_.foot_position(leg, leg_of(q, leg), J));
}

void StateEstimator::reset(const robot::SensorData& s, double x, double y) {
  est_ = BodyEstimate{};
  est_.time = s.time;
  est_.R = rm::from_quaternion(s.quat);
  est_.rpy = s.rpy;
  // The trunk's height: the feet's centres one foot radius above the ground, on average.
  double z = 0;
  for (int leg = 0; leg < robot::kLegs; ++leg)
    z -= rm::times(est_.R, foot_in_body(leg, s.q, nullptr))[2];
  z = z / robot::kLegs + geo_.foot_radius;
  est_.pos = {x, y, z};
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    est_.contact[leg] = true;
    est_.foot[leg] = add(est_.pos, rm::times(est_.R, foot_in_body(leg, s.q, nullptr)));
    anchor_[leg] = est_.foot[leg];
  }
  est_.feet_on_ground = robot::kLegs;
  ground_ = 0;
  initialised_ = true;
}

const BodyEstimate& StateEstimator::update(const robot::SensorData& s) {
  if (!initialised_) reset(s);
  const double dt = s.time - est_.time;
  est_.time = s.time;
  est_.R = rm::from_quaternion(s.quat);
  est_.rpy = s.rpy;
  const Mat3& R = est_.R;

  // Prediction from the accelerometer: the specific force, turned to the world, plus gravity.
  if (dt > 0 && dt < 0.1) {
    Vec3 acc = rm::times(R, s.accel);
    acc[2] -= p_.gravity;
    est_.pos = add(est_.pos, add(scale(est_.vel, dt), scale(acc, 0.5 * dt * dt)));
    est_.vel = add(est_.vel, scale(acc, dt));
  }

  // Per foot: where it is, how fast the trunk moves if it stands still, how hard it pushes.
  Vec3 pos_kin{}, vel_kin{};
  int stance = 0;
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    Mat3 J{};
    const Vec3 p = foot_in_body(leg, s.q, &J);
    const Vec3 foot = add(est_.pos, rm::times(R, p));
    Vec3 minus_f_body{};  // Jᵀ·(−f) = τ
    double fz = 0;
    if (solve_transposed(J, leg_of(s.tau_est, leg), &minus_f_body))
      fz = -rm::times(R, minus_f_body)[2];
    est_.foot_force_z[leg] = fz;
    const double height = foot[2] - geo_.foot_radius - ground_;
    bool& on = est_.contact[leg];
    if (!on && fz > p_.contact_force && height < p_.contact_height) {
      on = true;
      anchor_[leg] = {foot[0], foot[1], ground_ + geo_.foot_radius};
    } else if (on && (fz < p_.release_force || height > p_.release_height)) {
      on = false;
    }
    est_.foot[leg] = foot;
    if (!on) continue;
    ++stance;
    const Vec3 qd = leg_of(s.qd, leg);
    // A stance foot rolls: its centre moves at ω_shank × (0, 0, r) over the point on the ground.
    const Vec3 shank_w = rm::times(R, add(s.gyro, geo_.shank_spin(leg_of(s.q, leg), qd)));
    const Vec3 rolling = rm::cross(shank_w, {0, 0, geo_.foot_radius});
    if (dt > 0 && dt < 0.1) {
      anchor_[leg][0] += rolling[0] * dt;
      anchor_[leg][1] += rolling[1] * dt;
    }
    pos_kin = add(pos_kin, sub(anchor_[leg], rm::times(R, p)));
    const Vec3 rel{J[0][0] * qd[0] + J[0][1] * qd[1] + J[0][2] * qd[2],
                   J[1][0] * qd[0] + J[1][1] * qd[1] + J[1][2] * qd[2],
                   J[2][0] * qd[0] + J[2][1] * qd[1] + J[2][2] * qd[2]};
    vel_kin = add(vel_kin, sub(rolling, rm::times(R, add(rm::cross(s.gyro, p), rel))));
  }
  est_.feet_on_ground = stance;
  if (stance > 0) {
    pos_kin = scale(pos_kin, 1.0 / stance);
    vel_kin = scale(vel_kin, 1.0 / stance);
    est_.pos = add(est_.pos, scale(sub(pos_kin, est_.pos), p_.position_blend));
    est_.vel = add(est_.vel, scale(sub(vel_kin, est_.vel), p_.velocity_blend));
  }
  return est_;
}

}  // namespace dlc::onboard
