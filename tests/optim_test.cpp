// Unit tests for the generic optimizer toolkit (dlc::optim): RNG, thread pool, samplers and DE.
#include <algorithm>
#include <atomic>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <random>
#include <set>
#include <stdexcept>
#include <vector>

#include "dlc/optim/differential_evolution.hpp"
#include "dlc/optim/lhs.hpp"
#include "dlc/optim/population.hpp"
#include "dlc/optim/problem.hpp"
#include "dlc/optim/random.hpp"
#include "dlc/optim/thread_pool.hpp"

namespace {

using dlc::optim::Bounds;
using dlc::optim::DeParameters;
using dlc::optim::DeResult;
using dlc::optim::DifferentialEvolution;
using dlc::optim::Population;
using dlc::optim::Problem;
using dlc::optim::Rng;
using dlc::optim::ThreadPool;
using dlc::optim::Vector;
using Strategy = DeParameters::Strategy;

Bounds cube(std::size_t dim, double lo, double hi) {
  return Bounds{Vector(dim, lo), Vector(dim, hi)};
}

class Sphere : public Problem {
 public:
  Sphere(std::size_t dim, double half_width) : box_(cube(dim, -half_width, half_width)) {}
  std::size_t dimension() const override { return box_.size(); }
  Bounds bounds() const override { return box_; }
  double fitness(const Vector& x) const override {
    double s = 0.0;
    for (double v : x) s += v * v;
    return s;
  }

 private:
  Bounds box_;
};

class Rosenbrock : public Problem {
 public:
  Rosenbrock(std::size_t dim, double half_width) : box_(cube(dim, -half_width, half_width)) {}
  std::size_t dimension() const override { return box_.size(); }
  Bounds bounds() const override { return box_; }
  double fitness(const Vector& x) const override {
    double s = 0.0;
    for (std::size_t i = 0; i + 1 < x.size(); ++i) {
      const double a = x[i + 1] - x[i] * x[i];
      const double b = 1.0 - x[i];
      s += 100.0 * a * a + b * b;
    }
    return s;
  }

 private:
  Bounds box_;
};

Population lhs_population(const Problem& problem, std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  Population pop;
  pop.members = dlc::optim::latin_hypercube(problem.bounds(), n, rng);
  return pop;
}

DeResult run_de(const Problem& problem, DeParameters params, std::size_t np, std::uint64_t seed,
                ThreadPool* pool) {
  Rng rng(seed);
  Population pop;
  pop.members = dlc::optim::latin_hypercube(problem.bounds(), np, rng);
  return DifferentialEvolution(params).evolve(problem, std::move(pop), rng, pool);
}

}  // namespace

TEST_CASE("Rng is deterministic per seed and matches the standard engine", "[optim]") {
  Rng a(42), b(42), c(43);
  bool any_difference = false;
  for (int i = 0; i < 1000; ++i) {
    const double ua = a.uniform();
    REQUIRE(ua == b.uniform());
    if (ua != c.uniform()) any_difference = true;
    REQUIRE(ua >= 0.0);
    REQUIRE(ua < 1.0);
  }
  CHECK(any_difference);

  // std::mt19937_64 is fully specified: the 10000th output for the default seed is fixed.
  Rng d(5489u);
  for (int i = 0; i < 9999; ++i) d.next_u64();
  CHECK(d.next_u64() == 9981545732273789042ULL);

  // uniform() is exactly (engine() >> 11) * 2^-53, independent of the standard library.
  std::mt19937_64 engine(7);
  Rng e(7);
  for (int i = 0; i < 100; ++i)
    CHECK(e.uniform() == static_cast<double>(engine() >> 11) * 0x1.0p-53);
}

TEST_CASE("Rng ranges, index and permutation", "[optim]") {
  Rng rng(1);
  for (int i = 0; i < 1000; ++i) {
    const double u = rng.uniform(-2.0, 3.0);
    REQUIRE(u >= -2.0);
    REQUIRE(u < 3.0);
  }
  CHECK(rng.uniform(1.5, 1.5) == 1.5);
  CHECK_THROWS_AS(rng.index(0), std::invalid_argument);
  CHECK(rng.index(1) == 0);

  // index(n) hits every value with roughly equal frequency.
  std::vector<int> counts(7, 0);
  const int draws = 70000;
  for (int i = 0; i < draws; ++i) {
    const std::size_t k = rng.index(7);
    REQUIRE(k < 7);
    ++counts[k];
  }
  for (int c : counts) CHECK(std::abs(c - draws / 7) < 500);  // ~5 sigma

  for (std::size_t n : {0u, 1u, 2u, 10u, 257u}) {
    std::vector<std::size_t> p = rng.permutation(n);
    REQUIRE(p.size() == n);
    std::sort(p.begin(), p.end());
    for (std::size_t i = 0; i < n; ++i) REQUIRE(p[i] == i);
  }
  // Permutations actually shuffle and differ between draws.
  CHECK(rng.permutation(50) != rng.permutation(50));
}

