#include "dlc/whole_body.hpp"

#include <Eigen/Dense>
#include <cmath>
#include <stdexcept>

#include "dlc/kinematics.hpp"

namespace dlc {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

Eigen::Matrix3d point_inertia(double m, const Eigen::Vector3d& r) {
  return m * (r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose());
}

Eigen::Matrix3d rot_x(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << 1, 0, 0, 0, c, -s, 0, s, c;
  return R;
}

// Rotation about −y by a (the hip and knee joints: positive a swings the foot forward).
Eigen::Matrix3d rot_minus_y(double a) {
  const double c = std::cos(a), s = std::sin(a);
  Eigen::Matrix3d R;
  R << c, 0, -s, 0, 1, 0, s, 0, c;
  return R;
}

constexpr LinkKind kLegLinks[3] = {LinkKind::abad, LinkKind::thigh, LinkKind::shank};

// The shank's angular velocity relative to the trunk per joint rate (trunk frame): the abad
// axis x and the hip and knee hinge.
Eigen::Matrix3d shank_spin_jacobian(const LegFrames& f) {
  Eigen::Matrix3d W;
  W.col(0) = Eigen::Vector3d::UnitX();
  W.col(1) = f.hinge;
  W.col(2) = f.hinge;
  return W;
}

const Eigen::Matrix3d& mirror_matrix() {
  static const Eigen::Matrix3d M = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  return M;
}

}  // namespace

