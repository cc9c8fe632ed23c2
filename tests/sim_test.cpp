// The simulator end to end: a planned jump played by the robot controller in MuJoCo lands.
#ifdef DLC_HAVE_SIM
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "dlc/plan_file.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc_sim/jump_run.hpp"
#include "dlc_sim/mujoco_robot.hpp"
#include "dlc_sim/terrain_scene.hpp"
#include "test_support.hpp"

TEST_CASE("a planned vertical jump lands upright in the simulator", "[sim]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  dlc::Target target = ctx.catalogue.get("vertical_jump").default_target;
  target.apex = 0.45;  // a short jump keeps the test quick
  dlc::PlannerParameters params;
  const dlc::Plan plan = dlc::plan_jump(ctx, "vertical_jump", target, params, &dlc_test::pool());
  REQUIRE(plan.feasible);
  const auto dir = std::filesystem::temp_directory_path() / "dlc_sim_test";
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "vertical.json").string();
  dlc::write_json_file(path, dlc::plan_to_json(ctx.model, plan, 0.002));

  const dlc::sim::SimResult r = dlc::sim::run_plan_file(path, {});
  INFO(r.verdict);
  CHECK(r.landed);
  CHECK_FALSE(r.body_touched_ground);
  REQUIRE(r.touchdown_time > 0);
  // It flew: touchdown happens near the planned time, after a real flight phase.
  CHECK(std::abs(r.touchdown_time - r.planned_touchdown_time) < 0.1);
  CHECK(r.landing_error < 0.1);
  CHECK(r.tracking_rms < 0.1);
  for (int j = 0; j < 12; ++j) CHECK(r.peak_tau[j] <= 26.0 + 1e-9);  // motor limits held
  // The logged base reached the apex the plan asked for (within 10 cm: SRB vs multibody).
  double apex = 0;
  for (const auto& p : r.trajectory) apex = std::max(apex, p.base_pos[2]);
  CHECK(apex == Approx(*target.apex).margin(0.1));
  CHECK(r.landing_mode == "four_feet");
  CHECK(r.hops_after_landing == 0);  // it settled without leaving the ground again
}

TEST_CASE("the simulator counts the hops of a landing that bounces", "[sim]") {
  // The front jump to x 0.5, landed by the default controller and by one without landing damping
  // (kd_land 0): the legs then act as springs and throw the robot up again.
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::PremotionLibrary library =
      dlc::PremotionLibrary::load(dlc::PremotionLibrary::default_dir(), ctx.model.hash());
  dlc::Target target = ctx.catalogue.get("front_jump").default_target;
  target.x = 0.5;
  dlc::PlannerParameters params;
  params.warm_start.library = &library;
  const dlc::Plan plan = dlc::plan_jump(ctx, "front_jump", target, params, &dlc_test::pool());
  REQUIRE(plan.feasible);
  dlc_test::TempDir dir("sim_hops");
  const std::string path = dir.file("front.json");
  dlc::write_json_file(path, dlc::plan_to_json(ctx.model, plan, 0.002));
  const dlc::sim::SimResult damped = dlc::sim::run_plan_file(path, {});
  CHECK(damped.landed);
  CHECK(damped.hops_after_landing == 0);
  dlc::sim::RunOptions undamped;
  undamped.kd_land = 0;
  const dlc::sim::SimResult bounced = dlc::sim::run_plan_file(path, undamped);
  CHECK(bounced.landed);                   // it still ends upright on its feet ...
  CHECK(bounced.hops_after_landing >= 1);  // ... after leaving the ground again
  CHECK(bounced.longest_hop >= 0.03);
}

TEST_CASE("the simulator judges the landing on the feet the plan file names", "[sim]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  dlc::Target target = ctx.catalogue.get("vertical_jump").default_target;
  target.apex = 0.45;
  const dlc::Plan plan =
      dlc::plan_jump(ctx, "vertical_jump", target, dlc::PlannerParameters{}, &dlc_test::pool());
  REQUIRE(plan.feasible);
  dlc_test::TempDir dir("sim_landing_mode");
  nlohmann::ordered_json doc = dlc::plan_to_json(ctx.model, plan, 0.002);
  REQUIRE(doc.at("controller").at("landing_mode") == "four_feet");
  // The file's mode decides, not the target: a vertical jump marked as landing on its hind legs
  // is judged so ...
  doc["controller"]["landing_mode"] = "rear_pair";
  const std::string marked = dir.file("marked.json");
  dlc::write_json_file(marked, doc);
  CHECK(dlc::sim::run_plan_file(marked, {}).landing_mode == "rear_pair");
  // ... and a file without the key (written before it existed) falls back to the target pitch.
  doc["controller"].erase("landing_mode");
  const std::string older = dir.file("older.json");
  dlc::write_json_file(older, doc);
  CHECK(dlc::sim::run_plan_file(older, {}).landing_mode == "four_feet");
}

