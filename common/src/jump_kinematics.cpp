#include "dlc/jump_kinematics.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace dlc {
namespace {

// Quintic from (q0, v0, 0) to (q1, 0, 0) over T, evaluated at s ∈ [0, T].
void quintic(const Eigen::Vector3d& q0, const Eigen::Vector3d& v0, const Eigen::Vector3d& q1,
             double T, double s, Eigen::Vector3d* q, Eigen::Vector3d* qd) {
  if (T <= 0 || s >= T) {
    *q = q1;
    qd->setZero();
    return;
  }
  // q = q0 + v0 s + c3 s³ + c4 s⁴ + c5 s⁵; c3..c5 from position, velocity, acceleration at T.
  const Eigen::Vector3d d = q1 - q0 - v0 * T;
  const Eigen::Vector3d e = -v0;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const Eigen::Vector3d c3 = (10 * d - 4 * e * T) / T3;
  const Eigen::Vector3d c4 = (-15 * d + 7 * e * T) / T4;
  const Eigen::Vector3d c5 = (6 * d - 3 * e * T) / T5;
  const double s2 = s * s, s3 = s2 * s;
  *q = q0 + v0 * s + c3 * s3 + c4 * s3 * s + c5 * s3 * s2;
  *qd = v0 + 3 * c3 * s2 + 4 * c4 * s3 + 5 * c5 * s2 * s2;
}

}  // namespace

void LegSwing::at(double t, Eigen::Vector3d* q, Eigen::Vector3d* qd) const {
  const double s = std::max(0.0, t - t_liftoff);
  if (s < tuck_duration) {
    quintic(q_liftoff, qd_liftoff, q_tuck, tuck_duration, s, q, qd);
  } else if (s < tuck_duration + hold_duration) {
    *q = q_tuck;
    qd->setZero();
  } else {
    quintic(q_tuck, Eigen::Vector3d::Zero(), q_land, extend_duration,
            s - tuck_duration - hold_duration, q, qd);
  }
}

LandingPose compute_landing_pose(const RobotModel& model, const MotionSpec& motion,
                                 const JumpSetup& setup, double touchdown_vx) {
  LandingPose out;
  const PlanarState& t = setup.target_plane;
  const Eigen::Matrix3d R = setup.plane.rotation(t.theta);
  const Eigen::Vector3d com = setup.plane.to_world(t.x, t.z);
  const double lead_time = motion.landing_foot_lead.value_or(model.landing_foot_lead);
  const Eigen::Vector3d lead = lead_time * touchdown_vx * setup.plane.e_u();
  const double ground = setup.terrain.ground_land;
  for (int leg = 0; leg < kLegs; ++leg) {
    out.lands[leg] = motion.landing == Landing::four_feet || !setup.leading[leg];
    if (!out.lands[leg]) {
      out.q[leg] = model.stand_joints;  // folded, in the air
      continue;
    }
    // The foot where it stands under its hip (level body), led by the touchdown speed.
    const Eigen::Vector3d hip_world = com + R * model.hip_location(leg);
    Eigen::Vector3d under = foot_position(model, leg, model.stand_joints);
    under.y() += side_sign(leg) * motion.landing_foot_spread;  // a wider stance when asked
    if (setup.plane.vertical_axis) under = R * under;  // the body has turned about the vertical
    const Eigen::Vector3d foot(hip_world.x() + under.x() + lead.x(),
                               hip_world.y() + under.y() + lead.y(), ground);
    const Eigen::Vector3d rel = R.transpose() * (foot - com) - model.hip_location(leg);
    IkResult ik = inverse_kinematics(model, leg, rel);
    if (!ik.reachable) {
      out.reachable = false;
      out.excess += ik.excess;
      out.q[leg] = model.stand_joints;
      continue;
    }
    double over = joint_range_excess(model, ik.q);
    // The knee must land above the ground too (in metres, scaled like a joint-range excess).
    const LegPoints pts = leg_points(model, leg, ik.q);
    const double knee_z = (com + R * (model.hip_location(leg) + pts.knee)).z();
    over += std::max(0.0, ground + model.min_joint_height - knee_z) / 0.05;
    // Landing feet must be on the landing ground, a foot length past the edge.
    if (setup.terrain.edge)
      over += std::max(0.0, 0.03 - setup.terrain.land_side *
                                       (setup.plane.u_of(foot) - *setup.terrain.edge)) /
              0.05;
    if (over > 0) {
      out.reachable = false;
      out.excess += over;
    }
    out.q[leg] = ik.q;
  }
  return out;
}