LegFrames leg_frames(const RobotModel& m, int leg, const Eigen::Vector3d& q) {
  const double s = side_sign(leg);
  LegFrames f;
  f.R[0] = rot_x(q[0]);
  f.R[1] = f.R[0] * rot_minus_y(q[1]);
  f.R[2] = f.R[0] * rot_minus_y(q[1] + q[2]);  // the hip and knee share their axis
  f.O[0] = m.hip_location(leg);
  f.O[1] = f.O[0] + f.R[0] * Eigen::Vector3d(0.0, s * m.l1, 0.0);
  f.O[2] = f.O[1] + f.R[1] * Eigen::Vector3d(0.0, s * m.l4, -m.l2);
  f.foot = f.O[2] + f.R[2] * Eigen::Vector3d(0.0, 0.0, -m.l3);
  f.hinge = f.R[0] * Eigen::Vector3d(0.0, -1.0, 0.0);
  return f;
}

Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w) {
  const double a = w.norm();
  if (a < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  const Eigen::Matrix3d K = skew(w / a);
  return Eigen::Matrix3d::Identity() + std::sin(a) * K + (1 - std::cos(a)) * K * K;
}

std::array<Eigen::Vector3d, 3> leg_link_coms(const RobotModel& m, int leg,
                                             const Eigen::Vector3d& q) {
  const LegFrames f = leg_frames(m, leg, q);
  std::array<Eigen::Vector3d, 3> out;
  for (int k = 0; k < 3; ++k) out[k] = f.O[k] + f.R[k] * m.link(kLegLinks[k], leg).com;
  return out;
}

LegMomentumTerms leg_momentum_terms(const RobotModel& m, int leg, const Eigen::Vector3d& q,
                                    bool momentum, Eigen::Matrix3d* foot_jacobian) {
  return leg_momentum_terms(m, leg, leg_frames(m, leg, q), momentum, foot_jacobian);
}

LegMomentumTerms leg_momentum_terms(const RobotModel& m, int leg, const LegFrames& f, bool momentum,
                                    Eigen::Matrix3d* foot_jacobian) {
  LegMomentumTerms t;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  if (foot_jacobian) {
    // The foot Jacobian from the same frames: each joint turns the foot about its axis.
    foot_jacobian->col(0) = ex.cross(f.foot - f.O[0]);
    foot_jacobian->col(1) = f.hinge.cross(f.foot - f.O[1]);
    foot_jacobian->col(2) = f.hinge.cross(f.foot - f.O[2]);
  }
  for (int k = 0; k < 3; ++k) {
    const LinkInertia& link = m.link(kLegLinks[k], leg);
    const Eigen::Vector3d r = f.O[k] + f.R[k] * link.com;
    if (!momentum) {
      // The CoM and its Jacobian only (the position solve's Newton steps).
      Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
      J.col(0) = ex.cross(r - f.O[0]);
      if (k >= 1) J.col(1) = f.hinge.cross(r - f.O[1]);
      if (k == 2) J.col(2) = f.hinge.cross(r - f.O[2]);
      t.mass += link.mass;
      t.first_moment += link.mass * r;
      t.G += link.mass * J;
      continue;
    }
    const Eigen::Matrix3d I = f.R[k] * link.inertia * f.R[k].transpose();
    // CoM velocity J q̇ and link spin W q̇ relative to the trunk; W's columns are the joint axes
    // x, hinge, hinge up to the link, so K's columns I W + m [r]× J are written out per column.
    const Eigen::Vector3d mr = link.mass * r;
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    J.col(0) = ex.cross(r - f.O[0]);
    t.K.col(0) += I.col(0) + mr.cross(J.col(0));
    if (k >= 1) {
      const Eigen::Vector3d I_hinge = I * f.hinge;
      J.col(1) = f.hinge.cross(r - f.O[1]);
      t.K.col(1) += I_hinge + mr.cross(J.col(1));
      if (k == 2) {
        J.col(2) = f.hinge.cross(r - f.O[2]);
        t.K.col(2) += I_hinge + mr.cross(J.col(2));
      }
    }
    t.mass += link.mass;
    t.first_moment += mr;
    t.origin_inertia += I + point_inertia(link.mass, r);
    t.G += link.mass * J;
  }
  return t;
}

LegMomentumTerms mirrored(const LegMomentumTerms& t) {
  // Positions and velocities reflect (M x, M = diag(1, −1, 1)); angular momentum is a
  // pseudo-vector (−M L). Written out as sign changes.
  LegMomentumTerms o = t;
  o.first_moment.y() = -t.first_moment.y();
  o.origin_inertia(0, 1) = -t.origin_inertia(0, 1);
  o.origin_inertia(1, 0) = -t.origin_inertia(1, 0);
  o.origin_inertia(1, 2) = -t.origin_inertia(1, 2);
  o.origin_inertia(2, 1) = -t.origin_inertia(2, 1);
  o.G.row(1) = -t.G.row(1);
  o.K.row(0) = -t.K.row(0);
  o.K.row(2) = -t.K.row(2);
  return o;
}

namespace {

LinkInertia trunk_link(const RobotModel& m) {
  return m.link(LinkKind::trunk, 0);
}

// Trunk plus the given legs' terms.
struct Totals {
  double mass = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
  Eigen::Matrix3d origin_inertia = Eigen::Matrix3d::Zero();
};

Totals trunk_totals(const RobotModel& m) {
  const LinkInertia t = trunk_link(m);
  return {t.mass, t.mass * t.com, t.inertia + point_inertia(t.mass, t.com)};
}

void add(Totals* s, const LegMomentumTerms& t) {
  s->mass += t.mass;
  s->first_moment += t.first_moment;
  s->origin_inertia += t.origin_inertia;
}

}  // namespace

Eigen::Vector3d com_offset(const RobotModel& m, const std::array<Eigen::Vector3d, kLegs>& q) {
  Totals s = trunk_totals(m);
  for (int leg = 0; leg < kLegs; ++leg) add(&s, leg_momentum_terms(m, leg, q[leg]));
  return s.first_moment / s.mass;
}

Eigen::Matrix3d locked_inertia(const RobotModel& m, const std::array<Eigen::Vector3d, kLegs>& q) {
  Totals s = trunk_totals(m);
  for (int leg = 0; leg < kLegs; ++leg) add(&s, leg_momentum_terms(m, leg, q[leg]));
  const Eigen::Vector3d rho = s.first_moment / s.mass;
  return s.origin_inertia - point_inertia(s.mass, rho);
}

CentroidalState centroidal_state(const RobotModel& m, const TrunkState& trunk,
                                 const std::array<Eigen::Vector3d, kLegs>& q,
                                 const std::array<Eigen::Vector3d, kLegs>& qd) {
  Totals s = trunk_totals(m);
  Eigen::Vector3d moment_rate = Eigen::Vector3d::Zero(), spin = Eigen::Vector3d::Zero();
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegMomentumTerms t = leg_momentum_terms(m, leg, q[leg]);
    add(&s, t);
    moment_rate += t.G * qd[leg];
    spin += t.K * qd[leg];
  }
  const Eigen::Vector3d rho = s.first_moment / s.mass, rho_dot = moment_rate / s.mass;
  const Eigen::Matrix3d A = s.origin_inertia - point_inertia(s.mass, rho);
  const Eigen::Vector3d w_b = trunk.R.transpose() * trunk.omega;
  CentroidalState out;
  out.com = trunk.pos + trunk.R * rho;
  out.com_vel = trunk.vel + trunk.omega.cross(trunk.R * rho) + trunk.R * rho_dot;
  out.h = trunk.R * (A * w_b + spin - s.mass * rho.cross(rho_dot));
  out.locked_inertia = trunk.R * A * trunk.R.transpose();
  return out;
}

