// Each constraint group on its own: a state that satisfies the physical limit gives 0, one that
// breaks it gives a positive violation growing with the excess. Then the priority of the fitness.
#include <catch2/catch.hpp>
#include <cmath>
#include <vector>

#include "dlc/jump_evaluation.hpp"
#include "dlc/jump_problem.hpp"
#include "test_support.hpp"

namespace {

using Eigen::Vector3d;

struct Fixture {
  const dlc::RobotModel& model = dlc_test::context().model;
  dlc::JumpSetup setup = dlc::standard_setup(model, dlc::Target{});
  dlc::ConstraintContext ctx{&model, &setup, {}};
};

// A stance leg in the stand pose, its joints at rest, pushing with the given force.
dlc::LegState standing_leg(const dlc::RobotModel& m, const Vector3d& force) {
  dlc::LegState leg;
  leg.contact = true;
  leg.q = m.stand_joints;
  leg.force = force;
  leg.hip = {0.19, -0.11, 0.28};
  leg.knee = {0.2, -0.11, 0.14};
  leg.foot = {0.18, -0.115, 0.0};
  return leg;
}

}  // namespace

TEST_CASE("group 1: a waypoint that takes the stance feet out of reach is a kinematic violation",
          "[constraints]") {
  // The trunk follows the planned CoM only while the stance legs reach their feet: a take-off
  // 0.6 m above the ground ends the recovery in the push (graded by how far out of reach and how
  // early).
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::MotionSpec& motion = ctx.catalogue.get("front_jump");
  const dlc::Plan& plan = dlc_test::default_plan("front_jump");
  REQUIRE(plan.feasible);
  const dlc::JumpSetup& setup = plan.setup;
  dlc::JumpProblemOptions options;
  options.use_cspace = false;
  const dlc::JumpProblem problem(ctx.model, motion, setup, nullptr, options);
  dlc::JumpWaypoints w = plan.d_res;
  dlc::EvaluationOptions opt;
  const dlc::Evaluation reachable = problem.evaluate(problem.encode(w), opt);
  CHECK(reachable.violation[0] == 0.0);
  w.s2.z = 0.6;
  const dlc::Evaluation far = problem.evaluate(problem.encode(w), opt);
  CHECK(far.violation[0] > 0);
  CHECK(far.violated_group() == 1);
  w.s2.z = 0.8;
  const dlc::Evaluation farther = problem.evaluate(problem.encode(w), opt);
  CHECK(farther.violation[0] > 0);
  CHECK(farther.violated_group() == 1);
}

TEST_CASE("group 2: joint ranges and hip/knee height during stance", "[constraints]") {
  Fixture f;
  dlc::LegState leg = standing_leg(f.model, {0, 0, 20});
  CHECK(dlc::configuration_violation(f.ctx, leg) == 0.0);
  leg.q[2] = f.model.joint_max[2] + 0.1;  // knee over-bent
  const double over = dlc::configuration_violation(f.ctx, leg);
  CHECK(over == Approx(0.1));
  leg.q = f.model.stand_joints;
  leg.knee.z() = 0.01;  // knee 1 cm above the ground, limit 2 cm
  CHECK(dlc::configuration_violation(f.ctx, leg) > 0);
  leg.knee.z() = 0.03;
  CHECK(dlc::configuration_violation(f.ctx, leg) == 0.0);
}

TEST_CASE("group 3: unilateral contact and the friction cone", "[constraints]") {
  Fixture f;
  const double mu = f.model.mu;
  CHECK(dlc::contact_force_violation(f.ctx, standing_leg(f.model, {0, 0, 30})) == 0.0);
  // Inside and on the cone.
  CHECK(dlc::contact_force_violation(f.ctx, standing_leg(f.model, {0.99 * mu * 30, 0, 30})) == 0.0);
  // Outside the cone, in x and in y.
  CHECK(dlc::contact_force_violation(f.ctx, standing_leg(f.model, {1.1 * mu * 30, 0, 30})) > 0);
  CHECK(dlc::contact_force_violation(f.ctx, standing_leg(f.model, {0, 1.1 * mu * 30, 30})) > 0);
  // The ground cannot pull.
  CHECK(dlc::contact_force_violation(f.ctx, standing_leg(f.model, {0, 0, -5})) > 0);
  // A screening margin tightens the cone.
  f.ctx.margin.fraction = 0.05;
  CHECK(dlc::contact_force_violation(f.ctx, standing_leg(f.model, {0.99 * mu * 30, 0, 30})) > 0);
}

