#include "dlc_fault/fault_campaign.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <mutex>
#include <stdexcept>
#include <thread>

#include "dlc_client/plan_conversion.hpp"
#include "dlc_client/run_stats.hpp"
#include "dlc_fault/fault_proxy.hpp"
#include "dlc_fault/plan_identity.hpp"
#include "dlc_protocol/framing.hpp"

namespace dlc::fault {

using dlc::protocol::DropReason;

namespace {

FaultSettings make(double loss, double duplicate, double reorder, double corrupt,
                   double delay_ms = 0, double jitter_ms = 0) {
  FaultSettings s;
  s.loss = loss;
  s.duplicate = duplicate;
  s.reorder = reorder;
  s.corrupt = corrupt;
  s.delay_ms = delay_ms;
  s.jitter_ms = jitter_ms;
  return s;
}

// Datagrams a client dropped before reassembly: malformed, unauthentic or replayed.
std::uint64_t rejected_datagrams(const dlc::protocol::DropCounters& d) {
  std::uint64_t n = 0;
  for (const DropReason r :
       {DropReason::bad_magic, DropReason::bad_version, DropReason::bad_type, DropReason::truncated,
        DropReason::oversize, DropReason::bad_tag, DropReason::replay, DropReason::bad_chunk_index})
    n += d.get(r);
  return n;
}

}  // namespace

std::vector<FaultMix> standard_mixes() {
  return {
      {"none", make(0, 0, 0, 0)},
      {"loss 5%", make(0.05, 0, 0, 0)},
      {"loss 20%", make(0.20, 0, 0, 0)},
      {"loss 40%", make(0.40, 0, 0, 0)},
      {"dup 20% + reorder 20%", make(0, 0.20, 0.20, 0)},
      {"corrupt 20%", make(0, 0, 0, 0.20)},
      {"loss 20% + dup/reorder/corrupt 10% + delay 2+3 ms", make(0.20, 0.10, 0.10, 0.10, 2, 3)},
      {"loss 40% + dup/reorder/corrupt 10%", make(0.40, 0.10, 0.10, 0.10)},
  };
}

std::size_t MixResult::delivered_correct() const {
  return static_cast<std::size_t>(std::count_if(requests.begin(), requests.end(),
                                                [](const RequestOutcome& r) { return r.equal; }));
}

std::size_t MixResult::accepted_wrong() const {
  return static_cast<std::size_t>(
      std::count_if(requests.begin(), requests.end(),
                    [](const RequestOutcome& r) { return r.verified && !r.equal; }));
}

std::size_t MixResult::rejected_by_verification() const {
  return static_cast<std::size_t>(
      std::count_if(requests.begin(), requests.end(),
                    [](const RequestOutcome& r) { return r.complete && !r.verified; }));
}

std::size_t MixResult::not_delivered() const {
  return static_cast<std::size_t>(std::count_if(
      requests.begin(), requests.end(), [](const RequestOutcome& r) { return !r.complete; }));
}

double MixResult::latency_percentile(double p) const {
  std::vector<double> v;
  for (const auto& r : requests)
    if (r.equal) v.push_back(r.latency_ms);
  return dlc::client::percentile(v, p);
}

std::vector<dlc::v1::PlanResponse> fetch_references(const dlc::client::ClientOptions& client,
                                                    const std::vector<dlc::v1::PlanRequest>& set) {
  dlc::client::PlanClient c(client);
  std::vector<dlc::v1::PlanResponse> out;
  for (dlc::v1::PlanRequest req : set) {
    req.set_request_id(dlc::protocol::random_request_id());
    const auto ex = c.plan(req);
    if (!ex.complete)
      throw std::runtime_error("reference plan for " + req.motion() + ": " + ex.error);
    if (const std::string err = dlc::client::verify_response(ex.response, nullptr); !err.empty())
      throw std::runtime_error(
          "reference plan for " + req.motion() + " does not verify: " + err +
          (ex.response.error().empty() ? "" : " (" + ex.response.error() + ")"));
    out.push_back(ex.response);
  }
  return out;
}

MixResult run_mix(const FaultMix& mix, std::uint64_t seed, const CampaignOptions& options,
                  const std::vector<dlc::v1::PlanRequest>& set,
                  const std::vector<dlc::v1::PlanResponse>& references) {
  if (set.empty() || set.size() != references.size())
    throw std::invalid_argument("run_mix: one reference per request is needed");
  std::vector<std::string> identities;
  identities.reserve(references.size());
  for (const auto& r : references) identities.push_back(plan_identity(r));

  ProxyOptions po;
  po.server_host = options.client.host;
  po.server_port = options.client.port;
  po.to_server = mix.faults;
  po.to_client = mix.faults;
  po.seed = seed;
  FaultProxy proxy(po);
  proxy.start();

  MixResult result;
  result.mix = mix;
  result.requests.resize(options.requests_per_mix);
  std::atomic<std::size_t> next{0};
  std::mutex mutex;
  std::string setup_error;
  auto worker = [&] {
    dlc::client::ClientOptions co = options.client;
    co.host = "127.0.0.1";
    co.port = proxy.port();
    std::unique_ptr<dlc::client::PlanClient> client;
    try {
      client = std::make_unique<dlc::client::PlanClient>(co);
    } catch (const std::exception& e) {
      std::lock_guard<std::mutex> lock(mutex);
      setup_error = e.what();
      return;
    }
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= options.requests_per_mix) break;
      dlc::v1::PlanRequest req = set[i % set.size()];
      req.set_request_id(dlc::protocol::random_request_id());
      const auto ex = client->plan(req);
      RequestOutcome& o = result.requests[i];
      o.index = i;
      o.motion = req.motion();
      o.complete = ex.complete;
      o.latency_ms = ex.latency_ms;
      o.attempts = ex.attempts;
      o.ack_requests = ex.ack_requests;
      o.chunks = ex.chunks;
      o.chunks_requested = ex.chunks_requested;
      o.status = ex.complete ? dlc::client::status_name(ex.response.status()) : "timeout";
      if (ex.complete) {
        o.verified = dlc::client::verify_response(ex.response, nullptr).empty();
        o.equal = o.verified && plan_identity(ex.response) == identities[i % set.size()];
      }
    }
    std::lock_guard<std::mutex> lock(mutex);
    result.client_rejected += rejected_datagrams(client->drops());
    result.client_replays += client->drops().get(DropReason::replay);
  };
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < std::max<std::size_t>(1, options.concurrency); ++k)
    threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  proxy.stop();
  if (!setup_error.empty()) throw std::runtime_error("client: " + setup_error);
  result.proxy = proxy.counts();
  return result;
}

