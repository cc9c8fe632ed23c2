#include <algorithm>
#include <atomic>
#include <chrono>
#include <initializer_list>
#include <limits>
#include <optional>
#include <stdexcept>
#include <utility>

#include "dlc/optim/differential_evolution.hpp"
#include "dlc/optim/thread_pool.hpp"

namespace dlc::optim {

namespace {

// jDE constants from Brest et al. 2006.
constexpr double kTauF = 0.1;
constexpr double kTauCR = 0.1;
constexpr double kFMin = 0.1;
constexpr double kFMax = 1.0;

// A random member index different from every index in `taken`.
std::size_t draw_distinct(Rng& rng, std::size_t n, std::initializer_list<std::size_t> taken) {
  for (;;) {
    const std::size_t r = rng.index(n);
    if (std::find(taken.begin(), taken.end(), r) == taken.end()) return r;
  }
}

// Evaluates the members like evaluate(), with two early stops:
// * once the deadline has passed the members not started yet are skipped: a generation of slow
//   evaluations cannot overrun the deadline by more than one evaluation per thread;
// * stop_within_generation: the first member (in index order) at or below stop_fitness ends the
//   evaluation, and the members after it count as skipped even where a thread has evaluated them
//   already. A member is skipped only behind one that reached the target, so every member
//   before the first such one is evaluated, whatever the threads' order: the same members for
//   any number of threads.
// Skipped members keep evaluated[i] = 0 and fitness +inf.
struct EvaluationRun {
  std::size_t count = 0;      // members evaluated
  bool reached_stop = false;  // a member reached stop_fitness (stop_within_generation)
};
EvaluationRun evaluate_until(const Problem& problem, Population& members,
                             std::vector<unsigned char>& evaluated, ThreadPool* pool,
                             const DeParameters& p,
                             std::optional<std::chrono::steady_clock::time_point> deadline) {
  const std::size_t n = members.members.size();
  members.fitness.assign(n, std::numeric_limits<double>::infinity());
  evaluated.assign(n, 0);
  std::atomic<std::size_t> first_reached{n};
  const auto body = [&](std::size_t i) {
    if (i > first_reached.load(std::memory_order_relaxed)) return;
    if (deadline && std::chrono::steady_clock::now() >= *deadline) return;
    const double f = problem.fitness(members.members[i]);
    members.fitness[i] = f;
    evaluated[i] = 1;
    if (p.stop_within_generation && f <= p.stop_fitness) {
      std::size_t seen = first_reached.load(std::memory_order_relaxed);
      while (i < seen && !first_reached.compare_exchange_weak(seen, i)) {
      }
    }
  };
  if (pool) {
    pool->parallel_for(n, body);
  } else {
    for (std::size_t i = 0; i < n; ++i) body(i);
  }
  EvaluationRun run;
  const std::size_t last = first_reached.load();
  run.reached_stop = last < n;
  for (std::size_t i = 0; i < n; ++i) {
    if (i > last) {
      evaluated[i] = 0;
      members.fitness[i] = std::numeric_limits<double>::infinity();
    }
    run.count += evaluated[i];
  }
  return run;
}

}  // namespace

DifferentialEvolution::DifferentialEvolution(DeParameters parameters) : parameters_(parameters) {
  if (!(parameters_.F > 0.0 && parameters_.F <= 2.0)) {
    throw std::invalid_argument("DifferentialEvolution: F must lie in (0, 2]");
  }
  if (!(parameters_.CR >= 0.0 && parameters_.CR <= 1.0)) {
    throw std::invalid_argument("DifferentialEvolution: CR must lie in [0, 1]");
  }
}

// Throws std::invalid_argument for a problem or population evolve() cannot work with.
static void check_evolve_inputs(const Bounds& box, std::size_t dim, const Population& population,
                                std::size_t min_np) {
  const std::size_t np = population.size();
  if (dim == 0 || box.lower.size() != dim || box.upper.size() != dim) {
    throw std::invalid_argument("DifferentialEvolution: bad problem dimension or bounds");
  }
  for (std::size_t j = 0; j < dim; ++j) {
    if (!(box.lower[j] <= box.upper[j])) {
      throw std::invalid_argument("DifferentialEvolution: lower bound above upper bound");
    }
  }
  if (np < min_np) throw std::invalid_argument("DifferentialEvolution: population too small");
  for (const Vector& x : population.members) {
    if (x.size() != dim) throw std::invalid_argument("DifferentialEvolution: member dimension");
  }
  if (!population.fitness.empty() && population.fitness.size() != np) {
    throw std::invalid_argument("DifferentialEvolution: fitness size differs from members");
  }
}

DeResult DifferentialEvolution::evolve(const Problem& problem, Population population, Rng& rng,
                                       ThreadPool* pool) const {
  const DeParameters& p = parameters_;
  using Stop = DeResult::StopReason;
  const std::size_t np = population.size();
  const std::size_t dim = problem.dimension();
  const Bounds box = problem.bounds();
  const std::size_t min_np = p.strategy == Strategy::rand1bin ? 4 : 3;

  check_evolve_inputs(box, dim, population, min_np);

  DeResult result;
  std::vector<unsigned char> evaluated;
  if (population.fitness.empty()) {
    for (Vector& x : population.members) problem.repair(x);
    // (The deadline applies from the first generation on: every run has an initial population.)
    result.evaluations +=
        evaluate_until(problem, population, evaluated, pool, p, std::nullopt).count;
  }

  std::vector<double> member_f(np, p.F);
  std::vector<double> member_cr(np, p.CR);
  std::vector<double> trial_f(np);
  std::vector<double> trial_cr(np);
  Population trials;
  trials.members.assign(np, Vector(dim));
  trials.fitness.assign(np, 0.0);

  std::size_t best = population.best();
  if (p.record_history) result.history.push_back(population.fitness[best]);

  for (;;) {
    if (population.fitness[best] <= p.stop_fitness) {
      result.stop_reason = Stop::reached_target;
      break;
    }
    if (result.generations >= p.max_generations) {
      result.stop_reason = Stop::max_generations;
      break;
    }
    if (p.deadline && std::chrono::steady_clock::now() >= *p.deadline) {
      result.stop_reason = Stop::deadline;
      break;
    }

    // Build all trials serially: the random stream must not depend on evaluation order.
    const Vector& x_best = population.members[best];
    for (std::size_t i = 0; i < np; ++i) {
      double f = member_f[i];
      double cr = member_cr[i];
      if (p.self_adaptive) {
        if (rng.uniform() < kTauF) f = kFMin + (kFMax - kFMin) * rng.uniform();
        if (rng.uniform() < kTauCR) cr = rng.uniform();
      }
      trial_f[i] = f;
      trial_cr[i] = cr;

      const Vector& x_i = population.members[i];
      const std::size_t r1 = draw_distinct(rng, np, {i});
      const std::size_t r2 = draw_distinct(rng, np, {i, r1});
      const Vector* base = nullptr;
      const Vector* diff_a = nullptr;
      const Vector* diff_b = nullptr;
      const Vector* toward = nullptr;  // current_to_best only
      switch (p.strategy) {
        case Strategy::rand1bin: {
          const std::size_t r3 = draw_distinct(rng, np, {i, r1, r2});
          base = &population.members[r1];
          diff_a = &population.members[r2];
          diff_b = &population.members[r3];
          break;
        }
        case Strategy::best1bin:
          base = &x_best;
          diff_a = &population.members[r1];
          diff_b = &population.members[r2];
          break;
        case Strategy::current_to_best1bin:
          base = &x_i;
          toward = &x_best;
          diff_a = &population.members[r1];
          diff_b = &population.members[r2];
          break;
      }

      Vector& trial = trials.members[i];
      const std::size_t jrand = rng.index(dim);
      for (std::size_t j = 0; j < dim; ++j) {
        // Draw for every j (also jrand) so the stream consumption per member is fixed.
        const bool from_mutant = rng.uniform() < cr || j == jrand;
        if (!from_mutant) {
          trial[j] = x_i[j];
          continue;
        }
        double v = (*base)[j] + f * ((*diff_a)[j] - (*diff_b)[j]);
        if (toward) v += f * ((*toward)[j] - x_i[j]);
        const double lo = box.lower[j];
        const double hi = box.upper[j];
        if (v < lo) {
          v = 0.5 * (lo + (*base)[j]);
        } else if (v > hi) {
          v = 0.5 * (hi + (*base)[j]);
        }
        // A base outside the box (possible for a caller-supplied population) is clamped.
        trial[j] = std::clamp(v, lo, hi);
      }
      problem.repair(trial);
    }

    const EvaluationRun run = evaluate_until(problem, trials, evaluated, pool, p, p.deadline);
    result.evaluations += run.count;
    if (run.count < np && !run.reached_stop) {
      // The deadline came within the generation: keep what was evaluated.
      for (std::size_t i = 0; i < np; ++i)
        if (evaluated[i] && not_worse(trials.fitness[i], population.fitness[i])) {
          std::swap(population.members[i], trials.members[i]);
          population.fitness[i] = trials.fitness[i];
        }
      best = population.best();  // not a completed generation: no history entry
      result.stop_reason = Stop::deadline;
      break;
    }
    // A generation cut short by the stop criterion counts (its skipped trials have fitness +inf
    // and replace nobody).
    ++result.generations;

    for (std::size_t i = 0; i < np; ++i) {
      if (not_worse(trials.fitness[i], population.fitness[i])) {
        std::swap(population.members[i], trials.members[i]);  // keeps both buffers allocated
        population.fitness[i] = trials.fitness[i];
        member_f[i] = trial_f[i];
        member_cr[i] = trial_cr[i];
      }
    }
    best = population.best();
    if (p.record_history) result.history.push_back(population.fitness[best]);
  }

  result.best = population.members[best];
  result.best_fitness = population.fitness[best];
  result.population = std::move(population);
  return result;
}

}  // namespace dlc::optim