TEST_CASE("group 4: joint torque and speed limits", "[constraints]") {
  Fixture f;
  dlc::LegState leg = standing_leg(f.model, {0, 0, 30});
  leg.tau = {1.0, -16.9, 25.9};
  leg.qd = {0.0, 26.9, -26.9};
  CHECK(dlc::actuator_violation(f.ctx, leg) == 0.0);
  leg.tau[2] = -26.5;  // knee over 26 N·m
  const double torque_over = dlc::actuator_violation(f.ctx, leg);
  CHECK(torque_over == Approx(0.5 / 26.0));
  leg.tau[2] = 0;
  leg.qd[1] = 28;  // hip over 27 rad/s
  CHECK(dlc::actuator_violation(f.ctx, leg) == Approx(1.0 / 27.0));
  // A motion's torque_reserve keeps that share of the torque limits free; speeds are unchanged.
  leg.qd[1] = 26.9;
  leg.tau = {1.0, -15.0, 23.0};
  CHECK(dlc::actuator_violation(f.ctx, leg) == 0.0);
  f.setup.motion.torque_reserve = 0.1;  // 15.3 and 23.4 N·m left
  CHECK(dlc::actuator_violation(f.ctx, leg) == 0.0);
  leg.tau[2] = 24.4;  // 1 N·m over the knee's 23.4
  CHECK(dlc::actuator_violation(f.ctx, leg) == Approx(1.0 / 26.0));
}

TEST_CASE("group 5: swing legs and the body must clear the ground", "[constraints]") {
  Fixture f;
  dlc::LegState leg;
  leg.contact = false;
  leg.q = f.model.tuck_joints;
  leg.foot = {0, 0, 0.05};
  leg.knee = {0, 0, 0.15};
  leg.hip = {0, 0, 0.3};
  CHECK(dlc::swing_leg_violation(f.ctx, leg) == 0.0);
  leg.foot.z() = -0.01;  // foot through the floor
  CHECK(dlc::swing_leg_violation(f.ctx, leg) > 0);
  f.setup.terrain.ground_start = f.setup.terrain.ground_land = -0.05;
  CHECK(dlc::swing_leg_violation(f.ctx, leg) == 0.0);  // lower ground: clear again
  f.setup.terrain.ground_start = f.setup.terrain.ground_land = 0.0;
  leg.foot.z() = 0.05;
  leg.qd = {0, 0, 30};  // too fast in the air as well
  CHECK(dlc::swing_leg_violation(f.ctx, leg) > 0);

  dlc::RobotState s;
  s.trunk.pos = {0, 0, 0.30};
  s.trunk.R = dlc::pitch_rotation(0);
  CHECK(dlc::body_clearance_violation(f.ctx, s) == 0.0);
  s.trunk.pos.z() = 0.18;
  s.trunk.R = dlc::pitch_rotation(-1.5);  // upright body: its rear end ≈0.193 m below the origin
  CHECK(dlc::body_clearance_violation(f.ctx, s) > 0);
  s.trunk.pos.z() = 0.2;
  CHECK(dlc::body_clearance_violation(f.ctx, s) == 0.0);
  s.trunk.pos.z() = 0.18;
  CHECK(dlc::body_clearance_violation(f.ctx, s) > 0);
}

