#include "dlc_onboard/loop_timing.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>

namespace dlc::onboard {
namespace {

double quantile(std::vector<float> v, double q) {
  if (v.empty()) return 0;
  const auto k = static_cast<std::size_t>(std::lround(q * static_cast<double>(v.size() - 1)));
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(k), v.end());
  return v[k];
}

}  // namespace

void LoopTiming::sample_read() {
  const Clock::time_point now = Clock::now();
  if (have_read_)
    periods_ms_.push_back(std::chrono::duration<float, std::milli>(now - last_read_).count());
  last_read_ = now;
  have_read_ = true;
}

void LoopTiming::command_written() {
  if (!have_read_) return;
  compute_ms_.push_back(
      std::chrono::duration<float, std::milli>(Clock::now() - last_read_).count());
}

std::uint64_t LoopTiming::missed() const {
  const double limit = miss_factor_ * period_ * 1e3;
  std::uint64_t n = skipped_;
  for (const float p : periods_ms_) n += p > limit;
  for (const float c : compute_ms_) n += c > period_ * 1e3;
  return n;
}

nlohmann::ordered_json LoopTiming::to_json(const std::string& mode,
                                           const std::string& scheduling) const {
  nlohmann::ordered_json j;
  j["mode"] = mode;
  j["scheduling"] = scheduling;
  j["samples"] = compute_ms_.size();
  j["period_p50_ms"] = quantile(periods_ms_, 0.5);
  j["period_p99_ms"] = quantile(periods_ms_, 0.99);
  j["period_max_ms"] =
      periods_ms_.empty() ? 0.0 : *std::max_element(periods_ms_.begin(), periods_ms_.end());
  j["compute_p99_ms"] = quantile(compute_ms_, 0.99);
  j["compute_max_ms"] =
      compute_ms_.empty() ? 0.0 : *std::max_element(compute_ms_.begin(), compute_ms_.end());
  j["skipped_samples"] = skipped_;
  j["missed"] = missed();
  return j;
}

std::string make_realtime(int priority) {
  sched_param sp{};
  sp.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &sp); rc != 0)
    return std::string("SCHED_FIFO ") + std::to_string(priority) + " refused: " + std::strerror(rc);
  if (mlockall(MCL_CURRENT | MCL_FUTURE) != 0)
    return std::string("SCHED_FIFO ") + std::to_string(priority) +
           ", but memory not locked: " + std::strerror(errno);
  return "";
}

}  // namespace dlc::onboard
