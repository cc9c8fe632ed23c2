#pragma once
// Differential evolution (Storn & Price 1997) with optional jDE self-adaptation (Brest et al.
// 2006). Each generation draws all random numbers serially, then evaluates the trials in parallel,
// so a run is bit-identical for a given seed whatever the thread count.
#include <chrono>
#include <cstddef>
#include <limits>
#include <optional>
#include <vector>

#include "dlc/optim/population.hpp"
#include "dlc/optim/problem.hpp"
#include "dlc/optim/random.hpp"

namespace dlc::optim {

class ThreadPool;

struct DeParameters {
  // How a mutant v is built for target x_i (r1, r2, r3 distinct random members, all != i):
  //   rand1bin:            v = x_r1 + F (x_r2 - x_r3). Most explorative and robust on multimodal
  //                        landscapes, slowest to converge. Needs at least 4 members.
  //   best1bin:            v = x_best + F (x_r1 - x_r2). Fastest on smooth unimodal problems but
  //                        collapses onto the current best, so it can stall in a local minimum.
  //   current_to_best1bin: v = x_i + F (x_best - x_i) + F (x_r1 - x_r2). Pulls towards the best
  //                        while keeping each member's own position: a good speed/robustness
  //                        compromise and the default.
  enum class Strategy { rand1bin, best1bin, current_to_best1bin };
  Strategy strategy = Strategy::current_to_best1bin;

  // Differential weight (the step scale of mutations), in (0, 2]. Small F converges fast but may
  // stagnate prematurely; large F explores more and needs more generations. With self_adaptive this
  // is only the initial per-member value.
  double F = 0.6;

  // Crossover rate in [0, 1]: the probability that a trial component comes from the mutant. High CR
  // (~0.9) suits coupled, non-separable problems such as trajectories; low CR changes few
  // coordinates at a time and is only fast on separable ones. With self_adaptive this is only the
  // initial per-member value.
  double CR = 0.9;

  // jDE: every member carries its own F and CR; for each trial they are redrawn with probability
  // 0.1 (F uniform in [0.1, 1.0], CR uniform in [0, 1]) and kept only if the trial wins. Removes
  // most of the need to tune F/CR per problem at a small cost in peak speed on problems they fit
  // well.
  bool self_adaptive = true;

  // Hard budget: at most population size * max_generations evaluations after the initial ones.
  // Bounds the worst-case solve time; too small returns poorer solutions.
  std::size_t max_generations = 300;

  // Stop as soon as the best fitness is <= this (checked after the initial evaluation and after
  // every generation, or every member, see stop_within_generation). The main lever for solve time
  // when "good enough" is known, e.g. a fitness scale where < 1 means feasible. Use -infinity to
  // always run the full budget.
  double stop_fitness = 1.0;

  // false: the stop criterion is checked between generations only, so every generation (and the
  // initial population) is evaluated in full. true: the run also ends at the first member, in
  // index order, whose fitness reaches it (the rest of its generation counts as not evaluated).
  // Saves most of a generation when the target is reached early, as from a warm start near a
  // solution; the result is the same for any number of threads (members after that one may have
  // been evaluated by other threads already; their results are dropped).
  bool stop_within_generation = false;

  // Wall-clock limit, checked before each generation and before each evaluation of a generation:
  // once it has passed, the trials not yet evaluated are skipped, the evaluated ones take part in
  // selection and the run stops (overrun: at most one evaluation per thread). Runs that stop here
  // are not reproducible across machines.
  std::optional<std::chrono::steady_clock::time_point> deadline;

  // Record the best fitness after initialization and after each generation in DeResult::history
  // (for convergence plots; costs one double per generation).
  bool record_history = false;
};

struct DeResult {
  Vector best;
  double best_fitness = std::numeric_limits<double>::infinity();
  std::size_t generations = 0;  // completed generations
  std::size_t evaluations = 0;  // fitness calls made by evolve (initial ones included)
  enum class StopReason {
    reached_target,
    max_generations,
    deadline
  } stop_reason = StopReason::max_generations;
  // Best fitness after init and after each generation (size generations + 1) if record_history.
  std::vector<double> history;
  Population population;  // the final population, with its fitness
};

class DifferentialEvolution {
 public:
  using Parameters = DeParameters;
  using Strategy = DeParameters::Strategy;

  // Throws std::invalid_argument for F outside (0, 2] or CR outside [0, 1].
  explicit DifferentialEvolution(DeParameters parameters = {});

  const DeParameters& parameters() const { return parameters_; }

  // Evolves population on problem until a stop condition of the parameters holds; before every
  // generation they are checked in the order stop_fitness, max_generations, deadline.
  // If population is unevaluated (fitness empty), its members are repaired and evaluated first,
  // counting towards evaluations; if it is evaluated (fitness.size() == members.size()) it is used
  // as is. Trials leave the box through mutation; an out-of-box component is set to the midpoint
  // between the violated bound and the mutation's base vector (x_r1, x_best or x_i, see
  // Strategy), which keeps the search moving towards the edge without piling points onto it.
  // Then problem.repair(trial) runs, so every evaluated point has been repaired. Selection is
  // greedy: a trial replaces its target if its fitness is <= the target's.
  // Throws std::invalid_argument for a population too small for the strategy (4 for rand1bin,
  // 3 otherwise) or with members of the wrong dimension.
  DeResult evolve(const Problem& problem, Population population, Rng& rng, ThreadPool* pool) const;

 private:
  DeParameters parameters_;
};

}  // namespace dlc::optim