TEST_CASE("Rng::split derives reproducible independent streams", "[optim]") {
  Rng parent(99);
  Rng c1 = parent.split(1);
  parent.uniform();  // drawing from the parent must not change its children
  Rng c1_again = parent.split(1);
  Rng c2 = parent.split(2);
  CHECK(c1.seed() == c1_again.seed());
  CHECK(c1.seed() != c2.seed());
  CHECK(c1.seed() != parent.seed());
  CHECK(c1.uniform() == c1_again.uniform());
  CHECK(Rng::derive_seed(1, 2) != Rng::derive_seed(2, 1));
}

TEST_CASE("ThreadPool runs every index exactly once", "[optim]") {
  for (std::size_t threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    REQUIRE(pool.size() == threads);
    for (std::size_t n : {0u, 1u, 7u, 1000u}) {
      std::vector<std::atomic<int>> hits(n);
      for (auto& h : hits) h = 0;
      pool.parallel_for(n, [&](std::size_t i) { hits[i].fetch_add(1); });
      for (std::size_t i = 0; i < n; ++i) {
        INFO("threads " << threads << " n " << n << " i " << i);
        REQUIRE(hits[i].load() == 1);
      }
    }
    // Many back-to-back small jobs (the DE usage pattern) must neither lose nor repeat work.
    std::atomic<long> sum{0};
    for (int rep = 0; rep < 500; ++rep) {
      pool.parallel_for(40, [&](std::size_t i) { sum += static_cast<long>(i); });
    }
    CHECK(sum.load() == 500L * (39 * 40 / 2));
  }
  CHECK(ThreadPool(0).size() >= 1);
}

TEST_CASE("ThreadPool rethrows exceptions and stays usable", "[optim]") {
  for (std::size_t threads : {1u, 2u, 4u}) {
    ThreadPool pool(threads);
    CHECK_THROWS_AS(pool.parallel_for(100,
                                      [](std::size_t i) {
                                        if (i == 37) throw std::runtime_error("boom");
                                      }),
                    std::runtime_error);
    std::atomic<int> count{0};
    pool.parallel_for(100, [&](std::size_t) { ++count; });
    CHECK(count.load() == 100);
  }
  // A nested call runs inline instead of deadlocking.
  ThreadPool pool(2);
  std::atomic<int> inner{0};
  pool.parallel_for(4, [&](std::size_t) { pool.parallel_for(3, [&](std::size_t) { ++inner; }); });
  CHECK(inner.load() == 12);
}

TEST_CASE("Latin hypercube puts one sample in every stratum of every dimension", "[optim]") {
  Rng rng(2024);
  for (std::size_t dim : {1u, 3u, 8u}) {
    for (std::size_t n : {1u, 2u, 5u, 40u, 101u}) {
      Bounds box;
      for (std::size_t j = 0; j < dim; ++j) {
        box.lower.push_back(-1.0 - static_cast<double>(j));
        box.upper.push_back(0.5 + 2.0 * static_cast<double>(j));
      }
      const auto samples = dlc::optim::latin_hypercube(box, n, rng);
      REQUIRE(samples.size() == n);
      for (std::size_t j = 0; j < dim; ++j) {
        std::vector<int> per_stratum(n, 0);
        for (const Vector& x : samples) {
          REQUIRE(x.size() == dim);
          REQUIRE(x[j] >= box.lower[j]);
          REQUIRE(x[j] <= box.upper[j]);
          const double t = (x[j] - box.lower[j]) / (box.upper[j] - box.lower[j]);
          const auto k = std::min(n - 1, static_cast<std::size_t>(t * static_cast<double>(n)));
          ++per_stratum[k];
        }
        INFO("dim " << dim << " n " << n << " j " << j);
        for (int c : per_stratum) REQUIRE(c == 1);
      }
    }
  }
  CHECK(dlc::optim::latin_hypercube(cube(3, 0, 1), 0, rng).empty());
}

