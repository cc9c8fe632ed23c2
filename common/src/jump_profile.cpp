#include "dlc/jump_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dlc/kinematics.hpp"
#include "dlc/motion_kind.hpp"
#include "dlc/whole_body.hpp"
#include "dlc_types/legs.hpp"

// Derivation (sagittal plane, θ positive nose-down, lever arm r = foot − CoM). (x, z) is the whole
// robot's CoM and θ its momentum angle, Iyy θ̇ = h_y with Iyy the standing robot's composite pitch
// inertia (JumpSetup::inertia), so these are the whole robot's centroidal laws, not a rigid body's:
//   m ẍ = Fx,  m z̈ = Fz − m g,  Iyy θ̈ = ḣ_y = Σ (r_z f_x − r_x f_z).
//
// Phase 1, four feet, τ ∈ [0, T1], start at rest. Fx (shared equally by all feet, assumption 3),
// Fz = Fz_front + Fz_rear, each linear: F = a0 + a1 τ.
//   x(τ) = x0 + (a0 τ²/2 + a1 τ³/6)/m: x(T1/2) and x(T1) give a 2×2 system in (a0, a1) whose
//   determinant (T1/2)² T1² (T1 − T1/2) / 12 never vanishes. Same for z with Fz − m g.
//   With x(τ), z(τ) known, Iyy θ̈ = (ḡ − z) Fx − (x_r − x) Fz − (x_f − x_r) Fz_front, linear in the
//   two coefficients of Fz_front: θ(T1/2), θ(T1) give the same 2×2 system again.
//
// Flight, duration T3: ballistic, so the take-off velocity is fixed by s(t2) and the target s(t3):
//   v(t2) = ((x3 − x2)/T3, (z3 − z2 + g T3²/2)/T3, (θ3 − θ2)/T3).
//
// Phase 2, one pair at (x_c, g_c) — the rear pair, or the front pair for a rear jump —
//   τ ∈ [0, T2]: Fx, Fz quadratic. Position and velocity at T2 give
//   2 equations for 3 coefficients: F = P + λ N with P the b2 = 0 particular solution and
//   N(τ) = τ² − T2 τ + T2²/6, whose double integral M and its derivative vanish at T2
//   (M(0)=Ṁ(0)=0). Then x = x_P + λ M/m, z = z_P + μ M/m and Iyy θ̈ = (g_c − z)Fx − (x_c − x)Fz = A
//   + λ[(g_c − z_P) N + M Pz/m] + μ[−(x_c − x_P) N − M Px/m]
//   + λμ[−M N/m + M N/m]: the bilinear term cancels because x and z share the same M, so θ(T2) and
//   θ̇(T2) give a 2×2 *linear* system in (λ, μ). It is singular only for degenerate geometry; then
//   the transformation does not exist and the candidate is infeasible.
//   In a turned plane the moment about the pair's foot line l is the pair's own, so this phase
//   uses the inertia (aᵀ I l)/(a·l) (JumpSetup::push_inertia_*) for Iyy; the system is the same.
//
// Phase 2, four feet (vertical jump): there are 9 coefficients and 6 conditions. Rule: Fx and Fz
// take
//   the minimum-L2-norm profile (λ = −⟨P, N⟩/⟨N, N⟩), the pairs share Fx equally, and the
//   front/rear split Fz_front = Fz/2 + δ, Fz_rear = Fz/2 − δ with δ linear is fixed by θ(T2),
//   θ̇(T2): a 2×2 system like phase 1's. Both pairs push to the end, so the robot uses all four
//   legs' force.

