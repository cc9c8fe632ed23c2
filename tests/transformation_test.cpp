// The variable transformation D_opt → force polynomials, checked against physics:
// the forces, fed into an independent RK4 integration of the planar single-rigid-body dynamics,
// must reproduce every waypoint and land on the target; the flight is ballistic; the stance
// impulse obeys the linear momentum theorem.
#include <Eigen/Dense>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <string>
#include <vector>

#include "dlc/jump_kinematics.hpp"
#include "dlc/jump_profile.hpp"
#include "dlc/whole_body.hpp"
#include "test_support.hpp"

namespace {

using dlc::JumpProfile;
using dlc::JumpSetup;
using dlc::JumpWaypoints;
using dlc::StancePhase;

// y = (x, z, θ, vx, vz, ω)
using State = std::array<double, 6>;

struct PairForces {
  double fx_front = 0, fz_front = 0, fx_rear = 0, fz_rear = 0;
};

PairForces forces_at(const StancePhase& ph, double tau) {
  PairForces f;
  if (ph.front_contact) {
    f.fx_front = ph.fx_front(tau);
    f.fz_front = ph.fz_front(tau);
  }
  if (ph.rear_contact) {
    f.fx_rear = ph.fx_rear(tau);
    f.fz_rear = ph.fz_rear(tau);
  }
  return f;
}

// m ẍ = Fx, m z̈ = Fz − m g, Iyy θ̈ = Σ_pairs (r_z f_x − r_x f_z), r = contact − CoM: the feet
// are spheres, the ground pushes at their lowest point, foot_radius below the ground height of
// their centres.
State derivative(const dlc::RobotModel& m, const JumpSetup& setup, const StancePhase& ph,
                 double tau, const State& y) {
  const PairForces f = forces_at(ph, tau);
  const double g0 = setup.terrain.ground_start - m.foot_radius;
  const double torque = (g0 - y[1]) * f.fx_front - (setup.pair_u_front - y[0]) * f.fz_front +
                        (g0 - y[1]) * f.fx_rear - (setup.pair_u_rear - y[0]) * f.fz_rear;
  return {y[3],
          y[4],
          y[5],
          (f.fx_front + f.fx_rear) / m.mass,
          (f.fz_front + f.fz_rear) / m.mass - m.gravity,
          torque / setup.inertia};
}

// Integrates one stance phase from local time a to b with RK4 steps of at most h.
State integrate(const dlc::RobotModel& m, const JumpSetup& setup, const StancePhase& ph, State y,
                double a, double b, double h = 1e-5) {
  const int n = std::max(1, static_cast<int>(std::ceil((b - a) / h)));
  const double dt = (b - a) / n;
  auto axpy = [](const State& y, double s, const State& k) {
    State o;
    for (int i = 0; i < 6; ++i) o[i] = y[i] + s * k[i];
    return o;
  };
  for (int i = 0; i < n; ++i) {
    const double t = a + i * dt;
    const State k1 = derivative(m, setup, ph, t, y);
    const State k2 = derivative(m, setup, ph, t + dt / 2, axpy(y, dt / 2, k1));
    const State k3 = derivative(m, setup, ph, t + dt / 2, axpy(y, dt / 2, k2));
    const State k4 = derivative(m, setup, ph, t + dt, axpy(y, dt, k3));
    for (int j = 0; j < 6; ++j) y[j] += dt / 6 * (k1[j] + 2 * k2[j] + 2 * k3[j] + k4[j]);
  }
  return y;
}

// Flight time from the apex height, derived here: up from z2 to H, down from H to z3.
double apex_flight_time(double z2, double z3, double H, double g) {
  return std::sqrt(2 * (H - z2) / g) + std::sqrt(2 * (H - z3) / g);
}

struct Case {
  std::string motion;
  std::string label;
  JumpWaypoints w;
};

JumpWaypoints make(dlc::PlanarState mid, dlc::PlanarState s1, dlc::PlanarState s2, double T1,
                   double T2, double T3) {
  JumpWaypoints w;
  w.mid = mid;
  w.s1 = s1;
  w.s2 = s2;
  w.T1 = T1;
  w.T2 = T2;
  w.T3 = T3;
  return w;
}

// Hand-made, physically plausible waypoints (a crouch, then a push up and in the jump direction).
std::vector<Case> hand_made_cases() {
  return {
      {"front_jump", "hand-made crouch",
       make({0.01, 0.26, 0.0}, {0.05, 0.24, 0.02}, {0.12, 0.30, -0.10}, 0.20, 0.12, 0.30)},
      {"front_jump", "hand-made lean",
       make({0.03, 0.27, -0.05}, {0.08, 0.25, -0.10}, {0.18, 0.33, -0.25}, 0.30, 0.20, 0.25)},
      {"vertical_jump", "hand-made squat",
       make({0.0, 0.24, 0.0}, {0.0, 0.20, 0.0}, {0.0, 0.33, 0.0}, 0.25, 0.12, 0.0)},
      {"vertical_jump", "hand-made tilted",
       make({0.01, 0.25, 0.03}, {0.02, 0.21, -0.04}, {0.01, 0.34, 0.05}, 0.20, 0.15, 0.0)},
      {"backflip", "hand-made",
       make({0.0, 0.25, -0.05}, {-0.02, 0.22, -0.20}, {-0.08, 0.32, -1.0}, 0.20, 0.15, 0.45)},
      {"two_leg_jump", "hand-made",
       make({0.0, 0.26, -0.05}, {-0.02, 0.25, -0.30}, {-0.05, 0.35, -0.9}, 0.25, 0.15, 0.30)},
  };
}

// Integrates the profile's forces and checks every waypoint and the target to 1e-6.
void check_reproduces_waypoints(const std::string& motion_name, const JumpWaypoints& w,
                                const std::string& label) {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::RobotModel& m = ctx.model;
  const dlc::MotionSpec& motion = ctx.catalogue.get(motion_name);
  const JumpSetup setup = dlc::standard_setup(m, motion.default_target);
  const dlc::Target& target = setup.target;
  JumpProfile p;
  const std::string err = dlc::build_jump_profile(m, motion, setup, w, setup.target_plane, &p);
  INFO(motion_name << " (" << label << ")");
  REQUIRE(err.empty());

  const double g = m.gravity;
  const double T1 = w.T1, T2 = w.T2;
  const double T3 = motion.uses_apex() ? apex_flight_time(w.s2.z, target.z, *target.apex, g) : w.T3;
  CHECK(p.t1 == Approx(T1).margin(1e-12));
  CHECK(p.t2 == Approx(T1 + T2).margin(1e-12));
  CHECK(p.t3 == Approx(T1 + T2 + T3).margin(1e-9));

  // Contact schedule: four feet, then the rear pair, the front pair (rear jump) or all four
  // (vertical jump).
  CHECK(p.phase1.front_contact);
  CHECK(p.phase1.rear_contact);
  CHECK(p.phase2.rear_contact == (motion.schedule != dlc::Schedule::four_then_front));
  CHECK(p.phase2.front_contact == (motion.schedule != dlc::Schedule::four_then_rear));

  const double tol = 1e-6;
  auto check_pose = [&](const State& y, const dlc::PlanarState& s, const char* what) {
    INFO(what << ": integrated (" << y[0] << ", " << y[1] << ", " << y[2] << ") vs (" << s.x << ", "
              << s.z << ", " << s.theta << ")");
    CHECK(std::abs(y[0] - s.x) < tol);
    CHECK(std::abs(y[1] - s.z) < tol);
    CHECK(std::abs(y[2] - s.theta) < tol);
  };

  // Start at rest in the stand pose.
  // (The polynomials are the whole robot's CoM and momentum angle: they start at the standing
  // CoM and, given the target as the landing CoM, end there.)
  State y = {setup.start_com.x, setup.start_com.z, setup.start_com.theta, 0, 0, 0};
  y = integrate(m, setup, p.phase1, y, 0.0, T1 / 2);
  check_pose(y, w.mid, "s(t1/2)");
  y = integrate(m, setup, p.phase1, y, T1 / 2, T1);
  check_pose(y, w.s1, "s(t1)");
  y = integrate(m, setup, p.phase2, y, 0.0, T2);
  check_pose(y, w.s2, "s(t2)");

  // Take-off velocity must be the one of the ballistic arc from s(t2) to the target.
  const double vx = (target.x - w.s2.x) / T3;
  const double vz = (target.z - w.s2.z + 0.5 * g * T3 * T3) / T3;
  const double om = (target.pitch - w.s2.theta) / T3;
  CHECK(std::abs(y[3] - vx) < tol);
  CHECK(std::abs(y[4] - vz) < tol);
  CHECK(std::abs(y[5] - om) < tol);

  // Flight: no force, so ballistic; the landing state is the target.
  const double xl = y[0] + y[3] * T3, zl = y[1] + y[4] * T3 - 0.5 * g * T3 * T3;
  const double thl = y[2] + y[5] * T3;
  CHECK(std::abs(xl - target.x) < tol);
  CHECK(std::abs(zl - target.z) < tol);
  CHECK(std::abs(thl - target.pitch) < tol);
  if (motion.uses_apex()) {
    const double apex = y[1] + y[4] * y[4] / (2 * g);
    CHECK(std::abs(apex - *target.apex) < tol);
  }
  // The profile's own state agrees at the landing instant.
  const dlc::CoMState land = p.state(p.t3);
  CHECK(std::abs(land.pos.x - target.x) < tol);
  CHECK(std::abs(land.pos.z - target.z) < tol);
  CHECK(std::abs(land.pos.theta - target.pitch) < tol);
}

// ∫ f dt over [0, T] by composite Simpson (exact for the cubic and lower force polynomials).
template <class F>
double simpson(F f, double T, int n = 200) {
  const double h = T / n;
  double s = f(0.0) + f(T);
  for (int i = 1; i < n; ++i) s += (i % 2 ? 4 : 2) * f(i * h);
  return s * h / 3;
}

}  // namespace

