#include "dlc/flight_momentum.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <vector>

namespace dlc {
namespace {

struct PointMass {
  double m = 0, x = 0, z = 0, vx = 0, vz = 0;
};

// Rotation of a link-frame (x, z) by the joint angle a about −y, as in the leg FK.
inline void rotate(double a, double x, double z, double* ox, double* oz) {
  const double c = std::cos(a), s = std::sin(a);
  *ox = x * c - z * s;
  *oz = x * s + z * c;
}

}  // namespace

SagittalMomentum sagittal_momentum(const RobotModel& m, const std::array<Eigen::Vector3d, kLegs>& q,
                                   const std::array<Eigen::Vector3d, kLegs>& qd) {
  // Point masses in the body x–z plane with their velocities relative to the trunk.
  std::array<PointMass, 1 + 3 * kLegs> pts;
  std::size_t n = 0;
  pts[n++] = {m.mass_body, 0, 0, 0, 0};
  double rotational = m.body_iyy;
  double relative_spin = 0;  // Σ I_k q̇_rel,k of the links that turn against the trunk
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d hip = m.hip_location(leg);
    const double q1 = q[leg][1], q12 = q[leg][1] + q[leg][2];
    const double w1 = qd[leg][1], w12 = qd[leg][1] + qd[leg][2];
    pts[n++] = {m.mass_abad, hip.x(), hip.z(), 0, 0};
    double tx, tz;  // thigh CoM
    rotate(q1, m.hip_com.x(), m.hip_com.y(), &tx, &tz);
    // d/dt of R(a)·p is a'·(−(R p)_z, (R p)_x) for this rotation
    pts[n++] = {m.mass_hip, hip.x() + tx, hip.z() + tz, -w1 * tz, w1 * tx};
    double kx, kz, sx, sz;  // knee joint and shank CoM
    rotate(q1, 0.0, -m.l2, &kx, &kz);
    rotate(q12, m.knee_com.x(), m.knee_com.y(), &sx, &sz);
    pts[n++] = {m.mass_knee, hip.x() + kx + sx, hip.z() + kz + sz, -w1 * kz - w12 * sz,
                w1 * kx + w12 * sx};
    rotational += m.abad_iyy + m.hip_iyy + m.knee_iyy;
    relative_spin += m.hip_iyy * w1 + m.knee_iyy * w12;
  }
  double M = 0, cx = 0, cz = 0;
  for (const PointMass& p : pts) {
    M += p.m;
    cx += p.m * p.x;
    cz += p.m * p.z;
  }
  cx /= M;
  cz /= M;
  SagittalMomentum out;
  out.inertia = rotational;
  for (const PointMass& p : pts) {
    const double rx = p.x - cx, rz = p.z - cz;
    out.inertia += p.m * (rx * rx + rz * rz);
    out.coupling += p.m * (rz * p.vx - rx * p.vz);  // (r × v)_y
  }
  // The links turn about −y at q̇ relative to the trunk: their spin is ω − q̇.
  out.coupling -= relative_spin;
  return out;
}

namespace {

// Link CoMs of one leg in the body frame: abad link at the abad joint, thigh and shank CoMs along
// their links (hip_com / knee_com are on the link axes).
std::array<Eigen::Vector3d, 3> leg_link_coms(const RobotModel& m, int leg,
                                             const Eigen::Vector3d& q) {
  const LegPoints p = leg_points(m, leg, q);
  const Eigen::Vector3d base = m.hip_location(leg);
  return {base, base + p.hip + (p.knee - p.hip) * (std::abs(m.hip_com.y()) / m.l2),
          base + p.knee + (p.foot - p.knee) * (std::abs(m.knee_com.y()) / m.l3)};
}

}  // namespace

