// The DLC planner end to end: infeasible targets are reported as such with the violated group,
// runs are reproducible from the seed whatever the thread count, and feasible plans are within the
// limits when re-checked independently.
#include "dlc/planner.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "dlc/constraints.hpp"
#include "dlc/jump_evaluation.hpp"
#include "dlc/jump_kinematics.hpp"
#include "dlc/jump_problem.hpp"
#include "test_support.hpp"

namespace {

dlc::Plan plan(const std::string& motion, const dlc::Target& target, std::uint64_t seed,
               dlc::optim::ThreadPool* pool, std::size_t max_generations = 300,
               bool run_full_budget = false) {
  dlc::PlannerParameters params;
  params.seed = seed;
  params.de.max_generations = max_generations;
  if (run_full_budget) params.de.stop_fitness = -std::numeric_limits<double>::infinity();
  return dlc::plan_jump(dlc_test::context(), motion, target, params, pool);
}

// The trunk the whole-body trajectory ends with is at the target pose (an infeasible plan's trunk
// may not get there: its stance feet can leave their reach).
void check_lands_on_target(const dlc::Plan& p) {
  REQUIRE(p.evaluation.transformed);
  const dlc::JumpKinematics kin(dlc_test::context().model, p.setup, p.profile, p.landing,
                                {true, true, true, true}, p.grid_dt);
  if (!p.feasible && !kin.ok()) return;
  REQUIRE(kin.ok());
  const dlc::RobotState& td = kin.touchdown();
  CHECK(td.trunk.pos.x() == Approx(p.target.x).margin(1e-5));
  CHECK(td.trunk.pos.z() == Approx(p.target.z).margin(1e-5));
  CHECK(td.theta == Approx(p.target.pitch).margin(1e-3));
}

}  // namespace

TEST_CASE("An impossible target is reported infeasible with the violated group", "[planner]") {
  const dlc::MotionSpec& spec = dlc_test::context().catalogue.get("front_jump");
  dlc::Target target = spec.default_target;
  target.x = 3.0;  // far beyond the catalogue range; validate() is bypassed on purpose
  REQUIRE_FALSE(spec.validate(target).empty());
  const dlc::Plan p = plan("front_jump", target, 1, &dlc_test::pool(), 60);
  INFO("violated group " << p.violated_group << ", fitness " << p.fitness);
  CHECK_FALSE(p.feasible);
  CHECK_FALSE(p.evaluation.feasible());
  CHECK(p.violated_group >= 1);
  CHECK(p.violated_group <= dlc::kConstraintGroups);
  CHECK(p.violated_group == p.evaluation.violated_group());
  CHECK(std::string(dlc::to_string(static_cast<dlc::ConstraintGroup>(p.violated_group))) != "?");
  CHECK(p.evaluation.violation[p.violated_group - 1] > p.evaluation.tolerance);
  CHECK(p.fitness >= 10.0);
  CHECK(p.stats.stop_reason == "max_generations");
  // The best effort still lands where it was asked to (the transformation is exact).
  check_lands_on_target(p);
}

TEST_CASE("A fixed seed gives the same plan, with 1 or 2 threads", "[planner]") {
  const dlc::Target target = dlc_test::context().catalogue.get("front_jump").default_target;
  dlc::optim::ThreadPool one(1);
  const dlc::Plan a = plan("front_jump", target, 7, &dlc_test::pool());
  const dlc::Plan b = plan("front_jump", target, 7, &dlc_test::pool());
  const dlc::Plan c = plan("front_jump", target, 7, &one);
  const dlc::Plan d = plan("front_jump", target, 7, nullptr);
  CHECK(a.stats.threads == 2);
  CHECK(c.stats.threads == 1);
  const auto da = a.d_res.to_array();
  CHECK(da == b.d_res.to_array());
  CHECK(da == c.d_res.to_array());
  CHECK(da == d.d_res.to_array());
  CHECK(a.fitness == c.fitness);
  CHECK(a.stats.generations == c.stats.generations);
  CHECK(a.stats.evaluations == c.stats.evaluations);
  // Also when the evolution runs its whole budget (every generation's parallel evaluation).
  const dlc::Plan f = plan("front_jump", target, 9, &dlc_test::pool(), 20, true);
  const dlc::Plan g = plan("front_jump", target, 9, &one, 20, true);
  CHECK(f.stats.generations == 20);
  CHECK(f.d_res.to_array() == g.d_res.to_array());
  CHECK(f.fitness == g.fitness);
  // Another seed explores differently.
  const dlc::Plan e = plan("front_jump", target, 8, &dlc_test::pool());
  CHECK(da != e.d_res.to_array());
}