namespace dlc {
namespace {

constexpr double kSingular = 1e-12;

struct Solve2 {
  bool ok = false;
  double a = 0, b = 0;
};
// [m00 m01; m10 m11] (a, b) = (r0, r1)
Solve2 solve2(double m00, double m01, double m10, double m11, double r0, double r1) {
  const double det = m00 * m11 - m01 * m10;
  const double scale = std::abs(m00 * m11) + std::abs(m01 * m10);
  if (!(std::abs(det) > kSingular * std::max(scale, 1e-300))) return {};
  return {true, (r0 * m11 - m01 * r1) / det, (m00 * r1 - r0 * m10) / det};
}

// Position polynomial p0 + v0 τ + (∫∫ F)/m for a force polynomial F and an offset acceleration.
Polynomial integrate_motion(const Polynomial& accel, double p0, double v0) {
  return accel.integral(v0).integral(p0);
}

// Phase-1-type fit: find a linear force c0 + c1 τ so that p(τ) = base(τ) + k ∫∫(c0 + c1 τ) hits
// p(T/2) = pa and p(T) = pb. Returns the force polynomial (without k).
bool fit_linear(const Polynomial& base, double k, double T, double pa, double pb,
                Polynomial* force) {
  const double ta = 0.5 * T, tb = T;
  Solve2 s = solve2(k * ta * ta / 2, k * ta * ta * ta / 6, k * tb * tb / 2, k * tb * tb * tb / 6,
                    pa - base(ta), pb - base(tb));
  if (!s.ok) return false;
  *force = Polynomial{s.a, s.b};
  return true;
}

// Quadratic force on a phase of duration T with end position and velocity conditions: particular
// solution with zero τ² coefficient. p(τ) = p0 + v0 τ + (∫∫F)/m + offset τ²/2.
bool fit_quadratic_particular(double m, double T, double p0, double v0, double offset_acc,
                              double pT, double vT, Polynomial* force) {
  // p(T) = p0 + v0 T + offset T²/2 + (b0 T²/2 + b1 T³/6)/m ; v(T) = v0 + offset T + (b0 T + b1
  // T²/2)/m
  Solve2 s =
      solve2(T * T / 2, T * T * T / 6, T, T * T / 2,
             m * (pT - p0 - v0 * T - offset_acc * T * T / 2), m * (vT - v0 - offset_acc * T));
  if (!s.ok) return false;
  *force = Polynomial{s.a, s.b};
  return true;
}

double inner_product(const Polynomial& a, const Polynomial& b, double T) {
  const Polynomial p = (a * b).integral();
  return p(T);
}

// The take-off state that flies from s(t2) to the landing CoM in T3 (every schedule): ballistic
// CoM; the momentum rate as given, or first guessed from the trunk's target angle.
CoMState ballistic_takeoff(const PlanarState& s2, const PlanarState& landing_com,
                           double target_theta, double T3, double g, double takeoff_omega) {
  CoMState to;
  to.pos = s2;
  to.vx = (landing_com.x - s2.x) / T3;
  to.vz = (landing_com.z - s2.z + 0.5 * g * T3 * T3) / T3;
  to.omega = std::isnan(takeoff_omega) ? (target_theta - s2.theta) / T3 : takeoff_omega;
  return to;
}

// The weight of N that gives P + λN the least L2 norm on [0, T] (phase 2 with four feet).
double min_norm_weight(const Polynomial& P, const Polynomial& N, double T) {
  return -inner_product(P, N, T) / inner_product(N, N, T);
}

// Phase 1 translation, shared by every schedule: from rest at s0, linear total forces Fx, Fz
// through the waypoints x, z at T1/2 and T1. Empty string on success.
std::string fit_phase1_translation(double m, double g, double T1, const PlanarState& s0,
                                   const JumpWaypoints& w, Polynomial* fx, Polynomial* fz,
                                   Polynomial* x, Polynomial* z) {
  if (!fit_linear(Polynomial::constant(s0.x), 1.0 / m, T1, w.mid.x, w.s1.x, fx))
    return "phase-1 x system singular";
  // z(τ) = z0 − g τ²/2 + (∫∫Fz)/m
  if (!fit_linear(Polynomial{s0.z, 0.0, -0.5 * g}, 1.0 / m, T1, w.mid.z, w.s1.z, fz))
    return "phase-1 z system singular";
  *x = integrate_motion(*fx * (1.0 / m), s0.x, 0.0);
  *z = integrate_motion(*fz * (1.0 / m) - Polynomial::constant(g), s0.z, 0.0);
  return {};
}

}  // namespace

std::array<double, 12> JumpWaypoints::to_array() const {
  return {mid.x, mid.z, mid.theta, s1.x, s1.z, s1.theta, s2.x, s2.z, s2.theta, T1, T2, T3};
}

JumpWaypoints JumpWaypoints::from_array(const std::array<double, 12>& d) {
  JumpWaypoints w;
  w.mid = {d[0], d[1], d[2]};
  w.s1 = {d[3], d[4], d[5]};
  w.s2 = {d[6], d[7], d[8]};
  w.T1 = d[9];
  w.T2 = d[10];
  w.T3 = d[11];
  return w;
}

JumpSetup stand_setup(const RobotModel& model, const JumpPlane& plane, const Terrain& terrain) {
  JumpSetup s;
  s.plane = plane;
  s.terrain = terrain;
  // Stand pose feet relative to the CoM: hip location + leg FK of the stand joints.
  std::array<double, kLegs> u{}, n{};
  double stand_height = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Vector3d rel =
        model.hip_location(leg) + foot_position(model, leg, model.stand_joints);
    stand_height = -rel.z();
    s.feet[leg] = Eigen::Vector3d(rel.x(), rel.y(), terrain.ground_start);
    s.contacts[leg] = s.feet[leg] - Eigen::Vector3d(0.0, 0.0, model.foot_radius);
    u[leg] = plane.u_of(s.feet[leg]);
    n[leg] = plane.n_of(s.feet[leg]);
  }
  s.contact_height = terrain.ground_start - model.foot_radius;
  s.start = {0.0, terrain.ground_start + stand_height, 0.0};
  // The whole robot's CoM in the stand (trunk level at the origin, every leg at stand_joints).
  std::array<Eigen::Vector3d, kLegs> q, qd;
  q.fill(model.stand_joints);
  qd.fill(Eigen::Vector3d::Zero());
  s.stand_com_offset = com_offset(model, q);
  const Eigen::Vector3d com0 = Eigen::Vector3d(0.0, 0.0, s.start.z) + s.stand_com_offset;
  s.start_com = {plane.u_of(com0), com0.z(), 0.0};
  s.com_normal = plane.n_of(com0);
  // The two feet with the largest u form the front (leading) pair.
  std::array<int, kLegs> order{0, 1, 2, 3};
  std::sort(order.begin(), order.end(), [&](int a, int b) { return u[a] > u[b]; });
  s.leading[order[0]] = s.leading[order[1]] = true;
  for (int pair = 0; pair < 2; ++pair) {
    const int i = order[2 * pair], j = order[2 * pair + 1];
    // Shares w_i + w_j = 1 with w_i n_i + w_j n_j = n_c: the resultant passes through the CoM's
    // parallel of the plane, so it turns the robot about a alone.
    const double ni = n[i] - s.com_normal, nj = n[j] - s.com_normal;
    if (ni * nj > 0 || std::abs(ni - nj) < 1e-9)
      throw std::invalid_argument(std::string("a jump plane of heading ") +
                                  std::to_string(plane.heading) + " rad passes outside the " +
                                  types::leg_name(i) + "/" + types::leg_name(j) +
                                  " feet, so that pair cannot push in the plane");
    s.share[i] = nj / (nj - ni);
    s.share[j] = 1.0 - s.share[i];
    (pair == 0 ? s.pair_u_front : s.pair_u_rear) = s.share[i] * u[i] + s.share[j] * u[j];
  }
  const Eigen::Vector3d a = plane.axis();
  // The composite inertia of the standing robot (joints locked), trunk frame = world frame here:
  // I_p = aᵀ A a is the momentum angle's inertia about the plane axis.
  s.body_inertia = locked_inertia(model, q);
  s.inertia = a.dot(s.body_inertia * a);
  s.turned = !plane.vertical_axis && std::abs(a.x()) < 1.0 - 1e-9 && std::abs(a.y()) < 1.0 - 1e-9;
  if (s.turned) {
    const Eigen::Matrix3d& I = s.body_inertia;
    for (int pair = 0; pair < 2; ++pair) {
      const Eigen::Vector3d l =
          (s.feet[order[2 * pair]] - s.feet[order[2 * pair + 1]]).normalized();
      const double push = std::abs(a.dot(l)) > 1e-3 ? a.dot(I * l) / a.dot(l) : s.inertia;
      (pair == 0 ? s.push_inertia_front : s.push_inertia_rear) = push;
    }
  }
  s.target_plane = s.start;
  return s;
}