SagittalMomentum axis_momentum(const RobotModel& m, const Eigen::Vector3d& axis,
                               const std::array<Eigen::Vector3d, kLegs>& q,
                               const std::array<Eigen::Vector3d, kLegs>& qd) {
  constexpr double kEps = 1e-6;  // s: joint velocities by a forward step of the kinematics
  struct Mass {
    double m;
    Eigen::Vector3d r, v;
  };
  std::vector<Mass> pts;
  pts.reserve(1 + 3 * kLegs);
  pts.push_back({m.mass_body, Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()});
  // Roll and pitch inertias of the links about their CoMs, projected on the axis.
  const double ax2 = axis.x() * axis.x(), ay2 = axis.y() * axis.y(), az2 = axis.z() * axis.z();
  double rotational = m.body_ixx * ax2 + m.body_iyy * ay2 + m.body_izz * az2;
  const double link_masses[3] = {m.mass_abad, m.mass_hip, m.mass_knee};
  double spin = 0;  // the links' own spin relative to the trunk, about the axis
  for (int leg = 0; leg < kLegs; ++leg) {
    const auto now = leg_link_coms(m, leg, q[leg]);
    const auto next = leg_link_coms(m, leg, q[leg] + kEps * qd[leg]);
    for (int k = 0; k < 3; ++k) pts.push_back({link_masses[k], now[k], (next[k] - now[k]) / kEps});
    rotational += (m.abad_ixx + m.hip_ixx + m.knee_ixx) * ax2 +
                  (m.abad_iyy + m.hip_iyy + m.knee_iyy) * ay2 +
                  (m.abad_izz + m.hip_izz + m.knee_izz) * az2;
    // Relative angular velocities: the abad link about x at q̇0; thigh and shank also about the
    // hip axis −y turned by the abad angle, at q̇1 and q̇1 + q̇2. Link inertias about their x and y.
    const Eigen::Vector3d w_abad(qd[leg][0], 0.0, 0.0);
    const Eigen::Vector3d hinge(0.0, -std::cos(q[leg][0]), -std::sin(q[leg][0]));
    const Eigen::Vector3d w_thigh = w_abad + qd[leg][1] * hinge;
    const Eigen::Vector3d w_shank = w_abad + (qd[leg][1] + qd[leg][2]) * hinge;
    auto link_spin = [&](const Eigen::Vector3d& w, double ixx, double iyy, double izz) {
      return ixx * w.x() * axis.x() + iyy * w.y() * axis.y() + izz * w.z() * axis.z();
    };
    spin += link_spin(w_abad, m.abad_ixx, m.abad_iyy, m.abad_izz) +
            link_spin(w_thigh, m.hip_ixx, m.hip_iyy, m.hip_izz) +
            link_spin(w_shank, m.knee_ixx, m.knee_iyy, m.knee_izz);
  }
  double M = 0;
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const Mass& p : pts) {
    M += p.m;
    c += p.m * p.r;
  }
  c /= M;
  SagittalMomentum out;
  out.inertia = rotational;
  out.coupling = spin;
  for (const Mass& p : pts) {
    const Eigen::Vector3d r = p.r - c;
    out.inertia += p.m * (r.squaredNorm() - std::pow(r.dot(axis), 2));
    out.coupling += p.m * axis.dot(r.cross(p.v));
  }
  return out;
}