namespace {

// What the stages of recover_trunk share. With sagittal_mirror only FR and HR are computed,
// their terms doubled by the mirror images.
struct Recovery {
  const RobotModel& m;
  const RecoveryInput& in;
  RecoveryResult& out;
  int n_legs;
  std::array<LegMomentumTerms, kLegs> terms;     // per computed leg, pair sums when mirrored
  std::array<Eigen::Vector3d, kLegs> foot_body;  // stance foot from the trunk origin

  int leg_of(int i) const { return in.sagittal_mirror ? 2 * i : i; }  // FR, HR when mirrored
  // The leg's frames at out.q (kept in out) and its terms, plus its mirror image's.
  LegMomentumTerms pair_terms(int leg, bool momentum, Eigen::Matrix3d* J = nullptr) {
    out.frames[leg] = leg_frames(m, leg, out.q[leg]);
    out.has_frames[leg] = true;
    LegMomentumTerms t = leg_momentum_terms(m, leg, out.frames[leg], momentum, J);
    if (in.sagittal_mirror) {
      const LegMomentumTerms o = mirrored(t);
      t.mass += o.mass;
      t.first_moment += o.first_moment;
      t.origin_inertia += o.origin_inertia;
      t.G += o.G;
      t.K += o.K;
    }
    return t;
  }
};

// The swing legs' joints are given: their terms are computed once, in full, and added to the
// trunk's. *any_stance: whether a computed leg stands.
Totals swing_totals(Recovery& r, bool* any_stance) {
  Totals swing = trunk_totals(r.m);
  *any_stance = false;
  for (int i = 0; i < r.n_legs; ++i) {
    const int leg = r.leg_of(i);
    if (r.in.stance[leg]) {
      *any_stance = true;
      continue;
    }
    r.terms[leg] = r.pair_terms(leg, true);
    add(&swing, r.terms[leg]);
  }
  return swing;
}

// Position: b with b + R ρ(q(b)) = c, the stance legs' q from IK at b. Newton steps; the last,
// tiny one moves the stance joints along their Jacobians instead of another IK (exact to second
// order in a step below 1e-6 m). False when a stance foot is out of reach (out.ik_excess says
// by how much) or the steps do not converge.
bool solve_position(Recovery& r, const Totals& swing, bool any_stance, Eigen::Vector3d* b_out) {
  const RecoveryInput& in = r.in;
  RecoveryResult& out = r.out;
  const Eigen::Matrix3d& R = in.R;
  Eigen::Vector3d& b = *b_out;
  b = in.trunk_guess;
  if (!any_stance) b = in.com - R * (swing.first_moment / swing.mass);  // in the air: exact
  constexpr int kMaxNewton = 12;
  bool converged = !any_stance;
  for (int it = 0; it < kMaxNewton && !converged; ++it) {
    Totals s = swing;
    Eigen::Matrix3d N_sum = Eigen::Matrix3d::Zero();
    for (int i = 0; i < r.n_legs; ++i) {
      const int leg = r.leg_of(i);
      if (!in.stance[leg]) continue;
      const Eigen::Vector3d rel = R.transpose() * (in.feet[leg] - b) - r.m.hip_location(leg);
      const IkResult ik = inverse_kinematics(r.m, leg, rel);
      if (!ik.reachable) {
        out.ik_excess = ik.excess;
        return false;
      }
      out.q[leg] = ik.q;
      r.terms[leg] = r.pair_terms(leg, false, &out.J[leg]);
      add(&s, r.terms[leg]);
    }
    const Eigen::Vector3d rho = s.first_moment / s.mass;
    const Eigen::Vector3d res = b + R * rho - in.com;
    if (res.norm() < 1e-10) {
      converged = true;
      break;
    }
    for (int i = 0; i < r.n_legs; ++i) {
      const int leg = r.leg_of(i);
      if (in.stance[leg]) N_sum += r.terms[leg].G * out.J[leg].inverse() / s.mass;
    }
    // d(b + R ρ)/db = R (1 − Σ N) Rᵀ: a stance leg's CoM follows its hip only in part.
    const Eigen::Vector3d step =
        -(R * ((Eigen::Matrix3d::Identity() - N_sum).inverse() * (R.transpose() * res)));
    b += step;
    if (step.norm() < 1e-6) {
      for (int i = 0; i < r.n_legs; ++i) {
        const int leg = r.leg_of(i);
        if (!in.stance[leg]) continue;
        out.q[leg] -= out.J[leg].inverse() * (R.transpose() * step);
      }
      converged = true;
      break;
    }
  }
  return converged;
}

// The stance legs' momentum terms at the solution b, added to the swing legs' totals.
Totals stance_totals(Recovery& r, const Totals& swing, const Eigen::Vector3d& b) {
  Totals s = swing;
  for (int i = 0; i < r.n_legs; ++i) {
    const int leg = r.leg_of(i);
    if (!r.in.stance[leg]) continue;
    r.foot_body[leg] = r.in.R.transpose() * (r.in.feet[leg] - b);
    r.terms[leg] = r.pair_terms(leg, true, &r.out.J[leg]);
    add(&s, r.terms[leg]);
  }
  return s;
}

struct TrunkVelocity {
  Eigen::Vector3d v_b, w_b;  // trunk frame
};

// Velocity: v and ω_b from ċ and h (linear, see the header), given the totals s at the solution,
// their CoM offset rho and locked inertia A. Sets the stance legs' out.qd.
TrunkVelocity solve_velocity(Recovery& r, const Totals& s, const Eigen::Vector3d& rho,
                             const Eigen::Matrix3d& A) {
  const RecoveryInput& in = r.in;
  RecoveryResult& out = r.out;
  const Eigen::Matrix3d& R = in.R;
  const Eigen::Vector3d cdot_b = R.transpose() * in.com_vel, h_b = R.transpose() * in.h;
  Eigen::Vector3d moment_sw = Eigen::Vector3d::Zero(), spin_sw = Eigen::Vector3d::Zero();
  Eigen::Matrix3d N_sum = Eigen::Matrix3d::Zero(), NF_sum = Eigen::Matrix3d::Zero();
  std::array<Eigen::Matrix3d, kLegs> Jinv;
  for (int i = 0; i < r.n_legs; ++i) {
    const int leg = r.leg_of(i);
    if (in.stance[leg]) {
      Jinv[leg] = out.J[leg].inverse();
      const Eigen::Matrix3d N = r.terms[leg].G * Jinv[leg] / s.mass;
      N_sum += N;
      NF_sum += N * skew(r.foot_body[leg]);
    } else {
      moment_sw += r.terms[leg].G * out.qd[leg];
      spin_sw += r.terms[leg].K * out.qd[leg];
    }
  }
  const Eigen::Matrix3d Q = (Eigen::Matrix3d::Identity() - N_sum).inverse();
  const Eigen::Vector3d V0 = Q * (cdot_b - moment_sw / s.mass);
  const Eigen::Matrix3d V1 = Q * (skew(rho) - NF_sum);
  Eigen::Vector3d r0 = moment_sw / s.mass, rhs_spin = spin_sw;
  Eigen::Matrix3d R1 = Eigen::Matrix3d::Zero(), lhs_spin = Eigen::Matrix3d::Zero();
  std::array<Eigen::Vector3d, kLegs> a;
  std::array<Eigen::Matrix3d, kLegs> B;
  for (int i = 0; i < r.n_legs; ++i) {
    const int leg = r.leg_of(i);
    if (!in.stance[leg]) continue;
    a[leg] = -Jinv[leg] * V0;
    B[leg] = Jinv[leg] * (skew(r.foot_body[leg]) - V1);
    r0 += r.terms[leg].G * a[leg] / s.mass;
    R1 += r.terms[leg].G * B[leg] / s.mass;
    rhs_spin += r.terms[leg].K * a[leg];
    lhs_spin += r.terms[leg].K * B[leg];
  }
  const Eigen::Matrix3d lhs = A + lhs_spin - s.mass * skew(rho) * R1;
  const Eigen::Vector3d rhs = h_b - rhs_spin + s.mass * rho.cross(r0);
  TrunkVelocity v;
  v.w_b = lhs.partialPivLu().solve(rhs);
  v.v_b = V0 + V1 * v.w_b;
  for (int i = 0; i < r.n_legs; ++i) {
    const int leg = r.leg_of(i);
    if (in.stance[leg]) out.qd[leg] = a[leg] + B[leg] * v.w_b;
  }
  return v;
}

// The left legs mirror the right ones: the same hip and knee angles, the abad negated.
void mirror_left_legs(const RecoveryInput& in, RecoveryResult* out) {
  const Eigen::Matrix3d& M = mirror_matrix();
  for (int leg : {FL, HL}) {
    const int src = leg - 1;
    out->q[leg] = Eigen::Vector3d(-out->q[src][0], out->q[src][1], out->q[src][2]);
    out->qd[leg] = Eigen::Vector3d(-out->qd[src][0], out->qd[src][1], out->qd[src][2]);
    if (in.stance[src])
      out->J[leg] = M * out->J[src] * Eigen::Vector3d(-1.0, 1.0, 1.0).asDiagonal();
  }
}

}  // namespace

