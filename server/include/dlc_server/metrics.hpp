#pragma once
// Server counters and latency histograms: updated from any thread, reported by the status request
// and logged at shutdown.
#include <atomic>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "dlc.pb.h"
#include "dlc_protocol/drop_counters.hpp"

namespace dlc::server {

class LatencyHistogram {
 public:
  LatencyHistogram();  // buckets 1, 2, 5, 10, 20, 50, ... 10000 ms, +inf
  void add(double ms);
  void to_proto(dlc::v1::Histogram* out) const;
  double quantile(double q) const;  // upper bound of the bucket holding quantile q
  std::uint64_t total() const;

 private:
  std::vector<double> upper_;
  mutable std::mutex mutex_;
  std::vector<std::uint64_t> count_;
  std::uint64_t total_ = 0;
  double sum_ = 0, max_ = 0;
};

// What the server counted for one robot key (StatusResponse.robots).
struct RobotMetrics {
  std::string name;
  std::uint32_t key_id = 0;
  std::atomic<std::uint64_t> datagrams_received{0}, bytes_received{0}, datagrams_sent{0},
      bytes_sent{0}, requests{0}, solves{0}, cache_hits{0}, busy{0}, bad_requests{0},
      retransmitted_chunks{0};
  std::atomic<std::uint32_t> solves_in_progress{0};
  dlc::protocol::DropCounters refused;  // authentic datagrams or messages refused, by reason
  void to_proto(dlc::v1::RobotCounters* out) const;
};

struct Metrics {
  std::atomic<std::uint64_t> datagrams_received{0}, datagrams_sent{0}, requests{0}, solves{0},
      cache_hits{0}, in_progress_retries{0}, busy{0}, bad_requests{0}, deadline_exceeded{0},
      retransmitted_chunks{0}, acks_complete{0}, status_requests{0};
  // UDP payload bytes received, sent, and received in datagrams the Opener refused (size,
  // framing, tag, replay, chunk index), i.e. everything an unauthenticated sender got in.
  std::atomic<std::uint64_t> bytes_received{0}, bytes_sent{0}, bytes_dropped{0};
  dlc::protocol::DropCounters drops;
  LatencyHistogram solve_ms, service_ms;
  std::vector<std::unique_ptr<RobotMetrics>> robots;  // by key index on the server's ring

  // Fills the counters and histograms of a StatusResponse.
  void to_proto(dlc::v1::StatusResponse* out) const;
  // Multi-line human-readable summary.
  std::string report() const;
};

}  // namespace dlc::server