TEST_CASE("Latin hypercube handles fixed dimensions and is seed-deterministic", "[optim]") {
  const Bounds box{{0.0, 2.0, -1.0}, {1.0, 2.0, 1.0}};
  Rng a(5), b(5), c(6);
  const auto sa = dlc::optim::latin_hypercube(box, 10, a);
  const auto sb = dlc::optim::latin_hypercube(box, 10, b);
  const auto sc = dlc::optim::latin_hypercube(box, 10, c);
  CHECK(sa == sb);
  CHECK(sa != sc);
  for (const Vector& x : sa) CHECK(x[1] == 2.0);
  CHECK_THROWS_AS(dlc::optim::latin_hypercube(Bounds{{1.0}, {0.0}}, 3, a), std::invalid_argument);
}

TEST_CASE("uniform_random stays in bounds", "[optim]") {
  const Bounds box{{-3.0, 0.0, 5.0}, {-1.0, 10.0, 5.0}};
  Rng rng(11);
  const auto samples = dlc::optim::uniform_random(box, 500, rng);
  REQUIRE(samples.size() == 500);
  double min0 = 1e9, max0 = -1e9;
  for (const Vector& x : samples) {
    REQUIRE(x.size() == 3);
    for (std::size_t j = 0; j < 3; ++j) {
      REQUIRE(x[j] >= box.lower[j]);
      REQUIRE(x[j] <= box.upper[j]);
    }
    CHECK(x[2] == 5.0);
    min0 = std::min(min0, x[0]);
    max0 = std::max(max0, x[0]);
  }
  // Actually spread over the range, not stuck at one value.
  CHECK(min0 < -2.9);
  CHECK(max0 > -1.1);
}

TEST_CASE("Population best and evaluate", "[optim]") {
  const Sphere sphere(2, 5.0);
  Population pop;
  pop.members = {{3.0, 0.0}, {1.0, 1.0}, {0.0, -1.0}, {2.0, 2.0}};
  CHECK_THROWS_AS(pop.best(), std::logic_error);
  ThreadPool pool(2);
  dlc::optim::evaluate(sphere, pop, &pool);
  REQUIRE(pop.fitness == std::vector<double>{9.0, 2.0, 1.0, 8.0});
  CHECK(pop.best() == 2);
  pop.fitness = {std::nan(""), 4.0, 4.0, 5.0};  // NaN never wins, ties keep the first
  CHECK(pop.best() == 1);
  Population serial;
  serial.members = pop.members;
  dlc::optim::evaluate(sphere, serial, nullptr);
  CHECK(serial.fitness == std::vector<double>{9.0, 2.0, 1.0, 8.0});
}

TEST_CASE("Default repair clamps to the bounds", "[optim]") {
  const Sphere sphere(3, 1.0);
  Vector x{-2.0, 0.5, 7.0};
  sphere.repair(x);
  CHECK(x == Vector{-1.0, 0.5, 1.0});
}

// Configurations that solved all of 200 seeds in an offline check. Plain current_to_best1bin and
// best1bin (no jDE) stagnate on a few percent of seeds, so they are not asserted here.
TEST_CASE("DE finds the sphere optimum with every strategy", "[optim]") {
  const Sphere sphere(10, 5.0);
  struct Case {
    Strategy strategy;
    bool self_adaptive;
  };
  for (const Case c : {Case{Strategy::current_to_best1bin, true}, Case{Strategy::rand1bin, false},
                       Case{Strategy::rand1bin, true}, Case{Strategy::best1bin, true}}) {
    DeParameters params;
    params.strategy = c.strategy;
    params.self_adaptive = c.self_adaptive;
    params.max_generations = 3000;
    params.stop_fitness = 1e-10;
    const DeResult r = run_de(sphere, params, 40, 123, nullptr);
    INFO("strategy " << static_cast<int>(c.strategy) << " jDE " << c.self_adaptive
                     << " generations " << r.generations);
    CHECK(r.best_fitness < 1e-8);
    CHECK(r.stop_reason == DeResult::StopReason::reached_target);
    CHECK(sphere.fitness(r.best) == r.best_fitness);
    CHECK(r.evaluations == 40 * (r.generations + 1));
  }
}

// best1bin is left out: it converges into the local minimum of 4-D Rosenbrock on ~13% of seeds.
TEST_CASE("DE finds the Rosenbrock optimum", "[optim]") {
  const Rosenbrock rosenbrock(4, 2.0);
  struct Case {
    Strategy strategy;
    bool self_adaptive;
  };
  for (const Case c : {Case{Strategy::current_to_best1bin, true}, Case{Strategy::rand1bin, false},
                       Case{Strategy::rand1bin, true}}) {
    for (std::uint64_t seed : {1u, 2u}) {
      DeParameters params;
      params.strategy = c.strategy;
      params.self_adaptive = c.self_adaptive;
      params.max_generations = 3000;
      params.stop_fitness = 1e-12;
      const DeResult r = run_de(rosenbrock, params, 40, seed, nullptr);
      INFO("strategy " << static_cast<int>(c.strategy) << " jDE " << c.self_adaptive << " seed "
                       << seed << " generations " << r.generations << " fitness "
                       << r.best_fitness);
      REQUIRE(r.best.size() == 4);
      for (double v : r.best) CHECK(std::abs(v - 1.0) < 1e-3);
    }
  }
}

