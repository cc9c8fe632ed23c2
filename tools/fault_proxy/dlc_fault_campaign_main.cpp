// dlc_fault_campaign: how many plans reach the robot complete and correct through a lossy,
// duplicating, reordering and corrupting network, and that no damaged plan is ever accepted.
//   dlc_fault_campaign --server HOST:PORT [--key-file F] [--requests N] [--concurrency K]
//                      [--timeout-ms MS] [--motions a,b] [--only TEXT] [--seed S] [--out DIR]
// Fetches the reference plan of every request directly, then for each fault mix sends N requests
// (fresh ids, so each is solved again) through an in-process dlc_fault_proxy and compares every
// accepted plan with its reference byte for byte. Writes DIR/fault_campaign.md, .csv and
// requests.csv. Exit 0 when no wrong plan was accepted, 5 when one was, 1 on setup errors.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_fault/fault_campaign.hpp"
#include "dlc_protocol/host_port.hpp"
#include "dlc_protocol/key_file.hpp"

namespace {

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Fault-injection campaign: plan delivery through dlc_fault_proxy"};
  dlc::cli::setup(app, "dlc_fault_campaign", "5 a wrong plan was accepted");
  std::string server, key_file, motions = "vertical_jump,front_jump,rear_jump,backflip",
                                out_dir = "out/fault_campaign";
  std::uint32_t timeout_ms = 7000;
  dlc::fault::CampaignOptions options;
  options.concurrency = 2;
  bool cold = false;
  std::string only;
  app.add_option("--server", server, "HOST:PORT of dlc_server")->required();
  app.add_option("--key-file", key_file, "pre-shared key (default: the client's default path)");
  app.add_option("--requests", options.requests_per_mix, "requests per fault mix")
      ->transform(dlc::cli::unsigned_in(1, 100000));
  app.add_option("--concurrency", options.concurrency, "clients at once")
      ->transform(dlc::cli::unsigned_in(1, 64));
  app.add_option("--timeout-ms", timeout_ms,
                 "the client's retry budget per request (default 7000 ms, dlc_client's default "
                 "for the server's default deadline)")
      ->transform(dlc::cli::unsigned_in(1, 3600000));
  std::uint32_t max_retry_ms = 0;
  app.add_option("--max-retry-ms", max_retry_ms,
                 "cap of the client's request backoff (0: the client's own)")
      ->transform(dlc::cli::unsigned_in(0, 3600000));
  app.add_option("--motions", motions, "motions of the request set, at their default targets");
  app.add_flag("--no-library", cold, "ask for cold plans (default: warm start from the library)");
  app.add_option("--only", only, "run only the mixes whose name contains this text");
  app.add_option("--seed", options.seed, "proxy seed of the first mix (mix i: seed + i)")
      ->transform(dlc::cli::seed());
  app.add_option("--out", out_dir,
                 "output directory, created when missing (its files are replaced)");
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (!dlc::protocol::parse_host_port(server, &options.client.host, &options.client.port))
    return dlc::cli::bad_input("dlc_fault_campaign",
                               "--server must be HOST:PORT, got '" + server + "'");
  // Made and tried before the campaign, whose results must not meet a path error.
  if (const std::string err = dlc::cli::prepare_output_dir("--out", out_dir); !err.empty())
    return dlc::cli::bad_input("dlc_fault_campaign", err);
  options.client.timeout = std::chrono::milliseconds(timeout_ms);
  if (max_retry_ms > 0) options.client.max_retry = std::chrono::milliseconds(max_retry_ms);
  try {
    options.client.key = dlc::protocol::read_key_file(
        key_file.empty() ? dlc::protocol::default_key_path() : key_file);
  } catch (const std::exception& e) {
    std::cerr << "dlc_fault_campaign: " << e.what() << "\n";
    return 1;
  }
  std::vector<dlc::v1::PlanRequest> set;
  for (const std::string& m : split_commas(motions)) {
    dlc::v1::PlanRequest r;
    r.set_motion(m);
    r.set_seed(1);
    r.set_use_library(!cold);
    set.push_back(r);
  }
  if (set.empty()) return dlc::cli::bad_input("dlc_fault_campaign", "--motions names no motion");

  try {
    dlc::client::PlanClient probe(options.client);  // resolves --server before any work
  } catch (const std::exception& e) {
    return dlc::cli::bad_input("dlc_fault_campaign", e.what());
  }
  std::vector<dlc::v1::PlanResponse> references;
  try {
    references = dlc::fault::fetch_references(options.client, set);
  } catch (const std::exception& e) {
    std::cerr << "dlc_fault_campaign: " << e.what() << "\n";
    return 1;
  }
  for (std::size_t i = 0; i < set.size(); ++i)
    std::fprintf(stderr, "reference  %-14s %d samples, %s\n", set[i].motion().c_str(),
                 references[i].trajectory().samples_size(),
                 dlc::v1::Status_Name(references[i].status()).c_str());

  std::vector<dlc::fault::MixResult> results;
  const auto mixes = dlc::fault::standard_mixes();
  std::size_t wrong = 0;
  for (std::size_t m = 0; m < mixes.size(); ++m) {
    if (!only.empty() && mixes[m].name.find(only) == std::string::npos) continue;
    try {
      results.push_back(dlc::fault::run_mix(mixes[m], options.seed + m, options, set, references));
    } catch (const std::exception& e) {
      std::cerr << "dlc_fault_campaign: " << mixes[m].name << ": " << e.what() << "\n";
      return 1;
    }
    const auto& r = results.back();
    wrong += r.accepted_wrong();
    std::fprintf(stderr, "%-50s %zu/%zu delivered correct, %zu accepted wrong, p99 %.0f ms\n",
                 r.mix.name.c_str(), r.delivered_correct(), r.requests.size(), r.accepted_wrong(),
                 r.latency_percentile(0.99));
  }

  char header[512];
  std::snprintf(header, sizeof header,
                "%zu requests per mix (motions %s, %s), %zu clients at once, retry budget %u ms "
                "per request, request backoff capped at %lld ms, proxy seed %llu + mix index\n\n",
                options.requests_per_mix, motions.c_str(), cold ? "cold" : "warm start",
                options.concurrency, timeout_ms, (long long)options.client.max_retry.count(),
                (unsigned long long)options.seed);
  const std::string table = dlc::fault::results_markdown(results);
  std::printf("%s%s\n", header, table.c_str());
  try {
    dlc::cli::write_file_atomically(out_dir + "/fault_campaign.md", header + table);
    dlc::cli::write_file_atomically(out_dir + "/fault_campaign.csv",
                                    dlc::fault::results_csv(results));
    dlc::cli::write_file_atomically(out_dir + "/requests.csv", dlc::fault::requests_csv(results));
  } catch (const std::exception& e) {
    std::cerr << "dlc_fault_campaign: " << e.what() << "\n";
    return dlc::cli::kExitFailure;
  }
  std::printf("results in %s/fault_campaign.md, fault_campaign.csv, requests.csv\n",
              out_dir.c_str());
  if (wrong > 0) {
    std::fprintf(stderr, "dlc_fault_campaign: %zu wrong plans were accepted\n", wrong);
    return 5;
  }
  return 0;
}