TEST_CASE("Transformation reproduces the waypoints under independently integrated SRB dynamics",
          "[dynamics]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  // Waypoints found by the planner for every motion of the catalogue ...
  for (const std::string& name : ctx.catalogue.names()) {
    const dlc::Plan& plan = dlc_test::default_plan(name);
    INFO("planned " << name << ": feasible " << plan.feasible);
    REQUIRE(plan.evaluation.transformed);
    check_reproduces_waypoints(name, plan.d_res, "planned");
  }
  // ... and hand-made ones.
  for (const Case& c : hand_made_cases()) {
    REQUIRE(ctx.catalogue.contains(c.motion));
    check_reproduces_waypoints(c.motion, c.w, c.label);
  }
}

TEST_CASE("The vertical jump pushes with both pairs in phase 2", "[dynamics]") {
  const dlc::Plan& plan = dlc_test::default_plan("vertical_jump");
  REQUIRE(plan.evaluation.transformed);
  const StancePhase& b = plan.profile.phase2;
  REQUIRE(b.front_contact);
  REQUIRE(b.rear_contact);
  const double front = simpson([&](double t) { return b.fz_front(t); }, b.T);
  const double rear = simpson([&](double t) { return b.fz_rear(t); }, b.T);
  INFO("phase-2 vertical impulse front " << front << " N s, rear " << rear << " N s");
  // A symmetric vertical jump shares the push between the pairs, not a rear-only push.
  CHECK(front > 0.25 * (front + rear));
  CHECK(rear > 0.25 * (front + rear));
}