TEST_CASE("DE is deterministic per seed and independent of the thread count", "[optim]") {
  const Rosenbrock rosenbrock(6, 2.0);
  DeParameters params;
  params.max_generations = 150;
  params.stop_fitness = -std::numeric_limits<double>::infinity();
  params.record_history = true;
  for (Strategy s : {Strategy::current_to_best1bin, Strategy::rand1bin, Strategy::best1bin}) {
    params.strategy = s;
    ThreadPool one(1), three(3);
    const DeResult serial = run_de(rosenbrock, params, 30, 77, nullptr);
    const DeResult again = run_de(rosenbrock, params, 30, 77, &one);
    const DeResult threaded = run_de(rosenbrock, params, 30, 77, &three);
    const DeResult other_seed = run_de(rosenbrock, params, 30, 78, &three);
    CHECK(serial.best == again.best);
    CHECK(serial.best == threaded.best);
    CHECK(serial.history == threaded.history);
    CHECK(serial.best_fitness == threaded.best_fitness);
    CHECK(serial.best != other_seed.best);
    CHECK(serial.history != other_seed.history);
    CHECK(serial.generations == 150);
    CHECK(serial.stop_reason == DeResult::StopReason::max_generations);
    REQUIRE(serial.history.size() == 151);
    // Greedy selection is elitist: the best never gets worse.
    for (std::size_t g = 1; g < serial.history.size(); ++g) {
      CHECK(serial.history[g] <= serial.history[g - 1]);
    }
    CHECK(serial.history.back() < serial.history.front());
  }
}

TEST_CASE("DE stops as soon as stop_fitness is reached", "[optim]") {
  const Sphere sphere(10, 5.0);
  DeParameters params;
  params.max_generations = 3000;
  params.stop_fitness = 1e-2;
  params.record_history = true;
  const DeResult r = run_de(sphere, params, 30, 5, nullptr);
  CHECK(r.stop_reason == DeResult::StopReason::reached_target);
  CHECK(r.generations > 0);
  CHECK(r.generations < params.max_generations);
  CHECK(r.best_fitness <= 1e-2);
  REQUIRE(r.history.size() == r.generations + 1);
  CHECK(r.history.back() == r.best_fitness);
  CHECK(r.history[r.history.size() - 2] > 1e-2);  // not one generation later than needed

  // A target met by the initial population costs no generation at all.
  params.stop_fitness = 1e300;
  const DeResult init_only = run_de(sphere, params, 30, 5, nullptr);
  CHECK(init_only.generations == 0);
  CHECK(init_only.evaluations == 30);
  CHECK(init_only.stop_reason == DeResult::StopReason::reached_target);
}

TEST_CASE("DE can stop within a generation at the same member for any thread count", "[optim]") {
  const Sphere sphere(10, 5.0);
  DeParameters params;
  params.max_generations = 3000;
  params.stop_fitness = 1e-2;
  const DeResult whole = run_de(sphere, params, 30, 5, nullptr);
  params.stop_within_generation = true;
  ThreadPool three(3);
  const DeResult serial = run_de(sphere, params, 30, 5, nullptr);
  const DeResult threaded = run_de(sphere, params, 30, 5, &three);
  CHECK(serial.stop_reason == DeResult::StopReason::reached_target);
  CHECK(serial.best_fitness <= 1e-2);
  // The same trials as the whole-generation run up to the one that reaches the target: the same
  // generation, fewer evaluations.
  CHECK(serial.generations == whole.generations);
  CHECK(serial.evaluations < whole.evaluations);
  CHECK(serial.evaluations > whole.evaluations - 30);
  CHECK(threaded.best == serial.best);
  CHECK(threaded.evaluations == serial.evaluations);
  CHECK(threaded.generations == serial.generations);

  // A target the first member meets: one evaluation, whatever the threads.
  params.stop_fitness = 1e300;
  CHECK(run_de(sphere, params, 30, 5, nullptr).evaluations == 1);
  CHECK(run_de(sphere, params, 30, 5, &three).evaluations == 1);
}

