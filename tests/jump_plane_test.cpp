// The jump plane and the terrain: which plane a target resolves to (base, turned, mirrored), the
// geometric facts behind it (the pairs' resultants lie in the plane, the inertia about its axis),
// and what the planner does with platforms and windows — including a window too small to pass,
// which must come back infeasible with the clearance group named.
#include "dlc/jump_plane.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>

#include "dlc/kinematics.hpp"
#include "dlc/planner.hpp"
#include "dlc/whole_body.hpp"
#include "test_support.hpp"

namespace {

constexpr double kPi = 3.14159265358979323846;

dlc::PlaneResolution resolve(const std::string& motion, const dlc::Target& t,
                             std::optional<double> heading = std::nullopt) {
  dlc::PlaneResolution r;
  const std::string err =
      dlc::resolve_jump_plane(dlc_test::context().catalogue.get(motion), t, heading, 0.0, &r);
  INFO(err);
  REQUIRE(err.empty());
  return r;
}

}  // namespace

TEST_CASE(
    "A plane turned beyond the motion's range.turn is refused naming it, unless ranges are off",
    "[plane]") {
  const dlc::MotionSpec& front = dlc_test::context().catalogue.get("front_jump");
  REQUIRE(front.range_turn == Approx(0.35));
  dlc::Target t;
  t.x = 0.4;
  t.y = 0.2;  // heading 0.46 rad
  t.z = 0.28;
  dlc::PlaneResolution r;
  const std::string err = dlc::resolve_jump_plane(front, t, std::nullopt, 0.0, &r);
  CHECK_THAT(err, Catch::Contains("turned 0.46") && Catch::Contains("at most 0.35 rad"));
  // The same with an explicit heading, and a motion documented in its base plane only.
  CHECK_THAT(dlc::resolve_jump_plane(front, t, std::atan2(0.2, 0.4), 0.0, &r),
             Catch::Contains("outside its range"));
  dlc::Target side;
  side.x = 0.05;
  side.y = 0.3;
  side.z = 0.28;
  CHECK_THAT(dlc::resolve_jump_plane(dlc_test::context().catalogue.get("side_jump"), side,
                                     std::nullopt, 0.0, &r),
             Catch::Contains("side_jump's plane, outside its range (at most 0 rad)"));
  // Beyond the range (dlc_plan --beyond-range): the plane through the target, to be planned.
  REQUIRE(dlc::resolve_jump_plane(front, t, std::nullopt, 0.0, &r, false).empty());
  CHECK(r.plane.heading == Approx(std::atan2(0.2, 0.4)));
}

TEST_CASE("Targets resolve to the base, turned or mirrored plane", "[plane]") {
  dlc::Target t;
  t.x = 0.5;
  t.z = 0.28;
  dlc::PlaneResolution r = resolve("front_jump", t);
  CHECK(r.plane.heading == Approx(0.0).margin(1e-12));
  CHECK(r.u == Approx(0.5));
  // A target off the body axis turns the plane through it.
  t.x = 0.5;
  t.y = 0.15;
  r = resolve("front_jump", t);
  CHECK(r.plane.heading == Approx(std::atan2(0.15, 0.5)));
  CHECK(r.u == Approx(std::hypot(0.5, 0.15)));
  // A side jump to the right is the left one mirrored: e_u = −y, u > 0.
  dlc::Target side;
  side.y = -0.3;
  side.z = 0.28;
  r = resolve("side_jump", side);
  CHECK(r.mirrored);
  CHECK(r.plane.heading == Approx(-kPi / 2));
  CHECK(r.u == Approx(0.3));
  // Side flips: roll +2π in e_u = +y (θ = −roll = −2π), the left flip roll −2π mirrored.
  dlc::Target flip;
  flip.z = 0.26;
  flip.roll = 2 * kPi;
  r = resolve("side_flip", flip);
  CHECK_FALSE(r.mirrored);
  CHECK(r.theta == Approx(-2 * kPi));
  flip.roll = -2 * kPi;
  r = resolve("side_flip", flip);
  CHECK(r.mirrored);
  CHECK(r.theta == Approx(-2 * kPi));
}

