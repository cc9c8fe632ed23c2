#pragma once
// Seeded random numbers that are bit-identical across standard libraries: std::mt19937_64 is fully
// specified by the standard, but the std:: distributions are not, so we derive our own.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace dlc::optim {

// One step of splitmix64 (Steele/Lea/Vigna): a cheap bijective mixer used to derive seeds.
std::uint64_t splitmix64(std::uint64_t x);

class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  std::uint64_t seed() const { return seed_; }

  // Raw 64 random bits from the engine.
  std::uint64_t next_u64() { return engine_(); }
  // Uniform in [0, 1) with 53 random bits: (engine() >> 11) * 2^-53.
  double uniform();
  // Uniform in [lo, hi) for lo < hi (rounding is corrected so hi is never returned); lo if lo ==
  // hi.
  double uniform(double lo, double hi);
  // Unbiased uniform integer in [0, n) by rejection; throws std::invalid_argument for n == 0.
  std::size_t index(std::size_t n);
  // Uniformly random permutation of 0..n-1 (Fisher-Yates driven by index()).
  std::vector<std::size_t> permutation(std::size_t n);

  // A child generator seeded with derive_seed(seed(), stream). Depends only on the construction
  // seed, not on how many numbers were drawn, so children are reproducible in any order.
  Rng split(std::uint64_t stream) const { return Rng(derive_seed(seed_, stream)); }
  // splitmix64(seed ^ splitmix64(stream)): mixing the stream first avoids the symmetric collision
  // (seed a, stream b) == (seed b, stream a) that a plain seed ^ stream would have.
  static std::uint64_t derive_seed(std::uint64_t seed, std::uint64_t stream);

 private:
  std::uint64_t seed_;
  std::mt19937_64 engine_;
};

}  // namespace dlc::optim
