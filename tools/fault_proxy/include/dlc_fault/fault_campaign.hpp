#pragma once
// The fault-injection campaign: plan requests sent through a FaultProxy with a given fault mix,
// every accepted plan compared with the plan of the same request fetched without faults.
// A plan is "accepted" when the client reports it complete and verify_response passes, i.e.
// when the robot would play it.
#include <cstdint>
#include <string>
#include <vector>

#include "dlc.pb.h"
#include "dlc_client/plan_client.hpp"
#include "dlc_fault/fault_counters.hpp"
#include "dlc_fault/fault_settings.hpp"

namespace dlc::fault {

struct FaultMix {
  std::string name;
  FaultSettings faults;  // applied in both directions
};

// The mixes of the campaign: none, loss 5/20/40 %, duplication + reordering, corruption, and
// combinations of all of them with delay and jitter.
std::vector<FaultMix> standard_mixes();

struct RequestOutcome {
  std::size_t index = 0;
  std::string motion;
  bool complete = false;  // the client reassembled an authentic response
  bool verified = false;  // ... and verify_response passed: the robot would play it
  bool equal = false;     // ... and it is the reference plan, byte for byte
  std::string status;     // PlanResponse status name, or "timeout"
  double latency_ms = 0;
  int attempts = 0, ack_requests = 0;
  std::size_t chunks = 0, chunks_requested = 0;
};

struct MixResult {
  FaultMix mix;
  std::vector<RequestOutcome> requests;
  ProxyCounts proxy;
  std::uint64_t client_rejected = 0;  // datagrams the clients refused before reassembly
  std::uint64_t client_replays = 0;   // of which replays (the proxy's duplicates)
  std::size_t delivered_correct() const;
  std::size_t accepted_wrong() const;  // accepted but not the reference plan: must stay 0
  // Complete and authentic, but verify_response refused it (or it carries no plan).
  std::size_t rejected_by_verification() const;
  std::size_t not_delivered() const;
  double latency_percentile(double p) const;  // of the delivered-correct ones
};

struct CampaignOptions {
  dlc::client::ClientOptions client;  // server address and key; timeout = the retry budget
  std::size_t requests_per_mix = 20;
  std::size_t concurrency = 1;  // clients at once
  std::uint64_t seed = 1;       // proxy seed of the first mix (mix i uses seed + i)
};

// The reference plan of each request, fetched directly (no proxy). Throws std::runtime_error
// when a reference cannot be fetched or is not a verified plan.
std::vector<dlc::v1::PlanResponse> fetch_references(const dlc::client::ClientOptions& client,
                                                    const std::vector<dlc::v1::PlanRequest>& set);

// Sends requests_per_mix requests (cycling through set, each with a fresh request id) through a
// proxy with mix's faults and compares every accepted plan with references[i % set.size()].
MixResult run_mix(const FaultMix& mix, std::uint64_t seed, const CampaignOptions& options,
                  const std::vector<dlc::v1::PlanRequest>& set,
                  const std::vector<dlc::v1::PlanResponse>& references);

// The campaign table: one row per mix (markdown), and the same as CSV.
std::string results_markdown(const std::vector<MixResult>& results);
std::string results_csv(const std::vector<MixResult>& results);
// One row per request of every mix (CSV).
std::string requests_csv(const std::vector<MixResult>& results);

}  // namespace dlc::fault