RecoveryResult recover_trunk(const RobotModel& m, const RecoveryInput& in) {
  RecoveryResult out;
  out.q = in.q;
  out.qd = in.qd;
  Recovery r{m, in, out, in.sagittal_mirror ? 2 : kLegs, {}, {}};
  bool any_stance = false;
  const Totals swing = swing_totals(r, &any_stance);
  Eigen::Vector3d b;
  if (!solve_position(r, swing, any_stance, &b)) return out;
  const Totals s = stance_totals(r, swing, b);
  const Eigen::Vector3d rho = s.first_moment / s.mass;
  const Eigen::Matrix3d A = s.origin_inertia - point_inertia(s.mass, rho);
  const TrunkVelocity v = solve_velocity(r, s, rho, A);
  if (in.sagittal_mirror) mirror_left_legs(in, &out);
  const Eigen::Matrix3d& R = in.R;
  out.trunk.pos = b;
  out.trunk.R = R;
  out.trunk.vel = R * v.v_b;
  out.trunk.omega = R * v.w_b;
  out.locked_inertia = R * A * R.transpose();
  out.ok = true;
  return out;
}

LegSnapshot leg_snapshot(const RobotModel& m, int leg, const LegMotion& x) {
  const LegFrames f = leg_frames(m, leg, x.q);
  const Eigen::Matrix3d& R = x.trunk.R;
  const Eigen::Vector3d ex = Eigen::Vector3d::UnitX();
  const std::array<Eigen::Vector3d, 3> axes = {ex, f.hinge, f.hinge};  // trunk frame
  // Velocity of a trunk-frame point r carried by joints 0..last (trunk frame, relative).
  auto carried = [&](const Eigen::Vector3d& r, int last) {
    Eigen::Vector3d v = Eigen::Vector3d::Zero();
    for (int i = 0; i <= last; ++i) v += x.qd[i] * axes[i].cross(r - f.O[i]);
    return v;
  };
  auto world_vel = [&](const Eigen::Vector3d& r, const Eigen::Vector3d& rel) {
    return Eigen::Vector3d(x.trunk.vel + x.trunk.omega.cross(R * r) + R * rel);
  };
  LegSnapshot w;
  std::array<Eigen::Vector3d, 3> spin_momentum;    // I_k ω_k about the link CoM, world
  Eigen::Vector3d spin = Eigen::Vector3d::Zero();  // relative to the trunk, trunk frame
  const Eigen::Vector3d omega_body = R.transpose() * x.trunk.omega;
  for (int k = 0; k < 3; ++k) {
    const LinkInertia& link = m.link(kLegLinks[k], leg);
    const Eigen::Vector3d r = f.O[k] + f.R[k] * link.com;
    spin += x.qd[k] * axes[k];
    w.mass[k] = link.mass;
    w.com[k] = x.trunk.pos + R * r;
    w.com_vel[k] = world_vel(r, carried(r, k));
    w.omega[k] = x.trunk.omega + R * spin;
    // R R_k I R_kᵀ Rᵀ ω as products with vectors (the link's own frame in the middle).
    spin_momentum[k] = R * (f.R[k] * (link.inertia * (f.R[k].transpose() * (omega_body + spin))));
    w.joint[k] = x.trunk.pos + R * f.O[k];
    w.joint_vel[k] = world_vel(f.O[k], carried(f.O[k], k - 1));
    w.axis[k] = R * axes[k];
  }
  for (int j = 0; j < 3; ++j) {
    Eigen::Vector3d H = Eigen::Vector3d::Zero();
    for (int k = j; k < 3; ++k)
      H += spin_momentum[k] + w.mass[k] * (w.com[k] - w.joint[j]).cross(w.com_vel[k]);
    w.outboard_momentum[j] = H;
  }
  w.foot = x.trunk.pos + R * f.foot;
  w.qd = x.qd;
  return w;
}