TEST_CASE("A feasible default front jump is within every limit", "[planner]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::Plan& p = dlc_test::default_plan("front_jump");
  const dlc::MotionSpec& spec = ctx.catalogue.get("front_jump");
  INFO("violated group " << p.violated_group << ", fitness " << p.fitness);
  REQUIRE(p.feasible);
  CHECK(p.evaluation.feasible());
  CHECK(p.violated_group == 0);
  CHECK(p.fitness < dlc::kFeasibleFitnessBound);
  CHECK(p.fitness >= 0);
  CHECK(p.evaluation.energy() > 0);
  check_lands_on_target(p);
  // Durations within the T-space of the motion.
  CHECK(spec.t_space[0].contains(p.d_res.T1));
  CHECK(spec.t_space[1].contains(p.d_res.T2));
  CHECK(spec.t_space[2].contains(p.d_res.T3));
  CHECK(p.landing.reachable);
  // Re-check with every leg (no mirroring) on the 2 ms grid and on a 4× finer grid.
  for (double dt : {0.002, 0.0005}) {
    dlc::EvaluationOptions opt;
    opt.dt = dt;
    opt.mirror_pairs = false;
    const dlc::JumpProblem problem(ctx.model, spec, p.setup, &ctx.cspace, {});
    const dlc::Evaluation ev = problem.evaluate(problem.encode(p.d_res), opt);
    INFO("dt = " << dt << ": violations " << ev.violation[0] << ", " << ev.violation[1] << ", "
                 << ev.violation[2] << ", " << ev.violation[3] << ", " << ev.violation[4]);
    CHECK(ev.transformed);
    CHECK(ev.feasible());
    // Energy is a physical quantity: the grid refinement changes it only slightly.
    CHECK(ev.energy() == Approx(p.evaluation.energy()).epsilon(0.02));
  }
}

TEST_CASE("The default vertical jump is feasible and flies through the requested apex",
          "[planner]") {
  const dlc::Plan& p = dlc_test::default_plan("vertical_jump");
  INFO("violated group " << p.violated_group);
  REQUIRE(p.feasible);
  check_lands_on_target(p);
  double top = -1;
  for (int k = 0; k <= 2000; ++k) {
    const double t = p.profile.t2 + (p.profile.t3 - p.profile.t2) * k / 2000.0;
    top = std::max(top, p.profile.state(t).pos.z);
  }
  CHECK(top == Approx(*p.target.apex).margin(1e-5));
}

TEST_CASE("A motion's min_population raises a smaller requested NP", "[planner]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  REQUIRE(ctx.catalogue.get("platform_backflip").min_population == 48);
  REQUIRE(ctx.catalogue.get("front_jump").min_population == 0);
  dlc::PlannerParameters params;
  params.population = 8;
  params.de.max_generations = 1;
  params.de.stop_fitness = -std::numeric_limits<double>::infinity();  // spend the budget
  // One generation after the initial sample: NP evaluations each; an infeasible best effort is
  // then chosen from the final population on the fine grid (NP more).
  auto check_evaluations = [&](const std::string& motion, std::size_t np) {
    const dlc::Target target = ctx.catalogue.get(motion).default_target;
    const dlc::Plan p = dlc::plan_jump(ctx, motion, target, params, &dlc_test::pool());
    INFO(motion << (p.feasible ? " feasible" : " infeasible"));
    CHECK(p.stats.evaluations == 2 * np + (p.feasible ? 0 : np));
  };
  check_evaluations("front_jump", 8);
  check_evaluations("platform_backflip", 48);
}

TEST_CASE("A motion's restart_generations restarts the search unless the request sets one",
          "[planner]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  REQUIRE(ctx.catalogue.get("side_flip").restart_generations == 60);
  REQUIRE(ctx.catalogue.get("side_flip").min_population == 0);
  REQUIRE(ctx.catalogue.get("front_jump").restart_generations == 0);
  dlc::PlannerParameters params;
  params.population = 8;
  params.de.max_generations = 130;
  params.de.stop_fitness = -std::numeric_limits<double>::infinity();  // spend the budget
  // Every epoch starts from a fresh population (NP evaluations: NP - 1 drawn, the best kept and
  // evaluated again); each generation costs NP; an infeasible best effort is then chosen from the
  // last population on the fine grid (NP more).
  auto check_epochs = [&](const std::string& motion, std::size_t epochs) {
    const dlc::Target target = ctx.catalogue.get(motion).default_target;
    const dlc::Plan p = dlc::plan_jump(ctx, motion, target, params, &dlc_test::pool());
    INFO(motion << (p.feasible ? " feasible" : " infeasible") << ", restart "
                << params.restart_generations);
    CHECK(p.stats.generations == 130);
    CHECK(p.stats.evaluations == epochs * 8 + 130 * 8 + (p.feasible ? 0 : 8));
  };
  check_epochs("side_flip", 3);      // the catalogue's 60: restarts at generations 60 and 120
  params.restart_generations = 100;  // the request's own: one restart
  check_epochs("side_flip", 2);
  params.restart_generations = 0;
  check_epochs("front_jump", 1);  // none in the catalogue
}