TEST_CASE("Flight: ballistic translation, conserved whole-body angular momentum", "[dynamics]") {
  const dlc::Plan& plan = dlc_test::default_plan("front_jump");
  REQUIRE(plan.evaluation.transformed);
  const JumpProfile& p = plan.profile;
  const double g = dlc_test::context().model.gravity;
  REQUIRE(p.t3 > p.t2 + 0.05);
  // Take-off state from the end of the push phase (the stance polynomials), not from the flight.
  const StancePhase& b = p.phase2;
  const double x2 = b.x(b.T), z2 = b.z(b.T);
  const double vx2 = b.x.derivative()(b.T), vz2 = b.z.derivative()(b.T);
  const double w2 = b.theta.derivative()(b.T);
  const double h = 1e-4;
  const dlc::RobotModel& model = dlc_test::context().model;
  const dlc::JumpKinematics kin(model, plan.setup, p, plan.landing, {true, true, true, true},
                                plan.grid_dt);
  REQUIRE(kin.ok());
  // The whole robot's momentum re-derived from the recovered trunk and the joints (not from the
  // plan's own h): constant through the flight while the legs swing and the trunk turns under
  // them; the trunk lands at the target pitch.
  auto whole_body = [&](const dlc::RobotState& s) {
    std::array<Eigen::Vector3d, dlc::kLegs> q, qd;
    for (int leg = 0; leg < dlc::kLegs; ++leg) {
      q[leg] = s.legs[leg].q;
      qd[leg] = s.legs[leg].qd;
    }
    return dlc::centroidal_state(model, s.trunk, q, qd);
  };
  const dlc::CentroidalState at_takeoff = whole_body(kin.nodes(2).front());
  CHECK(at_takeoff.h.y() == Approx(plan.setup.inertia * w2).margin(1e-6));
  CHECK(kin.touchdown().theta == Approx(plan.target.pitch).margin(1e-4));  // the iteration
  double trunk_rate_change = 0;
  for (const dlc::RobotState& s : kin.nodes(2)) {
    const double tau = s.t - p.t2;
    INFO("t = " << s.t);
    const dlc::CentroidalState c = whole_body(s);
    CHECK((c.h - at_takeoff.h).norm() < 1e-6);
    CHECK(c.com.x() == Approx(x2 + vx2 * tau).margin(1e-9));
    CHECK(c.com.z() == Approx(z2 + vz2 * tau - 0.5 * g * tau * tau).margin(1e-9));
    CHECK(c.com_vel.z() == Approx(vz2 - g * tau).margin(1e-7));
    trunk_rate_change = std::max(
        trunk_rate_change, std::abs(s.trunk.omega.y() - kin.nodes(2).front().trunk.omega.y()));
  }
  CHECK(trunk_rate_change > 0.1);  // the legs do turn the trunk (rad/s)
  for (int k = 1; k < 50; ++k) {
    const double t = p.t2 + (p.t3 - p.t2) * k / 50.0, tau = t - p.t2;
    const dlc::CoMState s = p.state(t);
    INFO("t = " << t);
    CHECK(s.vx == Approx(vx2).margin(1e-9));
    CHECK(s.vz == Approx(vz2 - g * tau).margin(1e-9));
    CHECK(s.pos.x == Approx(x2 + vx2 * tau).margin(1e-9));
    CHECK(s.pos.z == Approx(z2 + vz2 * tau - 0.5 * g * tau * tau).margin(1e-9));
    CHECK(s.omega == Approx(w2).margin(1e-9));  // the momentum angle turns at the take-off rate
    // The reported velocities are the derivatives of the reported positions; z̈ = −g, ẍ = 0.
    if (t + h < p.t3) {
      const dlc::CoMState a = p.state(t - h), c = p.state(t + h);
      CHECK((c.pos.x - a.pos.x) / (2 * h) == Approx(s.vx).margin(1e-7));
      CHECK((c.pos.z - a.pos.z) / (2 * h) == Approx(s.vz).margin(1e-7));
      CHECK((c.pos.z - 2 * s.pos.z + a.pos.z) / (h * h) == Approx(-g).margin(1e-3));
      CHECK((c.pos.x - 2 * s.pos.x + a.pos.x) / (h * h) == Approx(0.0).margin(1e-3));
    }
  }
}

