// The simulator end to end: a planned jump played by the robot controller in MuJoCo lands.
#ifdef DLC_HAVE_SIM
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>

#include "dlc/plan_file.hpp"
#include "dlc_sim/jump_run.hpp"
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
#endif
