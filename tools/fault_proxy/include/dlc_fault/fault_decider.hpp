#pragma once
// The seeded decision stream of the fault proxy: decision k of a direction depends only on the
// seed, k and the datagram's size, never on timing, so a run can be reproduced.
#include <cstddef>
#include <cstdint>

#include "dlc_fault/fault_settings.hpp"

namespace dlc::fault {

struct FaultDecision {
  bool drop = false;
  bool corrupt = false;
  std::size_t corrupt_bit = 0;  // bit index into the datagram (byte bit / 8, bit bit % 8)
  bool duplicate = false;
  bool reorder = false;
  double delay_ms = 0;            // of the datagram (reorder_ms included)
  double duplicate_delay_ms = 0;  // of its copy
};

class FaultDecider {
 public:
  FaultDecider(const FaultSettings& settings, std::uint64_t seed);
  // The decision for the next datagram of size bytes. Always draws the same number of random
  // values, so the stream stays aligned whatever was decided before.
  FaultDecision next(std::size_t size);
  const FaultSettings& settings() const { return settings_; }

 private:
  std::uint64_t next_u64();
  double next_unit();  // uniform in [0, 1)

  FaultSettings settings_;
  std::uint64_t state_;
};

// Seed of one direction of a proxy run: mixes the run's seed with the direction's number.
std::uint64_t direction_seed(std::uint64_t seed, std::uint64_t direction);

}  // namespace dlc::fault
