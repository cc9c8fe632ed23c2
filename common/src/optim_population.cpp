#include <stdexcept>

#include "dlc/optim/population.hpp"
#include "dlc/optim/thread_pool.hpp"

namespace dlc::optim {

std::size_t Population::best() const {
  if (!evaluated()) throw std::logic_error("Population::best: population is empty or unevaluated");
  std::size_t best = 0;
  for (std::size_t i = 1; i < fitness.size(); ++i) {
    // Strictly better only, so the first of equal members wins.
    if (!not_worse(fitness[best], fitness[i])) best = i;
  }
  return best;
}

void evaluate(const Problem& problem, Population& population, ThreadPool* pool) {
  population.fitness.resize(population.members.size());
  const auto body = [&](std::size_t i) {
    population.fitness[i] = problem.fitness(population.members[i]);
  };
  if (pool) {
    pool->parallel_for(population.members.size(), body);
  } else {
    for (std::size_t i = 0; i < population.members.size(); ++i) body(i);
  }
}

}  // namespace dlc::optim
