#pragma once
// Initial-population samplers over a box.
#include <cstddef>
#include <vector>

#include "dlc/optim/problem.hpp"
#include "dlc/optim/random.hpp"

namespace dlc::optim {

// Latin hypercube sample of n points: every dimension is cut into n equal strata and each stratum
// holds exactly one point, at a uniformly random position inside it; strata are paired across
// dimensions by an independent random permutation per dimension. Covers every coordinate range
// evenly even for small n, which random init does not. Dimensions with lower == upper get that
// constant. Throws std::invalid_argument for mismatched sizes, non-finite bounds or lower > upper.
std::vector<Vector> latin_hypercube(const Bounds& box, std::size_t n, Rng& rng);

// n independent uniform points in the box (the baseline for ablation benchmarks).
std::vector<Vector> uniform_random(const Bounds& box, std::size_t n, Rng& rng);

}  // namespace dlc::optim
