#include <algorithm>
#include <stdexcept>

#include "dlc/optim/problem.hpp"

namespace dlc::optim {

void Problem::repair(Vector& x) const {
  const Bounds box = bounds();
  if (x.size() != box.size()) throw std::invalid_argument("Problem::repair: dimension mismatch");
  for (std::size_t j = 0; j < x.size(); ++j) x[j] = std::clamp(x[j], box.lower[j], box.upper[j]);
}

}  // namespace dlc::optim