TEST_CASE("DE honours the deadline", "[optim]") {
  const Sphere sphere(5, 5.0);
  DeParameters params;
  params.stop_fitness = -std::numeric_limits<double>::infinity();
  params.max_generations = 1000000000;
  params.deadline = std::chrono::steady_clock::now() - std::chrono::seconds(1);
  const DeResult past = run_de(sphere, params, 20, 3, nullptr);
  CHECK(past.stop_reason == DeResult::StopReason::deadline);
  CHECK(past.generations == 0);
  CHECK(past.evaluations == 20);
  CHECK(past.best.size() == 5);
  CHECK(std::isfinite(past.best_fitness));

  const auto start = std::chrono::steady_clock::now();
  params.deadline = start + std::chrono::milliseconds(30);
  const DeResult soon = run_de(sphere, params, 20, 3, nullptr);
  const auto elapsed = std::chrono::steady_clock::now() - start;
  CHECK(soon.stop_reason == DeResult::StopReason::deadline);
  CHECK(soon.generations > 0);
  CHECK(elapsed < std::chrono::seconds(1));
}

namespace {

// Bounds [-5, 5]^3 but the feasible set is the sub-box [0.5, 1]^3; records violations of it.
class SubBoxProblem : public Problem {
 public:
  std::size_t dimension() const override { return 3; }
  Bounds bounds() const override { return cube(3, -5.0, 5.0); }
  double fitness(const Vector& x) const override {
    ++calls;
    for (double v : x) {
      if (v < 0.5 || v > 1.0) ++outside;
    }
    double s = 0.0;
    for (double v : x) s += (v + 2.0) * (v + 2.0);  // unconstrained optimum lies outside
    return s;
  }
  void repair(Vector& x) const override {
    ++repairs;
    for (double& v : x) v = std::clamp(v, 0.5, 1.0);
  }
  mutable std::atomic<long> calls{0};
  mutable std::atomic<long> outside{0};
  mutable std::atomic<long> repairs{0};
};

}  // namespace

TEST_CASE("DE evaluates only repaired points", "[optim]") {
  SubBoxProblem problem;
  DeParameters params;
  params.max_generations = 100;
  params.stop_fitness = -std::numeric_limits<double>::infinity();
  ThreadPool pool(2);
  const DeResult r = run_de(problem, params, 12, 9, &pool);
  CHECK(problem.outside.load() == 0);
  CHECK(problem.calls.load() == static_cast<long>(r.evaluations));
  CHECK(r.evaluations == 12 * 101);
  CHECK(problem.repairs.load() >= static_cast<long>(r.evaluations));
  // The constrained optimum is the sub-box corner nearest -2.
  for (double v : r.best) CHECK(v == Approx(0.5).margin(1e-9));
}

TEST_CASE("DE uses an evaluated population as is", "[optim]") {
  const Sphere sphere(4, 5.0);
  Population pop = lhs_population(sphere, 10, 1);
  pop.fitness.assign(10, 0.5);  // fake values: re-evaluating would reveal the true ones
  DeParameters params;
  params.stop_fitness = 1.0;
  Rng rng(1);
  const DeResult r = DifferentialEvolution(params).evolve(sphere, pop, rng, nullptr);
  CHECK(r.evaluations == 0);
  CHECK(r.generations == 0);
  CHECK(r.best_fitness == 0.5);
  CHECK(r.best == pop.members[0]);

  dlc::optim::evaluate(sphere, pop, nullptr);
  params.stop_fitness = -std::numeric_limits<double>::infinity();
  params.max_generations = 7;
  const DeResult r2 = DifferentialEvolution(params).evolve(sphere, pop, rng, nullptr);
  CHECK(r2.evaluations == 70);
  CHECK(r2.best_fitness <= pop.fitness[pop.best()]);
}

TEST_CASE("DE rejects invalid setups", "[optim]") {
  DeParameters bad;
  bad.CR = 1.5;
  CHECK_THROWS_AS(DifferentialEvolution(bad), std::invalid_argument);
  bad.CR = 0.9;
  bad.F = 0.0;
  CHECK_THROWS_AS(DifferentialEvolution(bad), std::invalid_argument);

  const Sphere sphere(2, 1.0);
  DeParameters params;
  params.strategy = Strategy::rand1bin;
  Rng rng(0);
  CHECK_THROWS_AS(
      DifferentialEvolution(params).evolve(sphere, lhs_population(sphere, 3, 0), rng, nullptr),
      std::invalid_argument);
  Population wrong_dim;
  wrong_dim.members.assign(5, Vector(3, 0.0));
  CHECK_THROWS_AS(DifferentialEvolution(params).evolve(sphere, wrong_dim, rng, nullptr),
                  std::invalid_argument);
}
