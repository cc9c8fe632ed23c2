#pragma once
// A set of candidate vectors and, once evaluated, their fitness (index-aligned).
#include <cmath>
#include <cstddef>
#include <vector>

#include "dlc/optim/problem.hpp"

namespace dlc::optim {

class ThreadPool;

struct Population {
  std::vector<Vector> members;
  std::vector<double> fitness;  // empty until evaluated, then fitness[i] belongs to members[i]

  std::size_t size() const { return members.size(); }
  bool evaluated() const { return !members.empty() && fitness.size() == members.size(); }
  // Index of the lowest fitness (first one on ties; NaN counts as worse than any number). Throws
  // std::logic_error unless evaluated().
  std::size_t best() const;
};

// True if fitness a is at least as good as b. NaN is worse than every number, so a NaN member is
// always replaced and a NaN trial never wins.
inline bool not_worse(double a, double b) {
  return std::isnan(b) || (!std::isnan(a) && a <= b);
}

// Sets population.fitness[i] = problem.fitness(members[i]) for all i, in parallel through pool
// (nullptr = serial). Members are evaluated as they are (no repair).
void evaluate(const Problem& problem, Population& population, ThreadPool* pool);

}  // namespace dlc::optim
