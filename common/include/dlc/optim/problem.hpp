#pragma once
// A problem (pagmo2 style): box bounds, a thread-safe fitness, and an optional repair that keeps a
// candidate inside the problem's feasible search space (e.g. the C-space). Lower fitness is better.
#include <cstddef>
#include <vector>

namespace dlc::optim {

using Vector = std::vector<double>;

struct Bounds {
  Vector lower;
  Vector upper;
  std::size_t size() const { return lower.size(); }
};

class Problem {
 public:
  virtual ~Problem() = default;
  virtual std::size_t dimension() const = 0;
  virtual Bounds bounds() const = 0;
  // Must be safe to call concurrently from several threads on different x.
  virtual double fitness(const Vector& x) const = 0;
  // Moves x into the search space; the default clamps to the bounds.
  virtual void repair(Vector& x) const;
};

}  // namespace dlc::optim
