#include "dlc/planner.hpp"

#include <algorithm>
#include <chrono>
#include <limits>
#include <memory>

#include "dlc/optim/lhs.hpp"
#include "dlc/optim/population.hpp"
#include "dlc/premotion_library.hpp"

namespace dlc {

PlannerContext PlannerContext::load(const std::string& data_dir) {
  const std::string motions_path = data_dir + "/motions.yaml";
  MotionCatalogue cat = MotionCatalogue::load(motions_path);
  // The robot is the catalogue's: its ranges and timings are tuned for it.
  const std::string robot_path = robot_description_path(data_dir, cat.robot());
  RobotModel model = load_robot_model(robot_path);
  if (model.name != cat.robot())
    throw std::runtime_error("robot description " + robot_path + ": name '" + model.name +
                             "' is not the catalogue's robot '" + cat.robot() + "' (" +
                             motions_path + ")");
  for (const std::string& name : cat.names())
    if (std::string e = check_motion_for_robot(model, cat.get(name)); !e.empty())
      throw std::runtime_error("motion catalogue " + motions_path + ": " + e);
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

// The box of half-width radius (a fraction of each bound's width) around x, inside the bounds.
optim::Bounds neighbourhood(const optim::Bounds& bounds, const optim::Vector& x, double radius) {
  optim::Bounds box = bounds;
  for (std::size_t j = 0; j < bounds.size(); ++j) {
    const double half = radius * (bounds.upper[j] - bounds.lower[j]);
    const double c = std::clamp(x[j], bounds.lower[j], bounds.upper[j]);
    box.lower[j] = std::max(bounds.lower[j], c - half);
    box.upper[j] = std::min(bounds.upper[j], c + half);
  }
  return box;
}
// The plan's result fields from the fine evaluation of x and its jump: the verdict, the profile
// and landing it exports, and D_res (the profile's waypoints, or x where no profile exists).
void keep_evaluation(const JumpProblem& problem, const optim::Vector& x,
                     const Evaluation& evaluation, const WholeBodyJump& jump, double grid_dt,
                     Plan* plan) {
  plan->evaluation = evaluation;
  plan->profile = jump.profile;
  plan->landing = jump.landing;
  plan->grid_dt = grid_dt;
  plan->violated_group = evaluation.violated_group();
  plan->feasible = plan->violated_group == 0;
  plan->fitness = evaluation.fitness(problem.motion().energy_ref);
  plan->d_res = evaluation.transformed ? plan->profile.waypoints : problem.decode(x);
}

// Library entries to seed from, in order of preference (the first: the neighbourhood's centre).
std::vector<std::pair<const LibraryEntry*, double>> library_candidates(
    const MotionSpec& motion, const std::string& motion_name, const JumpSetup& setup,
    const Target& target, const PlannerParameters& params) {
  std::vector<std::pair<const LibraryEntry*, double>> candidates;
  if (!params.warm_start.library) return candidates;
  // D_res is in plane coordinates, so an entry serves every plane with the same plane target:
  // the request's own target, and the same plane target in the base plane and in its mirror
  // (a side jump to the right, y = −0.3, starts from the entry of the jump to the left,
  // y = 0.3; a turned jump from the one along the body axis). The nearest of them are used.
  const PlanarState& pt = setup.target_plane;
  std::vector<Target> lookups{target};
  for (bool mirrored : {false, true})
    if (!mirrored || motion.mirror)
      lookups.push_back(world_target(motion, base_plane(motion.plane, mirrored), mirrored, pt.x,
                                     pt.z, pt.theta, target.apex));
  const std::size_t n = std::max<std::size_t>(1, params.warm_start.seeds);
  for (const Target& lookup : lookups)
    for (const auto& c : params.warm_start.library->nearest_entries(
             motion_name, lookup, params.warm_start.threshold, n)) {
      auto same = [&](const auto& o) { return o.first == c.first; };
      const auto it = std::find_if(candidates.begin(), candidates.end(), same);
      if (it == candidates.end())
        candidates.push_back(c);
      else
        it->second = std::min(it->second, c.second);
    }
  std::sort(candidates.begin(), candidates.end(), preferred_seed);
  if (candidates.size() > n) candidates.resize(n);
  return candidates;
}

// The library seeds tried alone, before any population is drawn.
struct SeedTrial {
  const LibraryEntry* entry = nullptr;  // the entry reported as the warm start
  double distance = 0;
  bool done = false;  // a seed met the stop criterion: result holds it
  optim::DeResult result;
  std::vector<double> history;
  std::size_t evaluations = 0;
  // The accepted seed's fine evaluation, kept when it passed the screen (seed_kept).
  Evaluation seed_evaluation;
  WholeBodyJump seed_jump;
  bool seed_kept = false;
  std::vector<optim::Vector> seeds;  // repaired, in the order tried (when none was accepted)
  std::vector<std::pair<const LibraryEntry*, double>> seed_entries;  // the entry of each seed
};

// Evaluates one seed (repaired in place); true, with out holding it, when it meets the stop
// criterion.
bool accept_seed(const JumpProblem& problem, const PlannerParameters& params, optim::Vector& seed,
                 const std::pair<const LibraryEntry*, double>& entry, SeedTrial* out) {
  problem.repair(seed);
  out->seed_evaluation = Evaluation{};
  out->seed_evaluation.transformed = false;
  const double fitness = problem.screened_fitness(seed, &out->seed_evaluation, &out->seed_jump);
  ++out->evaluations;
  if (fitness > params.de.stop_fitness) return false;
  out->result.best = seed;
  out->result.best_fitness = fitness;
  out->result.stop_reason = optim::DeResult::StopReason::reached_target;
  if (params.de.record_history) out->history.push_back(fitness);
  out->done = true;
  out->seed_kept = out->seed_evaluation.transformed;
  out->entry = entry.first;
  out->distance = entry.second;
  return true;
}

// The seeds once more with the whole motion slowed down or sped up: T1, T2 and T3 scaled by
// 1 ± k·time_scale_step, the smallest change first, each scale on every seed. The same poses
// passed faster or slower re-aim the flight (a longer or a higher one) without changing the
// stance geometry, which is what a target a centimetre from an entry's mostly needs. Apex motions
// have their flight time fixed by the apex and only T1, T2 scale.
void try_time_scaled_seeds(const JumpProblem& problem, const PlannerParameters& params,
                           SeedTrial* out) {
  const std::size_t times = problem.motion().uses_apex() ? 2 : 3;
  for (std::size_t k = 1; k <= params.warm_start.time_scale_steps; ++k) {
    const std::size_t magnitude = (k + 1) / 2;  // 1, 1, 2, 2, …: slower, then faster
    const double change = static_cast<double>(magnitude) * params.warm_start.time_scale_step;
    const double scale = k % 2 == 1 ? 1.0 + change : 1.0 - change;
    for (std::size_t i = 0; i < out->seeds.size(); ++i) {
      optim::Vector seed = out->seeds[i];
      // The durations follow the three waypoints' (u, z, θ) in the decision vector.
      for (std::size_t j = 9; j < 9 + times; ++j) seed[j] *= scale;
      if (accept_seed(problem, params, seed, out->seed_entries[i], out)) return;
    }
  }
}

// The entries' blend and D_res* first, each on its own: near its target one is often good enough
// as it is, and then the population is never drawn.
void try_library_seeds(const JumpProblem& problem, const PlannerParameters& params,
                       const std::vector<std::pair<const LibraryEntry*, double>>& candidates,
                       SeedTrial* out) {
  out->entry = candidates.front().first;
  out->distance = candidates.front().second;
  std::vector<std::pair<const LibraryEntry*, double>> tries = candidates;
  std::vector<optim::Vector> encoded;
  encoded.reserve(candidates.size() + 1);
  for (const auto& [e, d] : candidates)
    encoded.push_back(problem.encode(JumpWaypoints::from_array(e->d_res)));
  if (params.warm_start.blend && candidates.size() >= 2) {
    optim::Vector blended(encoded.front().size(), 0.0);
    double total = 0;
    for (std::size_t k = 0; k < candidates.size(); ++k) {
      const double w = 1.0 / (candidates[k].second + 1e-3);
      for (std::size_t j = 0; j < blended.size(); ++j) blended[j] += w * encoded[k][j];
      total += w;
    }
    for (double& v : blended) v /= total;
    // Reported as the nearest entry's warm start.
    tries.insert(tries.begin(), candidates.front());
    encoded.insert(encoded.begin(), std::move(blended));
  }
  for (std::size_t k = 0; k < tries.size(); ++k) {
    optim::Vector seed = std::move(encoded[k]);
    if (accept_seed(problem, params, seed, tries[k], out)) return;
    out->seeds.push_back(std::move(seed));
    out->seed_entries.push_back(tries[k]);
  }
  try_time_scaled_seeds(problem, params, out);
}

}  // namespace

Plan plan_from_waypoints(const PlannerContext& ctx, const std::string& motion_name,
                         const JumpRequest& request, const std::array<double, 12>& d_res,
                         const PlannerParameters& params) {
  const auto t_start = std::chrono::steady_clock::now();
  if (!ctx.catalogue.contains(motion_name))
    throw BadRequest("unknown motion '" + motion_name + "'");
  const MotionSpec& motion = ctx.catalogue.get(motion_name);
  JumpSetup setup;
  if (std::string e = make_jump_setup(ctx.model, motion, request, &setup); !e.empty())
    throw BadRequest(motion_name + ": " + e);
  const JumpProblem problem(ctx.model, motion, setup,
                            params.problem.use_cspace ? &ctx.cspace : nullptr, params.problem);
  const optim::Vector x = problem.encode(JumpWaypoints::from_array(d_res));
  EvaluationOptions fine;
  fine.dt = params.problem.final_dt;
  WholeBodyJump jump;
  Plan plan;
  plan.motion = motion_name;
  plan.liftoff_lead = motion.liftoff_lead;
  plan.landing_mode = motion.landing;
  plan.target = request.target;
  plan.setup = setup;
  keep_evaluation(problem, x, problem.evaluate(x, fine, &jump), jump, fine.dt, &plan);
  plan.stats.evaluations = 1;
  plan.stats.seed = params.seed;
  plan.stats.stop_reason = "given_waypoints";
  plan.stats.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return plan;
}

Plan plan_jump(const PlannerContext& ctx, const std::string& motion_name, const Target& target,
               const PlannerParameters& params, optim::ThreadPool* pool) {
  JumpRequest request;
  request.target = target;
  request.enforce_ranges = false;  // callers of this form validate, or probe beyond the range
  return plan_jump(ctx, motion_name, request, params, pool);
}

Plan plan_jump(const PlannerContext& ctx, const std::string& motion_name,
               const JumpRequest& request, const PlannerParameters& params,
               optim::ThreadPool* pool) {
  if (!ctx.catalogue.contains(motion_name)) {
    try {
      ctx.catalogue.get(motion_name);
    } catch (const std::exception& e) {
      throw BadRequest(e.what());
    }
  }
  const MotionSpec& motion = ctx.catalogue.get(motion_name);
  JumpSetup setup;
  if (std::string e = make_jump_setup(ctx.model, motion, request, &setup); !e.empty())
    throw BadRequest(motion_name + ": " + e);
  return plan_prepared(ctx, motion_name, request, setup, params, pool);
}

Plan plan_prepared(const PlannerContext& ctx, const std::string& motion_name,
                   const JumpRequest& request, const JumpSetup& setup,
                   const PlannerParameters& params, optim::ThreadPool* pool) {
  const auto t_start = std::chrono::steady_clock::now();
  const MotionSpec& motion = ctx.catalogue.get(motion_name);
  const Target& target = request.target;
  const JumpProblem problem(ctx.model, motion, setup,
                            params.problem.use_cspace ? &ctx.cspace : nullptr, params.problem);

  const std::size_t np = std::max(params.population, motion.min_population);
  optim::Rng rng(params.seed);
  auto draw = [&](std::size_t n) {
    return params.latin_hypercube ? optim::latin_hypercube(problem.bounds(), n, rng)
                                  : optim::uniform_random(problem.bounds(), n, rng);
  };
  const std::vector<std::pair<const LibraryEntry*, double>> candidates =
      library_candidates(motion, motion_name, setup, target, params);
  SeedTrial seeding;
  if (!candidates.empty()) try_library_seeds(problem, params, candidates, &seeding);
  const LibraryEntry* entry = seeding.entry;
  const double entry_distance = seeding.distance;
  optim::DeResult& result = seeding.result;
  std::size_t generations = 0, evaluations = seeding.evaluations;
  std::vector<double>& history = seeding.history;
  bool done = seeding.done;
  optim::Population population, last_population;
  const Evaluation& seed_evaluation = seeding.seed_evaluation;
  WholeBodyJump& seed_jump = seeding.seed_jump;
  const bool seed_kept = seeding.seed_kept;
  if (!candidates.empty() && !done) {
    // The first seed plus LHS around it, and the others as members; evolve repairs every member
    // into the C-space (and evaluates the seeds once more, as members).
    const std::vector<optim::Vector>& seeds = seeding.seeds;
    population.members = optim::latin_hypercube(
        neighbourhood(problem.bounds(), seeds.front(), params.warm_start.radius),
        np - std::min(np - 1, seeds.size()), rng);
    for (std::size_t k = 0; k < seeds.size() && k + 1 < np; ++k)
      population.members.push_back(seeds[k]);
  } else if (candidates.empty()) {
    population.members = draw(np);
  }

  // Epochs of DE; each after the first starts from the best so far plus a fresh sample.
  const std::size_t budget = params.de.max_generations;
  const std::size_t restart =
      params.restart_generations > 0 ? params.restart_generations : motion.restart_generations;
  const std::size_t epoch = restart > 0 ? restart : budget;
  while (!done) {
    optim::DeParameters de_params = params.de;
    de_params.max_generations = std::min(epoch, budget - generations);
    const optim::DifferentialEvolution de(de_params);
    optim::DeResult run = de.evolve(problem, std::move(population), rng, pool);
    last_population = run.population;
    generations += run.generations;
    evaluations += run.evaluations;
    history.insert(history.end(), run.history.begin() + (history.empty() ? 0 : 1),
                   run.history.end());
    if (result.best.empty() || run.best_fitness <= result.best_fitness) {
      result.best = run.best;
      result.best_fitness = run.best_fitness;
    }
    result.stop_reason = run.stop_reason;
    if (run.stop_reason != optim::DeResult::StopReason::max_generations || generations >= budget)
      break;
    population = optim::Population{};
    population.members = draw(np - 1);
    population.members.push_back(result.best);  // evolve repairs and evaluates the new members
  }
  result.generations = generations;
  result.evaluations = evaluations;
  result.history = std::move(history);

  Plan plan;
  plan.motion = motion_name;
  plan.liftoff_lead = motion.liftoff_lead;
  plan.landing_mode = motion.landing;
  plan.target = target;
  plan.setup = setup;

  EvaluationOptions fine;
  fine.dt = params.problem.final_dt;
  if (result.best_fitness >= kFeasibleFitnessBound && !last_population.members.empty()) {
    // No member passed the coarse screen, so the search ranked them by their coarse fitness; the
    // fine grid can still find a small violation of a higher group in the coarse best (between
    // its nodes). The member best on the fine grid is the best effort, and its violated group the
    // reason reported.
    double best_fine = std::numeric_limits<double>::infinity();
    for (const optim::Vector& x : last_population.members) {
      const double f = problem.evaluate(x, fine).fitness(motion.energy_ref);
      if (f < best_fine) {
        best_fine = f;
        result.best = x;
      }
    }
    evaluations += last_population.members.size();
    result.evaluations = evaluations;
  }
  // The kept jump: the library seed's, or the search's best (its fine evaluation kept by the
  // problem), or evaluated here.
  std::unique_ptr<WholeBodyJump> searched;
  if (!seed_kept && !problem.take_fine_result(result.best, &plan.evaluation, &searched)) {
    searched = std::make_unique<WholeBodyJump>();
    plan.evaluation = problem.evaluate(result.best, fine, searched.get());
  }
  if (seed_kept) plan.evaluation = seed_evaluation;
  keep_evaluation(problem, result.best, plan.evaluation, seed_kept ? seed_jump : *searched, fine.dt,
                  &plan);
  plan.history = result.history;
  plan.stats.generations = result.generations;
  plan.stats.evaluations = result.evaluations;
  plan.stats.seed = params.seed;
  plan.stats.threads = pool ? pool->size() : 1;
  plan.stats.warm_start = entry != nullptr;
  if (entry) {
    plan.stats.library_entry = entry->id;
    plan.stats.library_distance = entry_distance;
  }
  plan.stats.stop_reason = stop_reason_name(result.stop_reason);
  plan.stats.solve_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_start).count();
  return plan;
}

}  // namespace dlc