TEST_CASE("group 5: the terrain's desk and obstacles count as ground", "[constraints]") {
  Fixture f;
  dlc::LegState leg;
  leg.contact = false;
  leg.q = f.model.tuck_joints;
  leg.hip = {0.3, 0, 0.35};
  leg.knee = {0.3, 0, 0.25};
  leg.foot = {0.3, 0, 0.12};
  CHECK(dlc::swing_leg_violation(f.ctx, leg) == 0.0);
  // A 0.2 m desk from u = 0.25 on: the foot at u = 0.3, z = 0.12 is inside it.
  f.setup.terrain.ground_land = 0.2;
  f.setup.terrain.edge = 0.25;
  CHECK(dlc::swing_leg_violation(f.ctx, leg) > 0);
  leg.foot.x() = 0.2;  // before the edge: clear (the knee is above the desk)
  CHECK(dlc::swing_leg_violation(f.ctx, leg) == 0.0);

  // A window bar between the knee and the foot: only the link between them can see it.
  Fixture g;
  g.setup.terrain.obstacles = {{0.25, 0.35, 0.17, 0.2}};
  leg.foot = {0.3, 0, 0.10};
  CHECK(dlc::swing_leg_violation(g.ctx, leg) > 0);
  g.setup.terrain.obstacles = {{0.5, 0.6, 0.17, 0.2}};
  CHECK(dlc::swing_leg_violation(g.ctx, leg) == 0.0);

  // The body box (about 0.4 m long) flying level at z = 0.5 through a window bar at z 0.5–0.6.
  dlc::RobotState s;
  s.trunk.pos = {0.0, 0, 0.5};
  s.trunk.R = dlc::pitch_rotation(0);
  g.setup.terrain.obstacles = {{0.1, 0.15, 0.5, 0.6}};
  CHECK(dlc::body_clearance_violation(g.ctx, s) > 0);
  s.trunk.pos.z() = 0.3;  // under the bar: clear
  CHECK(dlc::body_clearance_violation(g.ctx, s) == 0.0);
}

TEST_CASE("group 5: obstacle_clearance keeps the body and legs that far from obstacles",
          "[constraints]") {
  Fixture f;
  // A bar whose underside is 2 cm above the top of the level body box (half height 0.05 m).
  f.setup.terrain.obstacles = {{-0.05, 0.05, 0.57, 0.7}};
  dlc::RobotState s;
  s.trunk.pos = {0.0, 0, 0.5};
  s.trunk.R = dlc::pitch_rotation(0);
  CHECK(dlc::body_clearance_violation(f.ctx, s) == 0.0);
  f.setup.motion.obstacle_clearance = 0.015;
  CHECK(dlc::body_clearance_violation(f.ctx, s) == 0.0);
  f.setup.motion.obstacle_clearance = 0.03;  // 1 cm short of it
  CHECK(dlc::body_clearance_violation(f.ctx, s) == Approx(0.01 / 0.05).margin(1e-9));

  // A swing foot 5 cm from a wall face: clear with the leg radius (2 cm) and up to 3 cm more.
  Fixture g;
  g.setup.terrain.obstacles = {{0.35, 0.4, 0.0, 0.5}};
  dlc::LegState leg;
  leg.contact = false;
  leg.q = g.model.tuck_joints;
  leg.hip = {0.2, 0, 0.35};
  leg.knee = {0.25, 0, 0.3};
  leg.foot = {0.3, 0, 0.25};
  CHECK(dlc::swing_leg_violation(g.ctx, leg) == 0.0);
  g.setup.motion.obstacle_clearance = 0.025;
  CHECK(dlc::swing_leg_violation(g.ctx, leg) == 0.0);
  g.setup.motion.obstacle_clearance = 0.04;
  CHECK(dlc::swing_leg_violation(g.ctx, leg) > 0);
}