Eigen::Vector3d leg_inverse_dynamics(const RobotModel& m, const LegSnapshot& w0,
                                     const LegSnapshot& w, const LegSnapshot& w1, double h_before,
                                     double h_after, const Eigen::Vector3d& foot_force) {
  const double span = h_before + h_after;
  if (!(span > 0)) throw std::invalid_argument("leg_inverse_dynamics: no time step");
  const Eigen::Vector3d g(0.0, 0.0, -m.gravity);
  const Eigen::Vector3d contact = w.foot - m.foot_radius * Eigen::Vector3d::UnitZ();
  Eigen::Vector3d tau;
  for (int j = 0; j < 3; ++j) {
    const Eigen::Vector3d H_rate = (w1.outboard_momentum[j] - w0.outboard_momentum[j]) / span;
    Eigen::Vector3d P = Eigen::Vector3d::Zero(), gravity_moment = Eigen::Vector3d::Zero();
    for (int k = j; k < 3; ++k) {
      P += w.mass[k] * w.com_vel[k];
      gravity_moment += (w.com[k] - w.joint[j]).cross(w.mass[k] * g);
    }
    const Eigen::Vector3d moment = H_rate + w.joint_vel[j].cross(P) - gravity_moment -
                                   (contact - w.joint[j]).cross(foot_force);
    const double qdd = (w1.qd[j] - w0.qd[j]) / span;
    tau[j] = w.axis[j].dot(moment) + m.armature(j) * qdd;
  }
  return tau;
}