TEST_CASE("Targets that fit no plane of the motion are refused with the reason", "[plane]") {
  const dlc::MotionSpec& front = dlc_test::context().catalogue.get("front_jump");
  dlc::PlaneResolution r;
  dlc::Target t = front.default_target;
  t.y = 0.2;
  CHECK_THAT(dlc::resolve_jump_plane(front, t, 0.0, 0.0, &r),
             Catch::Matchers::Contains("off the jump plane"));
  t = front.default_target;
  t.roll = 0.3;
  CHECK_THAT(dlc::resolve_jump_plane(front, t, std::nullopt, 0.0, &r),
             Catch::Matchers::Contains("roll"));
  t = front.default_target;
  t.x = 1.5;
  CHECK_THAT(dlc::resolve_jump_plane(front, t, std::nullopt, 0.0, &r),
             Catch::Matchers::Contains("outside the range"));
  // Without range enforcement the same target is accepted (the planner judges it).
  CHECK(dlc::resolve_jump_plane(front, t, std::nullopt, 0.0, &r, false).empty());
}

TEST_CASE("Each pair's resultant lies in the jump plane, a plane outside the feet is refused",
          "[plane]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  for (double heading : {0.0, 0.3, -0.4, kPi / 2, -kPi / 2, 1.2}) {
    INFO("heading " << heading);
    const dlc::JumpSetup s = dlc::stand_setup(m, dlc::JumpPlane{heading});
    for (bool front : {true, false}) {
      double n = 0, share = 0;
      for (int leg = 0; leg < dlc::kLegs; ++leg) {
        if (s.leading[leg] != front) continue;
        n += s.share[leg] * s.plane.n_of(s.feet[leg]);
        share += s.share[leg];
        CHECK(s.share[leg] >= 0.0);
      }
      CHECK(share == Approx(1.0));
      // Through the CoM's parallel of the plane: no moment out of the plane.
      CHECK(n == Approx(s.com_normal).margin(1e-12));
    }
    CHECK(s.pair_u_front > s.pair_u_rear);
  }
  // The standing robot's composite inertia about the plane axis: about pitch the paper's 0.26
  // kg·m² to 1 %; about roll several times the trunk's own (the legs stand out to the sides).
  CHECK(dlc::stand_setup(m, dlc::JumpPlane{0.0}).inertia == Approx(0.26).epsilon(0.01));
  const double roll = dlc::stand_setup(m, dlc::JumpPlane{kPi / 2}).inertia;
  CHECK(roll > 3 * m.links[0].inertia(0, 0));
  // Only a turned plane gets the composite inertia tensor and the push inertias (the base planes
  // and the yaw axis keep the planar model unchanged).
  for (double heading : {0.0, kPi / 2, -kPi / 2, kPi})
    CHECK_FALSE(dlc::stand_setup(m, dlc::JumpPlane{heading}).turned);
  dlc::JumpPlane yaw;
  yaw.vertical_axis = true;
  CHECK_FALSE(dlc::stand_setup(m, yaw).turned);
  for (double heading : {0.3, -0.4, 1.2, kPi - 0.3}) {
    INFO("heading " << heading);
    const dlc::JumpSetup t = dlc::stand_setup(m, dlc::JumpPlane{heading});
    REQUIRE(t.turned);
    const Eigen::Vector3d a = t.plane.axis();
    // The tensor's quadratic form about a is the stance inertia about a; it is symmetric.
    CHECK(a.dot(t.body_inertia * a) == Approx(t.inertia).epsilon(1e-12));
    CHECK((t.body_inertia - t.body_inertia.transpose()).norm() < 1e-15);
    CHECK(t.body_inertia(0, 0) == Approx(roll).epsilon(1e-12));
    // The pairs' foot lines run along the body's y axis (|ψ| < 45°) or x axis: the push turns the
    // body with the composite pitch or roll inertia (the cross terms vanish by symmetry, up to the
    // small fore-aft asymmetry of the legs).
    const bool across = std::abs(std::cos(heading)) > std::sqrt(0.5);
    const double principal = across ? t.body_inertia(1, 1) : t.body_inertia(0, 0);
    CHECK(t.push_inertia_front == Approx(principal).epsilon(0.02));
    CHECK(t.push_inertia_rear == Approx(principal).epsilon(0.02));
  }
  // At 45° the plane passes outside the front feet.
  CHECK_THROWS_WITH(dlc::stand_setup(m, dlc::JumpPlane{kPi / 4}),
                    Catch::Matchers::Contains("cannot push in the plane"));
}

