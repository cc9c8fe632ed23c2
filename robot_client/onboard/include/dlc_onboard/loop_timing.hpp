#pragma once
// The control loop's timing, as session.json reports it: the wall-clock period between sensor
// samples, the time from a sample to its command, and the periods that missed the deadline.
#include <chrono>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace dlc::onboard {

class LoopTiming {
 public:
  // period: the control period (s); a period over miss_factor × period, or a compute time over
  // one period, is a missed deadline.
  explicit LoopTiming(double period, double miss_factor = 1.5)
      : period_(period), miss_factor_(miss_factor) {}
  void sample_read();      // call when read() returned a sample
  void command_written();  // call after the command for it was written
  void add_skipped(std::uint64_t n) { skipped_ += n; }
  // {"period_p50_ms", "period_p99_ms", "period_max_ms", "compute_p99_ms", "compute_max_ms",
  //  "missed", "samples", "skipped_samples", "mode", "scheduling"}
  nlohmann::ordered_json to_json(const std::string& mode, const std::string& scheduling) const;
  std::uint64_t missed() const;

 private:
  using Clock = std::chrono::steady_clock;
  double period_, miss_factor_;
  bool have_read_ = false;
  Clock::time_point last_read_{};
  std::vector<float> periods_ms_, compute_ms_;
  std::uint64_t skipped_ = 0;
};

// Puts the calling thread on SCHED_FIFO at priority (1..99) and locks the process's memory.
// Empty on success, otherwise why not (no CAP_SYS_NICE or rtprio limit): the loop then runs with
// normal scheduling.
std::string make_realtime(int priority);

}  // namespace dlc::onboard
