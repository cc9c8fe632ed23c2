#include "dlc_server/metrics.hpp"

#include <algorithm>
#include <cstdio>
#include <limits>

namespace dlc::server {

LatencyHistogram::LatencyHistogram()
    : upper_{1,   2,   5,    10,   20,   50,    100,
             200, 500, 1000, 2000, 5000, 10000, std::numeric_limits<double>::infinity()},
      count_(upper_.size(), 0) {}

void LatencyHistogram::add(double ms) {
  const auto it = std::lower_bound(upper_.begin(), upper_.end(), ms);
  std::lock_guard<std::mutex> lock(mutex_);
  ++count_[static_cast<std::size_t>(it - upper_.begin())];
  ++total_;
  sum_ += ms;
  max_ = std::max(max_, ms);
}

std::uint64_t LatencyHistogram::total() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return total_;
}

double LatencyHistogram::quantile(double q) const {
  std::lock_guard<std::mutex> lock(mutex_);
  if (total_ == 0) return 0;
  const double want = q * static_cast<double>(total_);
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < count_.size(); ++i) {
    seen += count_[i];
    if (static_cast<double>(seen) >= want) return std::min(upper_[i], max_);
  }
  return max_;
}

void LatencyHistogram::to_proto(dlc::v1::Histogram* out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  out->Clear();
  for (std::size_t i = 0; i < upper_.size(); ++i) {
    out->add_upper_ms(upper_[i]);
    out->add_count(count_[i]);
  }
  out->set_total(total_);
  out->set_sum_ms(sum_);
  out->set_max_ms(max_);
}

void RobotMetrics::to_proto(dlc::v1::RobotCounters* out) const {
  out->set_key_id(key_id);
  out->set_datagrams_received(datagrams_received);
  out->set_bytes_received(bytes_received);
  out->set_datagrams_sent(datagrams_sent);
  out->set_bytes_sent(bytes_sent);
  out->set_requests(requests);
  out->set_solves(solves);
  out->set_cache_hits(cache_hits);
  out->set_busy(busy);
  out->set_bad_requests(bad_requests);
  out->set_retransmitted_chunks(retransmitted_chunks);
  out->set_solves_in_progress(solves_in_progress);
  auto& m = *out->mutable_refused();
  for (std::size_t r = 0; r < dlc::protocol::kDropReasons; ++r) {
    const auto reason = static_cast<dlc::protocol::DropReason>(r);
    if (const auto n = refused.get(reason)) m[dlc::protocol::to_string(reason)] = n;
  }
}

void Metrics::to_proto(dlc::v1::StatusResponse* out) const {
  out->set_datagrams_received(datagrams_received);
  out->set_datagrams_sent(datagrams_sent);
  out->set_requests(requests);
  out->set_solves(solves);
  out->set_cache_hits(cache_hits);
  out->set_in_progress_retries(in_progress_retries);
  out->set_busy(busy);
  out->set_bad_requests(bad_requests);
  out->set_deadline_exceeded(deadline_exceeded);
  out->set_retransmitted_chunks(retransmitted_chunks);
  out->set_bytes_received(bytes_received);
  out->set_bytes_sent(bytes_sent);
  out->set_bytes_dropped(bytes_dropped);
  auto& m = *out->mutable_drops();
  for (std::size_t r = 0; r < dlc::protocol::kDropReasons; ++r) {
    const auto reason = static_cast<dlc::protocol::DropReason>(r);
    m[dlc::protocol::to_string(reason)] = drops.get(reason);
  }
  solve_ms.to_proto(out->mutable_solve_ms());
  service_ms.to_proto(out->mutable_service_ms());
  for (const auto& r : robots) r->to_proto(&(*out->mutable_robots())[r->name]);
}

std::string Metrics::report() const {
  char buf[512];
  std::string s;
  std::snprintf(buf, sizeof buf,
                "datagrams received %llu, sent %llu; plan requests %llu, solves %llu, cache hits "
                "%llu, retries in progress %llu, busy %llu, bad requests %llu, deadline exceeded "
                "%llu, retransmitted chunks %llu, status requests %llu\n",
                (unsigned long long)datagrams_received, (unsigned long long)datagrams_sent,
                (unsigned long long)requests, (unsigned long long)solves,
                (unsigned long long)cache_hits, (unsigned long long)in_progress_retries,
                (unsigned long long)busy, (unsigned long long)bad_requests,
                (unsigned long long)deadline_exceeded, (unsigned long long)retransmitted_chunks,
                (unsigned long long)status_requests);
  s += buf;
  std::snprintf(buf, sizeof buf, "bytes received %llu, sent %llu, dropped before reassembly %llu\n",
                (unsigned long long)bytes_received, (unsigned long long)bytes_sent,
                (unsigned long long)bytes_dropped);
  s += buf;
  s += "drops:";
  for (std::size_t r = 0; r < dlc::protocol::kDropReasons; ++r) {
    const auto reason = static_cast<dlc::protocol::DropReason>(r);
    s += " " + std::string(dlc::protocol::to_string(reason)) + "=" +
         std::to_string(drops.get(reason));
  }
  s += "\n";
  auto hist = [&](const char* name, const LatencyHistogram& h) {
    dlc::v1::Histogram p;
    h.to_proto(&p);
    std::snprintf(buf, sizeof buf,
                  "%s: n=%llu mean=%.1f ms p50<=%.1f p90<=%.1f p99<=%.1f max=%.1f ms\n", name,
                  (unsigned long long)p.total(), p.total() ? p.sum_ms() / p.total() : 0.0,
                  h.quantile(0.5), h.quantile(0.9), h.quantile(0.99), p.max_ms());
    s += buf;
  };
  hist("solve", solve_ms);
  hist("service", service_ms);
  for (const auto& r : robots) {
    std::snprintf(buf, sizeof buf,
                  "robot %s (key id %08x): datagrams received %llu, sent %llu; requests %llu, "
                  "solves %llu, cache hits %llu, busy %llu, bad requests %llu; refused:",
                  r->name.c_str(), r->key_id, (unsigned long long)r->datagrams_received,
                  (unsigned long long)r->datagrams_sent, (unsigned long long)r->requests,
                  (unsigned long long)r->solves, (unsigned long long)r->cache_hits,
                  (unsigned long long)r->busy, (unsigned long long)r->bad_requests);
    s += buf;
    for (std::size_t k = 0; k < dlc::protocol::kDropReasons; ++k) {
      const auto reason = static_cast<dlc::protocol::DropReason>(k);
      if (const auto n = r->refused.get(reason))
        s += " " + std::string(dlc::protocol::to_string(reason)) + "=" + std::to_string(n);
    }
    s += "\n";
  }
  return s;
}

}  // namespace dlc::server