TEST_CASE("A window too small to pass is infeasible with the clearance group named",
          "[plane][planner]") {
  dlc::JumpRequest request = dlc::default_request(dlc_test::context().catalogue.get("front_jump"));
  // A 0.1 m opening at 0.45–0.55 m, where a 0.1 m-high body with legs cannot fit.
  request.terrain.obstacles = {{0.28, 0.33, 0.55, 2.0}, {0.28, 0.33, -0.1, 0.45}};
  dlc::PlannerParameters params;
  params.seed = 3;
  params.de.max_generations = 60;
  const dlc::Plan p =
      dlc::plan_jump(dlc_test::context(), "front_jump", request, params, &dlc_test::pool());
  CHECK_FALSE(p.feasible);
  CHECK(p.violated_group == static_cast<int>(dlc::ConstraintGroup::flight));
  CHECK(p.evaluation.violation[4] > 0);
}

TEST_CASE("The window jump passes its window, and not a slot too small for the body",
          "[plane][planner]") {
  const dlc::MotionSpec& window = dlc_test::context().catalogue.get("window_jump");
  REQUIRE(window.settings.swing_hold > 0);
  REQUIRE(window.default_obstacles.size() == 2);
  const dlc::JumpRequest request = dlc::default_request(window);
  dlc::PlannerParameters params;
  params.seed = 1;
  const dlc::Plan p =
      dlc::plan_jump(dlc_test::context(), "window_jump", request, params, &dlc_test::pool());
  CHECK(p.feasible);
  CHECK(p.evaluation.violation[4] == 0.0);
  // The legs fold to the motion's own swing.pose (tighter than the robot's tuck pose) and hold
  // it; without one they fold to the robot's tuck_joints.
  REQUIRE(window.settings.swing_pose);
  const Eigen::Vector3d pose((*window.settings.swing_pose)[0], (*window.settings.swing_pose)[1],
                             (*window.settings.swing_pose)[2]);
  const dlc::RobotModel& model = dlc_test::context().model;
  CHECK((pose - model.tuck_joints).norm() > 0.1);
  const dlc::JumpKinematics kin(model, p.setup, p.profile, p.landing);
  for (int leg = 0; leg < dlc::kLegs; ++leg) {
    const dlc::LegSwing& sw = kin.swings()[leg];
    CHECK((sw.q_tuck - pose).norm() < 1e-12);
    const double mid_hold = sw.t_liftoff + sw.tuck_duration + 0.5 * sw.hold_duration;
    CHECK((kin.at(mid_hold).legs[leg].q - pose).norm() < 1e-12);
  }
  dlc::JumpSetup robot_tuck = p.setup;
  robot_tuck.motion.swing_pose.reset();
  const dlc::JumpKinematics plain(model, robot_tuck, p.profile, p.landing);
  CHECK((plain.swings()[0].q_tuck - model.tuck_joints).norm() < 1e-12);
  // The same jump through a 0.1 m slot in that wall: the 0.1 m body with its legs cannot fit.
  dlc::JumpRequest slot = request;
  const dlc::Interval wall = window.default_obstacles[0][0];  // its u
  slot.terrain.obstacles = {{wall.min, wall.max, -0.1, 0.35}, {wall.min, wall.max, 0.45, 1.5}};
  const dlc::Plan q =
      dlc::plan_jump(dlc_test::context(), "window_jump", slot, params, &dlc_test::pool());
  CHECK_FALSE(q.feasible);
  INFO("slot plan violations " << q.evaluation.violation[0] << ", " << q.evaluation.violation[1]
                               << ", " << q.evaluation.violation[2] << ", "
                               << q.evaluation.violation[3] << ", " << q.evaluation.violation[4]
                               << " after " << q.stats.generations << " generations");
  CHECK(q.violated_group == static_cast<int>(dlc::ConstraintGroup::flight));
}

TEST_CASE("A desk jump lands on the desk, feet past its edge", "[plane][planner]") {
  const dlc::MotionSpec& desk = dlc_test::context().catalogue.get("desk_jump");
  const dlc::JumpRequest request = dlc::default_request(desk);
  REQUIRE(request.terrain.edge);
  dlc::PlannerParameters params;
  params.seed = 2;
  params.de.max_generations = 600;
  const dlc::Plan p =
      dlc::plan_jump(dlc_test::context(), "desk_jump", request, params, &dlc_test::pool());
  REQUIRE(p.feasible);
  CHECK(p.landing.reachable);
  CHECK(p.target.z == Approx(request.terrain.ground_land + desk.default_target.z));
  // The trunk touches down above the desk by the catalogue's landing height.
  const dlc::JumpKinematics kin(dlc_test::context().model, p.setup, p.profile, p.landing,
                                {true, true, true, true}, p.grid_dt);
  REQUIRE(kin.ok());
  CHECK(kin.touchdown().trunk.pos.z() - p.setup.terrain.ground_land ==
        Approx(desk.default_target.z).margin(1e-5));
}