TEST_CASE("the simulator refuses a missing, truncated or foreign plan file as bad input", "[sim]") {
  CHECK_THROWS_AS(dlc::sim::run_plan_file("/nonexistent/plan.json", {}), dlc::sim::BadPlanFile);
  CHECK_THROWS_WITH(dlc::sim::run_plan_file("/nonexistent/plan.json", {}),
                    Catch::Contains("/nonexistent/plan.json"));
  const auto dir = std::filesystem::temp_directory_path() / "dlc_sim_test";
  std::filesystem::create_directories(dir);
  const std::string truncated = (dir / "truncated.json").string();
  std::ofstream(truncated) << "{\"schema\": \"dlc.plan/1\", \"samples\": [";
  CHECK_THROWS_AS(dlc::sim::run_plan_file(truncated, {}), dlc::sim::BadPlanFile);
  const std::string foreign = (dir / "foreign.json").string();
  std::ofstream(foreign) << "{\"schema\": \"dlc.plan/3\"}";
  CHECK_THROWS_WITH(dlc::sim::run_plan_file(foreign, {}), Catch::Contains("dlc.plan/1"));
}
namespace {

// The robot standing on the scene's ground, its joints held at the stand pose by a stiff PD, its
// trunk pushed forward (along x) by `push` N for `seconds`: the
// largest horizontal travel of a foot centre.
double foot_creep(dlc::sim::MujocoRobot& sim, double push, double seconds) {
  const std::array<double, 3> stand{0.0, -0.8, 1.6};
  dlc::robot::Joints q{};
  for (int i = 0; i < 12; ++i) q[i] = stand[i % 3];
  // Trunk height that puts the feet on the ground: the leg's reach at the stand pose.
  const double l2 = 0.209, l3 = 0.195;
  const double height = l2 * std::cos(-0.8) + l3 * std::cos(-0.8 + 1.6);
  sim.set_state({0.0, 0.0, height}, {0.0, 0.0, 0.0}, q);
  const mjModel* m = sim.model();
  mjData* d = sim.data();
  const int trunk = mj_name2id(m, mjOBJ_BODY, "trunk");
  std::array<int, 4> feet{};
  const char* names[4] = {"FR_foot", "FL_foot", "HR_foot", "HL_foot"};
  for (int l = 0; l < 4; ++l) feet[l] = mj_name2id(m, mjOBJ_GEOM, names[l]);
  auto settle = [&](double t_end, double force) {
    while (d->time < t_end) {
      const dlc::robot::SensorData s = sim.sense();
      dlc::robot::Joints tau{};
      for (int i = 0; i < 12; ++i) tau[i] = 80.0 * (q[i] - s.q[i]) - 2.0 * s.qd[i];
      sim.apply(tau);
      d->xfrc_applied[6 * trunk + 0] = force;
      sim.step();
    }
  };
  settle(0.5, 0.0);  // stand still first
  std::array<std::array<double, 2>, 4> start{};
  for (int l = 0; l < 4; ++l) start[l] = {d->geom_xpos[3 * feet[l]], d->geom_xpos[3 * feet[l] + 1]};
  settle(0.5 + seconds, push);
  double worst = 0;
  for (int l = 0; l < 4; ++l)
    worst = std::max(worst, std::hypot(d->geom_xpos[3 * feet[l]] - start[l][0],
                                       d->geom_xpos[3 * feet[l] + 1] - start[l][1]));
  return worst;
}

}  // namespace

TEST_CASE("feet pushed within the friction cone stay put in every scene", "[sim]") {
  // Static friction: a forward push of 0.15 of the weight (a quarter of what the planner allows)
  // (friction coefficient 0.8) must not move the feet. MuJoCo's soft friction creeps under a steady
  // tangential force unless its friction is stiffer than its normal contact (elliptic cones,
  // impratio > 1).
  const double weight = dlc_test::context().model.mass * 9.81;
  dlc::sim::MujocoRobot floor(dlc::sim::default_scene_path());
  const double creep_floor = foot_creep(floor, 0.15 * weight, 1.0);
  dlc::sim::Terrain flat;
  dlc::sim::MujocoRobot generated(dlc::sim::load_scene_from_string(
      dlc::sim::terrain_scene_xml(flat, dlc::sim::default_robot_model_path())));
  const double creep_generated = foot_creep(generated, 0.15 * weight, 1.0);
  std::printf("foot creep under a 0.15 mg push for 1 s: floor scene %.2e m, generated %.2e m\n",
              creep_floor, creep_generated);
  CHECK(creep_floor < 3e-3);  // 14 mm with the default soft, pyramidal friction
  CHECK(creep_generated < 3e-3);
  // Beyond the friction limit the feet do slide: the test can tell.
  const double slide = foot_creep(floor, 1.2 * weight, 0.3);
  CHECK(slide > 0.01);
}
#endif