std::string results_markdown(const std::vector<MixResult>& results) {
  std::string s =
      "| faults (both directions) | requests | delivered correct | share | accepted wrong | "
      "complete, not playable | not delivered | p50 ms | p99 ms | max ms | request retries | "
      "chunk re-requests | datagrams lost / duplicated / reordered / corrupted | client "
      "rejected (replays) |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|---:|\n";
  char buf[512];
  for (const auto& r : results) {
    std::size_t retries = 0, acks = 0;
    double max_ms = 0;
    for (const auto& q : r.requests) {
      retries += static_cast<std::size_t>(std::max(0, q.attempts - 1));
      acks += static_cast<std::size_t>(q.ack_requests);
      if (q.equal) max_ms = std::max(max_ms, q.latency_ms);
    }
    const auto& a = r.proxy.to_server;
    const auto& b = r.proxy.to_client;
    const double share = r.requests.empty() ? 0.0
                                            : 100.0 * static_cast<double>(r.delivered_correct()) /
                                                  static_cast<double>(r.requests.size());
    std::snprintf(buf, sizeof buf,
                  "| %s | %zu | %zu | %.1f %% | %zu | %zu | %zu | %.1f | %.1f | %.1f | %zu | %zu | "
                  "%llu / %llu / %llu / %llu | %llu (%llu) |\n",
                  r.mix.name.c_str(), r.requests.size(), r.delivered_correct(), share,
                  r.accepted_wrong(), r.rejected_by_verification(), r.not_delivered(),
                  r.latency_percentile(0.5), r.latency_percentile(0.99), max_ms, retries, acks,
                  static_cast<unsigned long long>(a.dropped) + b.dropped,
                  static_cast<unsigned long long>(a.duplicated) + b.duplicated,
                  static_cast<unsigned long long>(a.reordered) + b.reordered,
                  static_cast<unsigned long long>(a.corrupted) + b.corrupted,
                  (unsigned long long)r.client_rejected, (unsigned long long)r.client_replays);
    s += buf;
  }
  return s;
}

std::string results_csv(const std::vector<MixResult>& results) {
  std::string s =
      "mix,loss,duplicate,reorder,corrupt,delay_ms,jitter_ms,requests,delivered_correct,"
      "accepted_wrong,complete_not_playable,not_delivered,p50_ms,p90_ms,p99_ms,"
      "to_server_received,to_server_dropped,to_server_duplicated,to_server_reordered,"
      "to_server_corrupted,to_client_received,to_client_dropped,to_client_duplicated,"
      "to_client_reordered,to_client_corrupted,client_rejected,client_replays\n";
  char buf[640];
  for (const auto& r : results) {
    const auto& f = r.mix.faults;
    const auto& a = r.proxy.to_server;
    const auto& b = r.proxy.to_client;
    std::snprintf(buf, sizeof buf,
                  "\"%s\",%g,%g,%g,%g,%g,%g,%zu,%zu,%zu,%zu,%zu,%.3f,%.3f,%.3f,%llu,%llu,%llu,%llu,"
                  "%llu,%llu,%llu,%llu,%llu,%llu,%llu,%llu\n",
                  r.mix.name.c_str(), f.loss, f.duplicate, f.reorder, f.corrupt, f.delay_ms,
                  f.jitter_ms, r.requests.size(), r.delivered_correct(), r.accepted_wrong(),
                  r.rejected_by_verification(), r.not_delivered(), r.latency_percentile(0.5),
                  r.latency_percentile(0.9), r.latency_percentile(0.99),
                  (unsigned long long)a.received, (unsigned long long)a.dropped,
                  (unsigned long long)a.duplicated, (unsigned long long)a.reordered,
                  (unsigned long long)a.corrupted, (unsigned long long)b.received,
                  (unsigned long long)b.dropped, (unsigned long long)b.duplicated,
                  (unsigned long long)b.reordered, (unsigned long long)b.corrupted,
                  (unsigned long long)r.client_rejected, (unsigned long long)r.client_replays);
    s += buf;
  }
  return s;
}

std::string requests_csv(const std::vector<MixResult>& results) {
  std::string s =
      "mix,index,motion,status,complete,verified,equal_to_reference,latency_ms,attempts,"
      "ack_requests,chunks,chunks_requested\n";
  char buf[320];
  for (const auto& r : results)
    for (const auto& q : r.requests) {
      std::snprintf(buf, sizeof buf, "\"%s\",%zu,%s,%s,%d,%d,%d,%.3f,%d,%d,%zu,%zu\n",
                    r.mix.name.c_str(), q.index, q.motion.c_str(), q.status.c_str(), q.complete,
                    q.verified, q.equal, q.latency_ms, q.attempts, q.ack_requests, q.chunks,
                    q.chunks_requested);
      s += buf;
    }
  return s;
}

}  // namespace dlc::fault