std::array<bool, kLegs> JumpSetup::mirror_mask() const {
  // A yaw spin pushes each foot tangentially: no two legs move alike.
  if (plane.vertical_axis) return {true, true, true, true};
  const double c = std::cos(plane.heading), s = std::sin(plane.heading);
  if (std::abs(s) < 1e-9) return {true, false, true, false};  // FR stands for FL, HR for HL
  if (std::abs(c) < 1e-9) return {true, true, false, false};  // FR for HR, FL for HL
  return {true, true, true, true};
}

std::string check_motion_for_robot(const RobotModel& model, const MotionSpec& motion) {
  const std::optional<std::array<double, 3>>& pose = motion.settings.swing_pose;
  if (!pose) return {};
  for (int j = 0; j < 3; ++j) {
    const double q = (*pose)[j];
    if (q >= model.joint_min[j] && q <= model.joint_max[j]) continue;
    char msg[160];
    std::snprintf(msg, sizeof msg, "%s %g rad is outside the joint range [%g, %g] of %s",
                  types::joint_type_name(j), q, model.joint_min[j], model.joint_max[j],
                  model.name.c_str());
    return "'motions." + motion.name + ".swing.pose' " + msg;
  }
  return {};
}

std::string make_jump_setup(const RobotModel& model, const MotionSpec& motion,
                            const JumpRequest& request, JumpSetup* out) {
  if (std::string e = request.terrain.validate(); !e.empty()) return e;
  PlaneResolution r;
  if (std::string e = resolve_jump_plane(motion, request.target, request.heading,
                                         request.terrain.ground_land, &r, request.enforce_ranges);
      !e.empty())
    return e;
  try {
    *out = stand_setup(model, r.plane, request.terrain);
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  out->base_plane = motion.plane;
  out->motion = motion.settings;
  out->mirrored = r.mirrored;
  out->target = request.target;
  out->target_plane = {r.u, r.z, r.theta};
  Terrain& t = out->terrain;
  if (t.edge) {
    // The landing ground is on the target's side of the edge; the start feet on the other.
    t.land_side = r.u >= *t.edge ? 1 : -1;
    for (int leg = 0; leg < kLegs; ++leg)
      if (t.land_side * (out->plane.u_of(out->feet[leg]) - *t.edge) >= 0)
        return "terrain: the edge at u = " + std::to_string(*t.edge) +
               " must lie between the start feet and the target";
  }
  return {};
}

JumpRequest default_request(const MotionSpec& motion) {
  JumpRequest r;
  r.target = motion.default_target;
  if (motion.default_ground_land) {
    r.terrain.ground_land = *motion.default_ground_land;
    r.terrain.edge = motion.default_edge;
  }
  r.target.z += r.terrain.ground_land;
  if (r.target.apex) *r.target.apex += r.terrain.ground_land;
  for (const auto& o : motion.default_obstacles)
    r.terrain.obstacles.push_back({o[0].min, o[0].max, o[1].min, o[1].max});
  return r;
}

JumpSetup standard_setup(const RobotModel& model, const Target& target) {
  JumpSetup s = stand_setup(model, JumpPlane{0.0});
  s.target = target;
  s.target_plane = {target.x, target.z, target.pitch};
  return s;
}

double flight_time_for_apex(double z2, double z3, double apex, double g) {
  if (!(apex > z2) || !(apex >= z3)) return -1;
  const double up = std::sqrt(2 * (apex - z2) / g);
  const double down = std::sqrt(2 * (apex - z3) / g);
  return up + down;
}

CoMState JumpProfile::state(double t) const {
  t = std::clamp(t, 0.0, t3);
  if (t < t1) return phase1.state(t);
  if (t < t2) return phase2.state(t - t1);
  // Flight: ballistic CoM; the angular momentum and so Θ̇ are constant.
  const double tau = t - t2;
  CoMState s;
  s.pos = {takeoff.pos.x + takeoff.vx * tau,
           takeoff.pos.z + takeoff.vz * tau - 0.5 * gravity * tau * tau,
           takeoff.pos.theta + takeoff.omega * tau};
  s.vx = takeoff.vx;
  s.vz = takeoff.vz - gravity * tau;
  s.omega = takeoff.omega;
  return s;
}

namespace {

// Yaw spin (plane with a vertical axis, four feet throughout): θ is the body's yaw.
//   Translation as the sagittal four-leg jump: Fx and Fz from the waypoints (phase 1 linear, phase
//   2 quadratic of minimum norm), equal on the left and right feet.
//   Yaw: Izz ψ̈ = τ_z, τ_z made by tangential foot forces κ (e_z × (p_i − c̄)), c̄ the centroid of
//   the feet, so they sum to zero force and, the feet being level, to no roll or pitch moment;
//   τ_z = κ Σ|p_i − c̄|². Phase 1: τ_z linear from ψ(T1/2), ψ(T1) (the 2×2 system of fit_linear);
//   phase 2: τ_z linear from ψ(T2) and the take-off rate ψ̇(T2) (fit_quadratic_particular).
//   Pitch held level: the front/rear split of Fz cancels the pitch moment of Fx and Fz,
//   Fz_front = ((g0 − z) Fx + (x − x_rear) Fz) / (x_front − x_rear).
std::string build_spin_profile(const RobotModel& model, const JumpSetup& setup,
                               const JumpWaypoints& w, const PlanarState& landing_com, double T3,
                               double takeoff_omega, JumpProfile* out) {
  const double m = model.mass, g = model.gravity, I = setup.inertia;
  const double T1 = w.T1, T2 = w.T2;
  const PlanarState& target = setup.target_plane;
  const double xf = setup.pair_u_front, xr = setup.pair_u_rear, g0 = setup.contact_height;
  JumpProfile& p = *out;
  auto level_split = [&](const Polynomial& x, const Polynomial& z, const Polynomial& fx,
                         const Polynomial& fz) {
    return ((Polynomial::constant(g0) - z) * fx + (x - Polynomial::constant(xr)) * fz) *
           (1.0 / (xf - xr));
  };
  // ---- Phase 1.
  StancePhase& a = p.phase1;
  a.t0 = 0;
  a.T = T1;
  a.front_contact = a.rear_contact = true;
  const PlanarState& s0 = setup.start_com;
  Polynomial fx, fz, tau;
  if (std::string e = fit_phase1_translation(m, g, T1, s0, w, &fx, &fz, &a.x, &a.z); !e.empty())
    return e;
  if (!fit_linear(Polynomial::constant(s0.theta), 1.0 / I, T1, w.mid.theta, w.s1.theta, &tau))
    return "phase-1 yaw system singular";
  a.theta = integrate_motion(tau * (1.0 / I), s0.theta, 0.0);
  a.fx_front = fx * 0.5;
  a.fx_rear = fx * 0.5;
  a.fz_front = level_split(a.x, a.z, fx, fz);
  a.fz_rear = fz - a.fz_front;
  a.yaw_torque = tau;
  a.vx = a.x.derivative();
  a.vz = a.z.derivative();
  a.omega = a.theta.derivative();
  const double x1 = a.x(T1), z1 = a.z(T1), th1 = a.theta(T1);
  const double vx1 = a.vx(T1), vz1 = a.vz(T1), w1 = a.omega(T1);
  // ---- Flight.
  CoMState& to = p.takeoff;
  to = ballistic_takeoff(w.s2, landing_com, target.theta, T3, g, takeoff_omega);
  // ---- Phase 2: four feet, minimum-norm translation forces.
  StancePhase& b = p.phase2;
  b.t0 = T1;
  b.T = T2;
  b.front_contact = b.rear_contact = true;
  Polynomial px, pz, tau2;
  if (!fit_quadratic_particular(m, T2, x1, vx1, 0.0, w.s2.x, to.vx, &px) ||
      !fit_quadratic_particular(m, T2, z1, vz1, -g, w.s2.z, to.vz, &pz))
    return "phase-2 translation system singular";
  if (!fit_quadratic_particular(I, T2, th1, w1, 0.0, w.s2.theta, to.omega, &tau2))
    return "phase-2 yaw system singular";
  const Polynomial N{T2 * T2 / 6, -T2, 1.0};
  const Polynomial M = N.integral().integral();
  const double lambda = min_norm_weight(px, N, T2), mu = min_norm_weight(pz, N, T2);
  const Polynomial fx2 = px + N * lambda, fz2 = pz + N * mu;
  b.x = integrate_motion(px * (1.0 / m), x1, vx1) + M * (lambda / m);
  b.z = integrate_motion(pz * (1.0 / m) - Polynomial::constant(g), z1, vz1) + M * (mu / m);
  b.theta = integrate_motion(tau2 * (1.0 / I), th1, w1);
  b.fx_front = fx2 * 0.5;
  b.fx_rear = fx2 * 0.5;
  b.fz_front = level_split(b.x, b.z, fx2, fz2);
  b.fz_rear = fz2 - b.fz_front;
  b.yaw_torque = tau2;
  b.vx = b.x.derivative();
  b.vz = b.z.derivative();
  b.omega = b.theta.derivative();
  return {};
}

}  // namespace

std::string build_jump_profile(const RobotModel& model, const MotionSpec& motion,
                               const JumpSetup& setup, const JumpWaypoints& w,
                               const PlanarState& landing_com, JumpProfile* out,
                               double takeoff_omega) {
  const double m = model.mass, g = model.gravity, I = setup.inertia;
  const double T1 = w.T1, T2 = w.T2;
  double T3 = w.T3;
  if (!(T1 > 0 && T2 > 0)) return "non-positive phase duration";
  const Target& world_target = setup.target;
  const PlanarState& target = setup.target_plane;
  if (motion.uses_apex()) {
    T3 = flight_time_for_apex(w.s2.z, landing_com.z, world_target.apex.value_or(0.0), g);
    if (T3 <= 0) return "apex below the take-off height";
  }
  if (!(T3 > 0)) return "non-positive flight duration";

  JumpProfile& p = *out;
  p.gravity = g;
  p.waypoints = w;
  p.landing_com = landing_com;
  p.waypoints.T3 = T3;
  p.t1 = T1;
  p.t2 = T1 + T2;
  p.t3 = T1 + T2 + T3;
  if (setup.plane.vertical_axis)
    return build_spin_profile(model, setup, w, landing_com, T3, takeoff_omega, out);

  const double xf = setup.pair_u_front, xr = setup.pair_u_rear, g0 = setup.contact_height;
  // ---- Phase 1: four feet, start at rest.
  StancePhase& a = p.phase1;
  a.t0 = 0;
  a.T = T1;
  a.front_contact = a.rear_contact = true;
  const PlanarState& s0 = setup.start_com;
  Polynomial fx, fz, fz_front;
  if (std::string e = fit_phase1_translation(m, g, T1, s0, w, &fx, &fz, &a.x, &a.z); !e.empty())
    return e;
  {
    // Iyy θ̈ = (g0 − z) Fx − (xr − x) Fz − (xf − xr) Fz_front
    const Polynomial known =
        ((Polynomial::constant(g0) - a.z) * fx - (Polynomial::constant(xr) - a.x) * fz) * (1.0 / I);
    const Polynomial theta_base = integrate_motion(known, s0.theta, 0.0);
    if (!fit_linear(theta_base, -(xf - xr) / I, T1, w.mid.theta, w.s1.theta, &fz_front))
      return "phase-1 pitch system singular";
    a.theta = theta_base - integrate_motion(fz_front * ((xf - xr) / I), 0.0, 0.0);
  }
  a.vx = a.x.derivative();
  a.vz = a.z.derivative();
  a.omega = a.theta.derivative();
  a.fx_front = fx * 0.5;
  a.fx_rear = fx * 0.5;
  a.fz_front = fz_front;
  a.fz_rear = fz - fz_front;

  const double x1 = a.x(T1), z1 = a.z(T1), th1 = a.theta(T1);
  const double vx1 = a.vx(T1), vz1 = a.vz(T1), w1 = a.omega(T1);

  // ---- Flight: take-off velocity from the ballistic arc to the target.
  CoMState& to = p.takeoff;
  to = ballistic_takeoff(w.s2, landing_com, target.theta, T3, g, takeoff_omega);

  // ---- Phase 2.
  StancePhase& b = p.phase2;
  b.t0 = T1;
  b.T = T2;
  Polynomial px, pz;
  if (!fit_quadratic_particular(m, T2, x1, vx1, 0.0, w.s2.x, to.vx, &px) ||
      !fit_quadratic_particular(m, T2, z1, vz1, -g, w.s2.z, to.vz, &pz))
    return "phase-2 translation system singular";
  const Polynomial N{T2 * T2 / 6, -T2, 1.0};
  const Polynomial M = N.integral().integral();
  const Polynomial xP = integrate_motion(px * (1.0 / m), x1, vx1);
  const Polynomial zP = integrate_motion(pz * (1.0 / m) - Polynomial::constant(g), z1, vz1);

  const ContactMode push_mode = schedule_info(motion.schedule).push_mode;
  if (push_mode != ContactMode::four_feet) {
    // One pair pushes last: the rear pair (front jump, flips) or the front pair (rear jump).
    const bool front_pushes = push_mode == ContactMode::front_pair;
    b.front_contact = front_pushes;
    b.rear_contact = !front_pushes;
    const double xc = front_pushes ? xf : xr, gc = g0;
    // A turned plane's push turns the body with the inertia about a its foot line allows.
    const double Ip =
        setup.turned ? (front_pushes ? setup.push_inertia_front : setup.push_inertia_rear) : I;
    const Polynomial A =
        ((Polynomial::constant(gc) - zP) * px - (Polynomial::constant(xc) - xP) * pz) * (1.0 / Ip);
    const Polynomial B = ((Polynomial::constant(gc) - zP) * N + M * pz * (1.0 / m)) * (1.0 / Ip);
    const Polynomial C = ((xP - Polynomial::constant(xc)) * N - M * px * (1.0 / m)) * (1.0 / Ip);
    const Polynomial thA = integrate_motion(A, th1, w1), thB = integrate_motion(B, 0, 0),
                     thC = integrate_motion(C, 0, 0);
    const Polynomial dA = thA.derivative(), dB = thB.derivative(), dC = thC.derivative();
    Solve2 s = solve2(thB(T2), thC(T2), dB(T2), dC(T2), w.s2.theta - thA(T2), to.omega - dA(T2));
    if (!s.ok) return "phase-2 pitch system singular";
    const double lambda = s.a, mu = s.b;
    (front_pushes ? b.fx_front : b.fx_rear) = px + N * lambda;
    (front_pushes ? b.fz_front : b.fz_rear) = pz + N * mu;
    (front_pushes ? b.fx_rear : b.fx_front) = Polynomial::constant(0.0);
    (front_pushes ? b.fz_rear : b.fz_front) = Polynomial::constant(0.0);
    b.x = xP + M * (lambda / m);
    b.z = zP + M * (mu / m);
    b.theta = thA + thB * lambda + thC * mu;
  } else {
    b.front_contact = b.rear_contact = true;
    const double lambda = min_norm_weight(px, N, T2), mu = min_norm_weight(pz, N, T2);
    const Polynomial fx2 = px + N * lambda, fz2 = pz + N * mu;
    b.x = xP + M * (lambda / m);
    b.z = zP + M * (mu / m);
    // Iyy θ̈ = (g0 − z)Fx − ((xf + xr)/2 − x) Fz − (xf − xr) δ
    const Polynomial known = ((Polynomial::constant(g0) - b.z) * fx2 -
                              (Polynomial::constant(0.5 * (xf + xr)) - b.x) * fz2) *
                             (1.0 / I);
    const Polynomial thK = integrate_motion(known, th1, w1);
    const double k = -(xf - xr) / I;
    // θ(T2) = thK(T2) + k (d0 T²/2 + d1 T³/6), θ̇(T2) = thK'(T2) + k (d0 T + d1 T²/2)
    Solve2 s = solve2(k * T2 * T2 / 2, k * T2 * T2 * T2 / 6, k * T2, k * T2 * T2 / 2,
                      w.s2.theta - thK(T2), to.omega - thK.derivative()(T2));
    if (!s.ok) return "phase-2 pitch split singular";
    const Polynomial delta{s.a, s.b};
    b.theta = thK + integrate_motion(delta * k, 0, 0);
    b.fx_front = fx2 * 0.5;
    b.fx_rear = fx2 * 0.5;
    b.fz_front = fz2 * 0.5 + delta;
    b.fz_rear = fz2 * 0.5 - delta;
  }
  b.vx = b.x.derivative();
  b.vz = b.z.derivative();
  b.omega = b.theta.derivative();
  return {};
}

}  // namespace dlc
