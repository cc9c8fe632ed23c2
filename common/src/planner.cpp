#include "dlc/planner.hpp"

#include "dlc/optim/lhs.hpp"
#include "dlc/optim/population.hpp"

namespace dlc {

PlannerContext PlannerContext::load(const std::string& data_dir) {
  RobotModel model = load_robot_model(data_dir + "/robots/mini_cheetah.yaml");
  MotionCatalogue cat = MotionCatalogue::load(data_dir + "/motions.yaml");
  CSpaceSet cs = CSpaceSet::load(data_dir + "/cspace/" + model.name, model);
  return PlannerContext{std::move(model), std::move(cat), std::move(cs)};
}

namespace {
const char* stop_reason_name(optim::DeResult::StopReason r) {
  switch (r) {
    case optim::DeResult::StopReason::reached_target:
      return "reached_target";
    case optim::DeResult::StopReason::max_generations:
      return "max_generations";
    case optim::DeResult::StopReason::deadline:
      return "deadline";
  }
  return "?";
}
}  // namespace

Plan plan_jump(const PlannerContext& ctx, const std::string& motion_name, const Target& target,
               const PlannerParameters& params, optim::ThreadPool* pool) {
  const auto t_start = std::chrono::steady_clock::now();
  const MotionSpec& motion = ctx.catalogue.get(motion_name);
  const JumpSetup setup = standard_setup(ctx.model, target);
  const JumpProblem problem(ctx.model, motion, setup,
                            params.problem.use_cspace ? &ctx.cspace : nullptr, params.problem);

  optim::Rng rng(params.seed);
  optim::Population population;
  population.members = params.latin_hypercube
                           ? optim::latin_hypercube(problem.bounds(), params.population, rng)
                           : optim::uniform_random(problem.bounds(), params.population, rng);
  for (auto& x : population.members) problem.repair(x);

  const optim::DifferentialEvolution de(params.de);
  const optim::DeResult result = de.evolve(problem, std::move(population), rng, pool);

  Plan plan;
  plan.motion = motion_name;
  plan.target = target;
  plan.setup = setup;
  plan.landing = problem.landing();
  EvaluationOptions fine;
  fine.dt = params.problem.final_dt;
  plan.evaluation = problem.evaluate(result.best, fine, &plan.profile);
  plan.violated_group = plan.evaluation.violated_group();
  plan.feasible = plan.violated_group == 0;
  plan.fitness = plan.evaluation.fitness(motion.energy_ref);
  plan.d_res = plan.profile.waypoints;
  if (!plan.evaluation.transformed) plan.d_res = problem.decode(result.best);
  plan.history = result.history;
  plan.stats.generations = result.generations;
  plan.stats.evaluations = result.evaluations;
  plan.stats.seed = params.seed;
  plan.stats.threads = pool ? pool->size() : 1;
  plan.stats.warm_start = false;
  plan.stats.stop_reason = stop_reason_name(result.stop_reason);
  plan.stats.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return plan;
}

}  // namespace dlc