Eigen::Vector3d leg_inverse_dynamics(const RobotModel& m, int leg, const LegMotion& before,
                                     const LegMotion& now, const LegMotion& after, double h_before,
                                     double h_after, const Eigen::Vector3d& foot_force) {
  return leg_inverse_dynamics(m, leg_snapshot(m, leg, before), leg_snapshot(m, leg, now),
                              leg_snapshot(m, leg, after), h_before, h_after, foot_force);
}

Eigen::Matrix3d contact_jacobian(const RobotModel& m, int leg, const Eigen::Vector3d& q,
                                 const Eigen::Matrix3d& R, const Eigen::Matrix3d& foot_jacobian) {
  return contact_jacobian(m, leg_frames(m, leg, q), R, foot_jacobian);
}

Eigen::Matrix3d contact_jacobian(const RobotModel& m, const LegFrames& frames,
                                 const Eigen::Matrix3d& R, const Eigen::Matrix3d& foot_jacobian) {
  const Eigen::Vector3d z_body = R.transpose() * Eigen::Vector3d::UnitZ();
  // The point r below the centre, carried by the shank: the centre's velocity plus the shank's
  // turning about it, ω_rel × (−r z) = r [z]× ω_rel.
  return foot_jacobian + m.foot_radius * skew(z_body) * shank_spin_jacobian(frames);
}

}  // namespace dlc