TEST_CASE("The trunk recovery inverts the whole robot's centroidal state", "[plane]") {
  // For a trunk state and joint motion, c, ċ and h are computed forward; recover_trunk must give
  // back the trunk from them, in flight and with stance feet (whose joint rates then follow from
  // the feet staying put), and the sagittal mirror shortcut must agree with all four legs.
  const dlc::RobotModel& m = dlc_test::context().model;
  dlc::TrunkState trunk;
  trunk.pos = {0.1, 0.0, 0.3};
  trunk.R = dlc::pitch_rotation(-0.4);
  trunk.vel = {1.2, 0.0, 0.8};
  trunk.omega = {0.0, -3.0, 0.0};
  std::array<Eigen::Vector3d, dlc::kLegs> q, qd;
  q.fill(Eigen::Vector3d(0.0, -0.9, 1.7));
  qd.fill(Eigen::Vector3d(0.0, 8.0, -15.0));
  for (bool stance_rear : {false, true}) {
    INFO((stance_rear ? "rear feet on the ground" : "flight"));
    dlc::RecoveryInput in;
    in.R = trunk.R;
    for (int leg : {dlc::HR, dlc::HL}) {
      if (!stance_rear) continue;
      in.stance[leg] = true;
      const Eigen::Vector3d f = m.hip_location(leg) + dlc::foot_position(m, leg, q[leg]);
      in.feet[leg] = trunk.pos + trunk.R * f;
      // The foot stays put: J q̇ = −(v_b + ω_b × f) in the trunk frame.
      const Eigen::Vector3d v_b = trunk.R.transpose() * trunk.vel;
      const Eigen::Vector3d w_b = trunk.R.transpose() * trunk.omega;
      qd[leg] = dlc::foot_jacobian(m, leg, q[leg]).inverse() * (-(v_b + w_b.cross(f)));
    }
    const dlc::CentroidalState c = dlc::centroidal_state(m, trunk, q, qd);
    in.com = c.com;
    in.com_vel = c.com_vel;
    in.h = c.h;
    in.q = q;
    in.qd = qd;
    in.trunk_guess = trunk.pos + Eigen::Vector3d(0.01, 0.0, -0.01);
    for (bool mirror : {false, true}) {
      in.sagittal_mirror = mirror;
      const dlc::RecoveryResult r = dlc::recover_trunk(m, in);
      REQUIRE(r.ok);
      CHECK((r.trunk.pos - trunk.pos).norm() < 1e-9);
      CHECK((r.trunk.vel - trunk.vel).norm() < 1e-9);
      CHECK((r.trunk.omega - trunk.omega).norm() < 1e-9);
      for (int leg = 0; leg < dlc::kLegs; ++leg) CHECK((r.qd[leg] - qd[leg]).norm() < 1e-8);
    }
  }
}

TEST_CASE("landing_foot_spread puts the landing feet further out to the side", "[plane]") {
  const dlc::RobotModel& model = dlc_test::context().model;
  dlc::MotionSpec flip = dlc_test::context().catalogue.get("side_flip");
  const dlc::JumpRequest request = dlc::default_request(flip);
  dlc::JumpSetup setup;
  REQUIRE(dlc::make_jump_setup(model, flip, request, &setup).empty());
  // Lateral distance of each landing foot from the touchdown CoM, body frame (the flip lands
  // level).
  auto lateral = [&](const dlc::MotionSpec& m) {
    const dlc::LandingPose pose = dlc::compute_landing_pose(model, m, setup, 0.0);
    REQUIRE(pose.reachable);
    std::array<double, dlc::kLegs> y{};
    for (int leg = 0; leg < dlc::kLegs; ++leg)
      y[leg] = (model.hip_location(leg) + dlc::foot_position(model, leg, pose.q[leg])).y();
    return y;
  };
  REQUIRE(flip.landing_foot_spread > 0.0);
  const auto wide = lateral(flip);
  flip.landing_foot_spread = 0.0;
  const auto under = lateral(flip);
  for (int leg = 0; leg < dlc::kLegs; ++leg) {
    CHECK(std::abs(under[leg]) == Approx(0.115).margin(2e-3));  // under the hip
    CHECK(dlc::side_sign(leg) * (wide[leg] - under[leg]) ==
          Approx(dlc_test::context().catalogue.get("side_flip").landing_foot_spread).margin(1e-6));
  }
}