JumpKinematics::JumpKinematics(const RobotModel& model, const JumpSetup& setup,
                               const JumpProfile& profile, const LandingPose& landing,
                               std::array<bool, kLegs> mask)
    : model_(model), setup_(setup), profile_(profile), mask_(mask) {
  feet_centroid_.setZero();
  for (const Eigen::Vector3d& f : setup_.feet) feet_centroid_ += f / kLegs;
  feet_spread_ = 0;
  for (const Eigen::Vector3d& f : setup_.feet)
    feet_spread_ += (f - feet_centroid_).head<2>().squaredNorm();
  if (setup_.turned) {
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& f : setup_.feet) {
      const Eigen::Vector3d r = f - feet_centroid_;
      J += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
    }
    four_feet_inverse_ = J.inverse();
  }
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!mask_[leg]) continue;
    const bool pushes_in_phase2 =
        setup_.leading[leg] ? profile_.phase2.front_contact : profile_.phase2.rear_contact;
    const double t_lo = pushes_in_phase2 ? profile_.t2 : profile_.t1;
    // Lift-off state: evaluate the stance leg at the end of its last contact phase.
    const StancePhase& ph = pushes_in_phase2 ? profile_.phase2 : profile_.phase1;
    const CoMState com = ph.state(ph.T);
    LegState ls;
    stance_leg(com, setup_.plane.rotation(com.pos.theta), leg, Eigen::Vector3d::Zero(), &ls);
    LegSwing& sw = swing_[leg];
    sw.t_liftoff = t_lo;
    // Shares of this leg's time in the air (the default: 40 % to tuck, 40 % to extend, the last
    // 20 % held at the landing pose so the legs are settled at touchdown).
    sw.tuck_duration = setup_.swing_tuck * (profile_.t3 - t_lo);
    sw.hold_duration = setup_.swing_hold * (profile_.t3 - t_lo);
    sw.extend_duration = setup_.swing_extend * (profile_.t3 - t_lo);
    sw.q_liftoff = ls.q;
    sw.qd_liftoff = ls.ik_ok ? ls.qd : Eigen::Vector3d::Zero();
    sw.q_tuck = setup_.swing_pose.value_or(model_.tuck_joints);  // the motion's fold if it has one
    sw.q_land = landing.q[leg];
  }
}

Eigen::Vector3d JumpKinematics::stance_foot(int leg) const {
  return setup_.feet[leg];
}

void JumpKinematics::stance_leg(const CoMState& com, const Eigen::Matrix3d& R, int leg,
                                const Eigen::Vector3d& force, LegState* out) const {
  const Eigen::Vector3d c = setup_.plane.to_world(com.pos.x, com.pos.z);
  const Eigen::Vector3d v = com.vx * setup_.plane.e_u() + Eigen::Vector3d(0, 0, com.vz);
  const Eigen::Vector3d omega_world = com.omega * setup_.plane.axis();
  out->contact = true;
  out->foot = stance_foot(leg);
  out->force = force;
  const Eigen::Vector3d r_body = R.transpose() * (out->foot - c);
  const Eigen::Vector3d p = r_body - model_.hip_location(leg);
  const IkResult ik = inverse_kinematics(model_, leg, p);
  out->ik_ok = ik.reachable;
  out->ik_excess = ik.excess;
  if (!ik.reachable) return;
  out->q = ik.q;
  Eigen::Matrix3d J;
  const LegPoints pts = leg_points_and_jacobian(model_, leg, ik.q, &J);
  // Foot fixed in the world: ṗ_body = −ω_b × Rᵀ(p_f − c) − Rᵀ ċ, with ω_b = Rᵀ ω.
  const Eigen::Vector3d omega_b = R.transpose() * omega_world;
  const Eigen::Vector3d pdot = -omega_b.cross(r_body) - R.transpose() * v;
  // IK succeeded inside the workspace, so J is regular unless the knee is fully stretched; the
  // closed-form 3×3 inverse is then still finite and the speed limit flags the singularity.
  out->qd = J.inverse() * pdot;
  out->tau = J.transpose() * (-(R.transpose() * force));
  out->hip = c + R * (model_.hip_location(leg) + pts.hip);
  out->knee = c + R * (model_.hip_location(leg) + pts.knee);
}

