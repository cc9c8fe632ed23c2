#pragma once
// DLC: sets up the jump problem for a motion and target, draws the initial population (LHS inside
// the C-space/T-space box, or plain random for ablations) and runs DE on a thread pool.
#include <chrono>
#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/jump_problem.hpp"
#include "dlc/optim/differential_evolution.hpp"
#include "dlc/optim/thread_pool.hpp"

namespace dlc {

class PremotionLibrary;

// Warm start from the pre-motion library (paper section IV-A): when the library has feasible
// entries of the same motion whose targets are within `threshold` of the requested one, their
// blend and their D_res* are evaluated first, and the first that already meets de.stop_fitness is
// returned; otherwise the initial population is those seeds plus an LHS design inside a box of
// half-width `radius` around the first (normalised decision space: a fraction of each bound's
// width; clipped to the bounds, then repaired into the C-space like every member). Without such
// an entry: LHS over the whole space.
struct WarmStart {
  const PremotionLibrary* library = nullptr;  // not owned; nullptr = cold start
  // Largest target distance (target_distance(): m, angles in rad / 2) of a usable entry.
  double threshold = 0.05;
  // Half-width of the LHS box around D_res*, as a fraction of each decision bound's width. Small,
  // so the population stays in the seed's feasible pocket (a wide box spreads it out and the
  // search needs many generations to come back), but not so small that a population around an
  // infeasible seed cannot leave it and gets stuck (dlc_bench --table1 --library-radius).
  double radius = 0.03;
  // Library entries within the threshold whose D_res* are tried alone, nearest first, before a
  // population is drawn. Each costs one coarse screen when it fails, against NP evaluations for
  // a population, and near a grid target the second- or third-nearest entry often fits where the
  // nearest does not.
  std::size_t seeds = 4;
  // Before them, their blend: the D_res* averaged with weights 1 / (distance + 1 mm), which
  // between grid points is closer to the target's solution than any one entry, so it is feasible
  // more often than the nearest D_res* alone. It also centres the population's box.
  bool blend = true;
  // When none of those fits as it is: each of them again with the whole motion slowed down or
  // sped up (T1, T2, T3 scaled by 1 ± k·time_scale_step, k = 1, 2, …, alternating, up to
  // time_scale_steps scales), before a population is drawn. A target a centimetre from an entry's
  // mostly needs a slightly longer or shorter flight with the same poses; each scale costs one
  // coarse screen per seed when it fails (the scales × the seeds are about one population's
  // evaluations). 0: off. It makes warm plans faster (dlc_bench --table1 --time-scale-steps 0
  // against 8) and lands alike over held-out targets (docs/results/time_scaling.md). It was off
  // while the landing controller's 10 Hz torque filter made one of its plans bounce
  // (ControllerParameters::landing_tau_cutoff_hz).
  std::size_t time_scale_steps = 8;
  double time_scale_step = 0.01;
};

// The DE as the planner runs it: stop at the first feasible plan (fitness < 1), checked member
// by member, so that a warm start whose first members are feasible skips the rest.
inline optim::DeParameters planner_de_parameters() {
  optim::DeParameters de;
  de.stop_fitness = 1.0;
  de.stop_within_generation = true;
  return de;
}

struct PlannerParameters {
  optim::DeParameters de = planner_de_parameters();  // DE knobs
  // Population size NP. Larger explores more per generation (more robust on hard targets) but
  // each generation costs NP evaluations; 32 is where a smaller population fails markedly more
  // often and a larger one costs more time for few more successes. A motion may ask for more
  // (MotionSpec::min_population).
  std::size_t population = 32;
  // Initial population by Latin hypercube sampling (true) or uniformly at random (ablation).
  bool latin_hypercube = true;
  // Restart: when no feasible plan is found within this many generations, keep the best member
  // and redraw the rest (fresh LHS), until de.max_generations is spent in total. A population
  // that has collapsed onto an infeasible pocket rarely leaves it; a restart costs one
  // population's evaluations, and cuts short a search that needed longer. 0: the motion's
  // catalogue restart_generations (the window jump and the side-flip restart at 60), else never.
  std::size_t restart_generations = 0;
  JumpProblemOptions problem;
  std::uint64_t seed = 1;
  WarmStart warm_start;
};

struct PlanStats {
  double solve_ms = 0;
  std::size_t generations = 0;
  std::size_t evaluations = 0;
  std::uint64_t seed = 0;
  std::size_t threads = 1;
  bool warm_start = false;      // the initial population was seeded from a library entry
  std::string library_entry;    // its id (empty on a cold start)
  double library_distance = 0;  // target distance to that entry
  std::string stop_reason;
};

struct Plan {
  std::string motion;
  Target target;
  bool feasible = false;
  double fitness = 0;
  int violated_group = 0;  // 0 when feasible
  Evaluation evaluation;   // on the fine (2 ms) grid
  JumpProfile profile;
  JumpSetup setup;
  LandingPose landing;
  double grid_dt = 0.002;   // the trunk's integration grid of the evaluation (and of the export)
  double liftoff_lead = 0;  // s, the motion's (MotionSpec::liftoff_lead): for the robot's player
  Landing landing_mode = Landing::four_feet;  // the motion's: the feet the robot lands on
  JumpWaypoints d_res;
  PlanStats stats;
  std::vector<double> history;  // best fitness per generation (when recorded)
};

// Everything a planner needs that is loaded once: robot, catalogue, C-space.
struct PlannerContext {
  RobotModel model;
  MotionCatalogue catalogue;
  CSpaceSet cspace;
  // Loads robot, catalogue and C-space tables from a library_data directory.
  static PlannerContext load(const std::string& data_dir);
};

// A request that does not fit the motion (a target out of range, a heading the feet cannot
// push in, an inconsistent terrain): the message names the field.
struct BadRequest : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

// Plans one jump; throws BadRequest for an invalid request (an infeasible but valid one returns
// a plan with feasible = false and the violated group).
Plan plan_jump(const PlannerContext& ctx, const std::string& motion, const JumpRequest& request,
               const PlannerParameters& params, optim::ThreadPool* pool);
// The search for a request whose setup the caller made (make_jump_setup) and validated: what
// plan_jump does after its checks. The server prepares a request once on its I/O thread and
// plans it with this on a solver thread.
Plan plan_prepared(const PlannerContext& ctx, const std::string& motion, const JumpRequest& request,
                   const JumpSetup& setup, const PlannerParameters& params,
                   optim::ThreadPool* pool);
// The same on flat ground, with the plane chosen from the target and no range enforcement.
Plan plan_jump(const PlannerContext& ctx, const std::string& motion, const Target& target,
               const PlannerParameters& params, optim::ThreadPool* pool);

// The plan of given waypoints (D_res, JumpWaypoints::to_array()) without a search: the fine
// evaluation of exactly that decision vector at the request's target, as plan_jump would have
// exported it (a library entry replayed, for instance). Throws BadRequest like plan_jump.
Plan plan_from_waypoints(const PlannerContext& ctx, const std::string& motion,
                         const JumpRequest& request, const std::array<double, 12>& d_res,
                         const PlannerParameters& params);

}  // namespace dlc