TEST_CASE("Stance impulse equals the momentum change plus the weight impulse", "[dynamics]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::RobotModel& m = ctx.model;
  for (const std::string name : {"front_jump", "vertical_jump", "backflip"}) {
    const dlc::Plan& plan = dlc_test::default_plan(name);
    INFO(name);
    REQUIRE(plan.evaluation.transformed);
    const JumpProfile& p = plan.profile;
    const JumpWaypoints& w = plan.d_res;
    double Ix = 0, Iz = 0;
    for (const StancePhase* ph : {&p.phase1, &p.phase2}) {
      Ix += simpson(
          [&](double t) {
            const PairForces f = forces_at(*ph, t);
            return f.fx_front + f.fx_rear;
          },
          ph->T);
      Iz += simpson(
          [&](double t) {
            const PairForces f = forces_at(*ph, t);
            return f.fz_front + f.fz_rear;
          },
          ph->T);
    }
    // Take-off velocity from the waypoints and the landing CoM alone (ballistic flight; the CoM
    // lands where the trunk target puts it in the landing pose).
    const double T3 = p.t3 - p.t2;
    const double vx = (p.landing_com.x - w.s2.x) / T3;
    const double vz = (p.landing_com.z - w.s2.z + 0.5 * m.gravity * T3 * T3) / T3;
    const double t2 = w.T1 + w.T2;
    CHECK(Ix == Approx(m.mass * vx).margin(1e-6));
    CHECK(Iz == Approx(m.mass * vz + m.mass * m.gravity * t2).margin(1e-6));
  }
}

