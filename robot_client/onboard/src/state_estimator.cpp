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
}  // namespace

StateEstimator::StateEstimator(const robot::LegGeometry& geometry, EstimatorParameters params)
    : geo_(geometry), p_(params) {}

double trunk_height_above_feet(const robot::LegGeometry& geometry, const Mat3& R,
                               const robot::Joints& q) {
  double z = 0;
  for (int leg = 0; leg < robot::kLegs; ++leg)
    z -= rm::times(R, geometry.foot_from_trunk(leg, robot::leg_joints(q, leg)))[2];
  return z / robot::kLegs + geometry.foot_radius;
}

void StateEstimator::reset(const robot::SensorData& s, double x, double y) {
  est_ = BodyEstimate{};
  est_.time = s.time;
  est_.R = rm::from_quaternion(s.quat);
  est_.rpy = s.rpy;
  est_.pos = {x, y, trunk_height_above_feet(geo_, est_.R, s.q)};
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    est_.contact[leg] = true;
    est_.foot[leg] =
        add(est_.pos, rm::times(est_.R, geo_.foot_from_trunk(leg, robot::leg_joints(s.q, leg))));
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
    const Vec3 q = robot::leg_joints(s.q, leg);
    const Vec3 p = geo_.foot_from_trunk(leg, q, &J);
    const Vec3 p_world = rm::times(R, p);
    const Vec3 foot = add(est_.pos, p_world);
    Vec3 minus_f_body{};  // Jᵀ·(−f) = τ
    double fz = 0;
    if (rm::solve3(rm::transposed(J), robot::leg_joints(s.tau_est, leg), &minus_f_body))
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
    const Vec3 qd = robot::leg_joints(s.qd, leg);
    // A stance foot rolls: its centre moves at ω_shank × (0, 0, r) over the point on the ground.
    const Vec3 shank_w = rm::times(R, add(s.gyro, geo_.shank_spin(q, qd)));
    const Vec3 rolling = rm::cross(shank_w, {0, 0, geo_.foot_radius});
    if (dt > 0 && dt < 0.1) {
      anchor_[leg][0] += rolling[0] * dt;
      anchor_[leg][1] += rolling[1] * dt;
    }
    pos_kin = add(pos_kin, sub(anchor_[leg], p_world));
    const Vec3 rel = rm::times(J, qd);  // the foot's velocity relative to the trunk, body frame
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
