#include "dlc_fault/fault_decider.hpp"

namespace dlc::fault {
namespace {

// splitmix64: a small generator whose output is fully specified, so a seed gives the same
// decisions with any compiler and standard library.
std::uint64_t splitmix64(std::uint64_t* state) {
  std::uint64_t z = (*state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

}  // namespace

std::uint64_t direction_seed(std::uint64_t seed, std::uint64_t direction) {
  std::uint64_t s = seed ^ (0xD1B54A32D192ED03ull * (direction + 1));
  return splitmix64(&s);
}

FaultDecider::FaultDecider(const FaultSettings& settings, std::uint64_t seed)
    : settings_(settings), state_(seed) {}

std::uint64_t FaultDecider::next_u64() {
  return splitmix64(&state_);
}

double FaultDecider::next_unit() {
  return static_cast<double>(next_u64() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
}

FaultDecision FaultDecider::next(std::size_t size) {
  // Seven draws per datagram, whatever is decided.
  const double u_loss = next_unit(), u_corrupt = next_unit(), u_duplicate = next_unit(),
               u_reorder = next_unit(), u_jitter = next_unit(), u_duplicate_jitter = next_unit();
  const std::uint64_t bit_draw = next_u64();

  FaultDecision d;
  d.drop = u_loss < settings_.loss;
  if (d.drop) return d;
  d.corrupt = size > 0 && u_corrupt < settings_.corrupt;
  if (d.corrupt) d.corrupt_bit = static_cast<std::size_t>(bit_draw % (8 * size));
  d.duplicate = u_duplicate < settings_.duplicate;
  d.reorder = u_reorder < settings_.reorder;
  d.delay_ms = settings_.delay_ms + u_jitter * settings_.jitter_ms +
               (d.reorder ? settings_.reorder_ms : 0.0);
  if (d.duplicate)
    d.duplicate_delay_ms = settings_.delay_ms + u_duplicate_jitter * settings_.jitter_ms;
  return d;
}

}  // namespace dlc::fault