TEST_CASE("group 5: clearance at an obstacle's corner is the distance to it, links included",
          "[constraints]") {
  Fixture f;
  // A sill u 0.60-0.65, z up to 0.22; points and links diagonally off its far top corner.
  f.setup.terrain.obstacles = {{0.60, 0.65, -0.1, 0.22}};
  const dlc::Terrain& t = f.setup.terrain;
  const double d = 0.03 / std::sqrt(2.0);  // 3 cm from the corner along the diagonal
  // Clear with a radius below 3 cm, short by the rest above it (a grown rectangle with square
  // corners would ask 4.2 cm at that corner).
  CHECK(dlc::terrain_penetration(t, 0.65 + d, 0.22 + d, 0.029) == 0.0);
  CHECK(dlc::terrain_penetration(t, 0.65 + d, 0.22 + d, 0.035) == Approx(0.005).margin(1e-12));
  // Off a side, the distance to the side.
  CHECK(dlc::terrain_penetration(t, 0.625, 0.25, 0.035) == Approx(0.005).margin(1e-12));
  // Inside: the radius plus the depth to the nearest side.
  CHECK(dlc::terrain_penetration(t, 0.63, 0.21, 0.02) == Approx(0.03).margin(1e-12));
  // A body box corner 3 cm off the corner, as a polygon.
  const std::vector<Eigen::Vector2d> box = {
      {0.65 + d, 0.22 + d}, {0.85, 0.22 + d}, {0.85, 0.4}, {0.65 + d, 0.4}};
  CHECK(dlc::polygon_obstacle_penetration(t, box, 0.029) == 0.0);
  CHECK(dlc::polygon_obstacle_penetration(t, box, 0.035) == Approx(0.005).margin(1e-12));
  // A shank whose knee and foot are both 5 cm from the corner but whose middle passes 1 cm
  // above it: the link, not its end points, decides.
  dlc::LegState leg;
  leg.contact = false;
  leg.q = f.model.tuck_joints;
  leg.hip = {0.60, 0, 0.40};
  leg.knee = {0.55, 0, 0.23};
  leg.foot = {0.75, 0, 0.23};
  CHECK(dlc::terrain_penetration(t, 0.55, 0.23, 0.02) == 0.0);
  CHECK(dlc::terrain_penetration(t, 0.75, 0.23, 0.02) == 0.0);
  CHECK(dlc::leg_obstacle_violation(f.ctx, leg) == Approx(0.01 / 0.05).margin(1e-9));
  CHECK(dlc::swing_leg_violation(f.ctx, leg) >= dlc::leg_obstacle_violation(f.ctx, leg));
  leg.knee.z() = leg.foot.z() = 0.25;  // 3 cm above it: clear of the 2 cm leg radius
  CHECK(dlc::leg_obstacle_violation(f.ctx, leg) == 0.0);
}

TEST_CASE("fitness: a higher group always outweighs every lower one, feasible is below 1",
          "[constraints]") {
  // An evaluation whose only cost is an energy of e J.
  auto with_energy = [](double e) {
    dlc::Evaluation ev;
    ev.transformed = true;
    ev.costs[0] = {dlc::kEnergyCost, e};
    ev.cost_count = 1;
    return ev;
  };
  const dlc::Evaluation feasible = with_energy(1e6);  // absurd energy only counts below violations
  CHECK(feasible.feasible());
  CHECK(feasible.fitness(50) < dlc::kFeasibleFitnessBound);

  for (int g = 1; g <= dlc::kConstraintGroups; ++g) {
    dlc::Evaluation higher;  // the smallest detectable violation of group g
    higher.transformed = true;
    higher.violation[g - 1] = 2 * higher.tolerance;
    dlc::Evaluation lower = with_energy(1e9);  // and huge violations of every group below g
    for (int k = g + 1; k <= dlc::kConstraintGroups; ++k) lower.violation[k - 1] = 1e12;
    INFO("group " << g);
    CHECK(higher.violated_group() == g);
    CHECK(higher.fitness(50) > lower.fitness(50));
    CHECK(higher.fitness(50) > feasible.fitness(50));
  }
  dlc::Evaluation failed;  // no transformation at all is the worst of group 1
  failed.transformed = false;
  CHECK(failed.violated_group() == 1);
  dlc::Evaluation reach;
  reach.transformed = true;
  reach.violation[0] = 1e12;
  CHECK(failed.fitness(50) >= reach.fitness(50));
}