namespace {

// Integrates the flight with angular momentum L: returns θ(t3) − θ2 and fills the tables.
struct FlightIntegral {
  double inv_inertia = 0;                         // ∫ 1/A dt
  double coupling_term = 0;                       // ∫ C/A dt
  double omega_start_num = 0, inertia_start = 0;  // C and A at take-off
};

FlightIntegral integrate(const RobotModel& model, const JumpSetup& setup, const JumpKinematics& kin,
                         const JumpProfile& p, int steps, std::vector<double>* inv_a,
                         std::vector<double>* c_over_a) {
  // Legs left out of the kinematics move like their pair partner (JumpSetup::mirror_mask).
  const std::array<bool, kLegs> mask = setup.mirror_mask();
  std::array<int, kLegs> source{FR, FL, HR, HL};
  if (!mask[FL]) source[FL] = FR, source[HL] = HR;  // sagittal: left legs mirror the right ones
  if (!mask[HR]) source[HR] = FR, source[HL] = FL;  // coronal: hind legs move like the front ones
  FlightIntegral f;
  const double T3 = p.t3 - p.t2, h = T3 / steps;
  inv_a->assign(steps + 1, 0.0);
  c_over_a->assign(steps + 1, 0.0);
  std::array<Eigen::Vector3d, kLegs> q, qd;
  for (int k = 0; k <= steps; ++k) {
    const double t = p.t2 + k * h;
    for (int leg = 0; leg < kLegs; ++leg) {
      kin.swings()[source[leg]].at(t, &q[leg], &qd[leg]);
      // A mirrored left leg has the same joint angles as the right one (abad sign aside).
    }
    const SagittalMomentum sm = setup.pitch_axis ? sagittal_momentum(model, q, qd)
                                                 : axis_momentum(model, setup.plane.axis(), q, qd);
    (*inv_a)[k] = 1.0 / sm.inertia;
    (*c_over_a)[k] = sm.coupling / sm.inertia;
    if (k == 0) {
      f.omega_start_num = sm.coupling;
      f.inertia_start = sm.inertia;
    }
  }
  for (int k = 0; k < steps; ++k) {
    f.inv_inertia += 0.5 * h * ((*inv_a)[k] + (*inv_a)[k + 1]);
    f.coupling_term += 0.5 * h * ((*c_over_a)[k] + (*c_over_a)[k + 1]);
  }
  return f;
}

}  // namespace

std::string apply_flight_momentum(const RobotModel& model, const MotionSpec& motion,
                                  const JumpSetup& setup, const LandingPose& landing,
                                  JumpProfile* profile, int steps, double tolerance) {
  // The take-off rate ω the push must end with solves ω = F(ω), F = the rate the momentum
  // balance asks for given the legs' swing (which starts from the stance joint velocities and
  // so depends on ω). F is nearly affine: secant steps converge in two or three rebuilds even
  // where plain fixed-point steps would diverge (very fast take-offs).
  constexpr int kMaxIterations = 8;
  std::vector<double> inv_a, c_over_a;
  double prev_omega = 0, prev_residual = 0;
  for (int it = 0; it < kMaxIterations; ++it) {
    const JumpKinematics kin(model, setup, *profile, landing, setup.mirror_mask());
    const FlightIntegral f = integrate(model, setup, kin, *profile, steps, &inv_a, &c_over_a);
    const double dtheta = setup.target_plane.theta - profile->waypoints.s2.theta;
    const double L = (dtheta + f.coupling_term) / f.inv_inertia;
    const double omega2 = (L - f.omega_start_num) / f.inertia_start;
    if (std::abs(omega2 - profile->takeoff.omega) < tolerance) {
      // Converged: tabulate ω(t) = (L − C)/A and θ by the trapezoid rule (ends at the target).
      const double h = (profile->t3 - profile->t2) / steps;
      profile->flight_step = h;
      profile->flight_omega.resize(steps + 1);
      profile->flight_theta.resize(steps + 1);
      for (int k = 0; k <= steps; ++k) profile->flight_omega[k] = L * inv_a[k] - c_over_a[k];
      profile->flight_theta[0] = profile->takeoff.pos.theta;
      for (int k = 0; k < steps; ++k)
        profile->flight_theta[k + 1] =
            profile->flight_theta[k] +
            0.5 * h * (profile->flight_omega[k] + profile->flight_omega[k + 1]);
      return {};
    }
    const double current = profile->takeoff.omega, residual = omega2 - current;
    double next = omega2;
    if (it > 0 && std::abs(residual - prev_residual) > 1e-12)
      next = current - residual * (current - prev_omega) / (residual - prev_residual);
    prev_omega = current;
    prev_residual = residual;
    if (!std::isfinite(next)) return "flight momentum iteration diverged";
    JumpWaypoints w = profile->waypoints;
    if (motion.uses_apex()) w.T3 = 0;  // recomputed from the apex
    const std::string err = build_jump_profile(model, motion, setup, w, profile, next);
    if (!err.empty()) return err;
  }
  return "flight momentum iteration did not converge";
}

}  // namespace dlc