TEST_CASE("Transformation rejects impossible durations and apex heights", "[dynamics]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::RobotModel& m = ctx.model;
  const dlc::MotionSpec& front = ctx.catalogue.get("front_jump");
  const dlc::MotionSpec& vertical = ctx.catalogue.get("vertical_jump");
  const JumpSetup sf = dlc::standard_setup(m, front.default_target);
  const JumpSetup sv = dlc::standard_setup(m, vertical.default_target);
  JumpWaypoints w = hand_made_cases()[0].w;
  JumpProfile p;
  JumpWaypoints bad = w;
  bad.T1 = 0;
  CHECK_FALSE(dlc::build_jump_profile(m, front, sf, bad, sf.target_plane, &p).empty());
  bad = w;
  bad.T3 = -0.1;
  CHECK_FALSE(dlc::build_jump_profile(m, front, sf, bad, sf.target_plane, &p).empty());
  // A take-off above the requested apex cannot fly through it.
  JumpWaypoints high = hand_made_cases()[2].w;
  high.s2.z = *vertical.default_target.apex + 0.05;
  CHECK_FALSE(dlc::build_jump_profile(m, vertical, sv, high, sv.target_plane, &p).empty());
  CHECK(dlc::flight_time_for_apex(0.7, 0.28, 0.6, m.gravity) < 0);
  CHECK(dlc::flight_time_for_apex(0.3, 0.28, 0.6, m.gravity) ==
        Approx(apex_flight_time(0.3, 0.28, 0.6, m.gravity)));
}

TEST_CASE("Stance legs: feet fixed, joint velocities are the derivative of the joint angles",
          "[dynamics][kinematics]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::RobotModel& m = ctx.model;
  const dlc::Plan& plan = dlc_test::default_plan("front_jump");
  REQUIRE(plan.evaluation.transformed);
  const dlc::JumpKinematics kin(m, plan.setup, plan.profile, plan.landing, {true, true, true, true},
                                plan.grid_dt);
  REQUIRE(kin.ok());
  const JumpProfile& p = plan.profile;
  const double h = 1e-6;
  for (int k = 1; k < 40; ++k) {
    const double t = p.t2 * k / 40.0;
    const int phase = p.phase_at(t);
    const dlc::RobotState s = kin.at(t), a = kin.at(t - h, phase), c = kin.at(t + h, phase);
    for (int leg = 0; leg < dlc::kLegs; ++leg) {
      const dlc::LegState& ls = s.legs[leg];
      if (!ls.contact) continue;
      INFO("t = " << t << " leg " << leg);
      // (Between grid nodes the trunk turns with ω interpolated linearly: the joint rates agree
      // with the angles' derivative to that order.)
      const Eigen::Vector3d fd = (c.legs[leg].q - a.legs[leg].q) / (2 * h);
      CHECK((fd - ls.qd).cwiseAbs().maxCoeff() < 1e-3 * std::max(1.0, ls.qd.norm()));
      // Foot on the ground where the stand pose put it; the world foot is the FK of q.
      CHECK(ls.foot.z() == Approx(plan.setup.terrain.ground_start).margin(1e-12));
      const Eigen::Vector3d fk =
          s.trunk.pos + s.trunk.R * (m.hip_location(leg) + dlc::foot_position(m, leg, ls.q));
      CHECK((fk - ls.foot).norm() < 1e-9);
    }
  }
}