std::array<Eigen::Vector3d, kLegs> JumpKinematics::turning_forces(
    const RobotState& s, const StancePhase& ph, double tau,
    const std::array<Eigen::Vector3d, kLegs>& planar) const {
  std::array<Eigen::Vector3d, kLegs> d;
  d.fill(Eigen::Vector3d::Zero());
  // The moment a body turning about a alone needs: I α + ω × I ω with α = θ̈ a, ω = θ̇ a and I
  // the world inertia in the current orientation; less what the pairs' forces already give.
  const Eigen::Vector3d a = setup_.plane.axis();
  const Eigen::Vector3d c = setup_.plane.to_world(s.com.pos.x, s.com.pos.z);
  const Eigen::Vector3d Ia = s.R * (setup_.body_inertia * (s.R.transpose() * a));
  const double w = s.com.omega, alpha = ph.omega.derivative()(tau);
  Eigen::Vector3d missing = alpha * Ia + w * w * a.cross(Ia);
  std::array<int, 2> stance{-1, -1};
  int n = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const bool contact = setup_.leading[leg] ? ph.front_contact : ph.rear_contact;
    if (!contact) continue;
    missing -= (setup_.feet[leg] - c).cross(planar[leg]);
    if (n < 2) stance[n] = leg;
    ++n;
  }
  if (n == kLegs) {
    // Four feet: the least-norm zero-sum forces with that moment, μ × ρ_i.
    const Eigen::Vector3d mu = four_feet_inverse_ * missing;
    for (int leg = 0; leg < kLegs; ++leg) d[leg] = mu.cross(setup_.feet[leg] - feet_centroid_);
  } else if (n == 2) {
    // One pair: ±δ on its two feet has the moment D × δ (D = p_i − p_j), which reaches the plane
    // normal to the foot line; the push inertia (JumpSetup::push_inertia_*) makes the moment
    // about the line itself the pair's own, to first order.
    const int i = stance[0], j = stance[1];
    const Eigen::Vector3d D = setup_.feet[i] - setup_.feet[j];
    const double L2 = D.squaredNorm();
    const Eigen::Vector3d normal = missing - missing.dot(D) / L2 * D;
    d[i] = normal.cross(D) / L2;
    d[j] = -d[i];
  }
  return d;
}

RobotState JumpKinematics::at(double t, int phase) const {
  RobotState s;
  s.t = t;
  s.phase = phase >= 0 ? phase : profile_.phase_at(t);
  if (s.phase == 0 || s.phase == 1) {
    const StancePhase& p = s.phase == 0 ? profile_.phase1 : profile_.phase2;
    s.com = p.state(t - p.t0);
  } else {
    s.com = profile_.state(t);
  }
  s.R = setup_.plane.rotation(s.com.pos.theta);
  const StancePhase* ph =
      s.phase == 0 ? &profile_.phase1 : (s.phase == 1 ? &profile_.phase2 : nullptr);
  const double tau = ph ? t - ph->t0 : 0.0;
  // Each foot carries its share of the pair's force: halves in the sagittal and coronal planes
  // (assumption 2), shares that keep the resultant in a turned plane.
  auto planar_force = [&](int leg) {
    const bool front = setup_.leading[leg];
    const Polynomial& fx = front ? ph->fx_front : ph->fx_rear;
    const Polynomial& fz = front ? ph->fz_front : ph->fz_rear;
    Eigen::Vector3d f =
        setup_.share[leg] * (fx(tau) * setup_.plane.e_u() + Eigen::Vector3d(0.0, 0.0, fz(tau)));
    if (setup_.plane.vertical_axis) {
      // Yaw spin: tangential forces about the feet's centroid make the yaw torque.
      const Eigen::Vector3d r = setup_.feet[leg] - feet_centroid_;
      f += ph->yaw_torque(tau) / feet_spread_ * Eigen::Vector3d(-r.y(), r.x(), 0.0);
    }
    return f;
  };
  auto in_contact = [&](int leg) {
    return ph && (setup_.leading[leg] ? ph->front_contact : ph->rear_contact);
  };
  // A turned plane adds internal forces between the stance feet; they depend on every stance
  // foot, so all four feet's forces are computed here once, whatever the mask.
  std::array<Eigen::Vector3d, kLegs> turned_force;
  if (ph && setup_.turned) {
    std::array<Eigen::Vector3d, kLegs> planar;
    for (int leg = 0; leg < kLegs; ++leg)
      planar[leg] = in_contact(leg) ? planar_force(leg) : Eigen::Vector3d::Zero();
    const std::array<Eigen::Vector3d, kLegs> turning = turning_forces(s, *ph, tau, planar);
    for (int leg = 0; leg < kLegs; ++leg) turned_force[leg] = planar[leg] + turning[leg];
  }
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!mask_[leg]) continue;
    LegState& ls = s.legs[leg];
    if (in_contact(leg)) {
      const Eigen::Vector3d f = setup_.turned ? turned_force[leg] : planar_force(leg);
      stance_leg(s.com, s.R, leg, f, &ls);
      continue;
    }
    ls.contact = false;
    swing_[leg].at(t, &ls.q, &ls.qd);
    const LegPoints pts = leg_points(model_, leg, ls.q);
    const Eigen::Vector3d c = setup_.plane.to_world(s.com.pos.x, s.com.pos.z);
    const Eigen::Vector3d base = c + s.R * model_.hip_location(leg);
    ls.hip = base + s.R * pts.hip;
    ls.knee = base + s.R * pts.knee;
    ls.foot = base + s.R * pts.foot;
  }
  return s;
}

}  // namespace dlc
