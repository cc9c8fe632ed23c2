#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dlc/optim/lhs.hpp"

namespace dlc::optim {

namespace {

void check_box(const Bounds& box) {
  if (box.lower.size() != box.upper.size()) {
    throw std::invalid_argument("sampling: lower and upper bounds differ in size");
  }
  for (std::size_t j = 0; j < box.size(); ++j) {
    if (!std::isfinite(box.lower[j]) || !std::isfinite(box.upper[j])) {
      throw std::invalid_argument("sampling: bounds must be finite");
    }
    if (box.lower[j] > box.upper[j]) {
      throw std::invalid_argument("sampling: lower bound above upper bound");
    }
  }
}

}  // namespace

std::vector<Vector> latin_hypercube(const Bounds& box, std::size_t n, Rng& rng) {
  check_box(box);
  const std::size_t dim = box.size();
  std::vector<Vector> samples(n, Vector(dim));
  if (n == 0) return samples;
  // Dimension-major draw order (permutation, then n offsets) fixes the random stream per seed.
  for (std::size_t j = 0; j < dim; ++j) {
    const double lo = box.lower[j];
    const double hi = box.upper[j];
    const double width = (hi - lo) / static_cast<double>(n);
    const std::vector<std::size_t> stratum = rng.permutation(n);
    for (std::size_t i = 0; i < n; ++i) {
      const double x = lo + (static_cast<double>(stratum[i]) + rng.uniform()) * width;
      // Rounding may land a hair past hi in the last stratum; never leave the box.
      samples[i][j] = std::min(x, hi);
    }
  }
  return samples;
}

std::vector<Vector> uniform_random(const Bounds& box, std::size_t n, Rng& rng) {
  check_box(box);
  const std::size_t dim = box.size();
  std::vector<Vector> samples(n, Vector(dim));
  for (auto& x : samples) {
    for (std::size_t j = 0; j < dim; ++j) x[j] = rng.uniform(box.lower[j], box.upper[j]);
  }
  return samples;
}

}  // namespace dlc::optim
