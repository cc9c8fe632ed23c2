// dlc_security_probe: attacks a running dlc_server the way a sender without the key can (wrong
// key, flipped bits, replays, spoofed sessions and key ids, truncated, oversized and random
// datagrams, dlc.v1 datagrams under a guessed key) and
// measures what came back: on the attacker's socket, and from the server's own counters.
//   dlc_security_probe --server HOST:PORT [--key-file F] [--garbage N] [--seed S] [--out DIR]
// The key is used only to make the "captured" authentic datagrams an eavesdropper would see, and
// to read the server's status between attacks. Exit 0 when no attack got a single byte back and
// the server still serves, 6 when one did, 1 on setup errors.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <thread>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_client/plan_client.hpp"
#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/host_port.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_security/attack_datagrams.hpp"
#include "dlc_security/attack_socket.hpp"

namespace {

using dlc::protocol::MessageType;

// Bytes the server sent for one status response of this size (payload plus header and tag per
// chunk).
std::uint64_t status_response_bytes(const dlc::v1::StatusResponse& s) {
  const std::size_t n = s.ByteSizeLong();
  const std::size_t per_chunk =
      dlc::protocol::max_chunk_payload(dlc::protocol::kDefaultMaxDatagram);
  const std::size_t chunks = n == 0 ? 1 : (n + per_chunk - 1) / per_chunk;
  return n + chunks * dlc::protocol::kOverhead;
}

std::uint64_t status_response_datagrams(const dlc::v1::StatusResponse& s) {
  const std::size_t n = s.ByteSizeLong();
  const std::size_t per_chunk =
      dlc::protocol::max_chunk_payload(dlc::protocol::kDefaultMaxDatagram);
  return n == 0 ? 1 : (n + per_chunk - 1) / per_chunk;
}

struct Row {
  std::string name, description;
  dlc::security::SniffCounts sniff;
  // Datagrams the server read beyond the observer's status request; bytes it dropped before
  // reassembly; authentic bytes it read (the observer's status request alone).
  std::int64_t server_received = 0, server_bytes_dropped = 0, server_authentic_bytes = 0;
  std::int64_t server_datagrams_sent = 0, server_bytes_sent = 0;  // beyond the status answers
  std::map<std::string, std::uint64_t> drops;
};

// The server's counters now, from the observer's status request; throws when it gets no answer.
dlc::v1::StatusResponse server_status(dlc::client::PlanClient& observer) {
  const auto st = observer.status();
  if (!st.complete) throw std::runtime_error("status request failed: " + st.error);
  return st.response;
}

// What an eavesdropper captured: a victim's status and plan requests, accepted by the server.
struct Capture {
  dlc::v1::PlanRequest plan;
  std::string plan_bytes;
  std::vector<dlc::protocol::Bytes> datagrams;
};

Capture capture_victim(dlc::protocol::Sealer& victim) {
  Capture c;
  c.plan.set_motion("vertical_jump");
  c.plan.set_use_library(true);
  c.plan.set_request_id(dlc::protocol::random_request_id());
  dlc::v1::StatusRequest st_req;
  st_req.set_request_id(dlc::protocol::random_request_id());
  c.plan_bytes = c.plan.SerializeAsString();
  c.datagrams = {victim.seal(MessageType::status_request, st_req.request_id(), 0, 1,
                             st_req.SerializeAsString()),
                 victim.seal(MessageType::plan_request, c.plan.request_id(), 0, 1, c.plan_bytes)};
  return c;
}

// The captured requests sent as they are must be answered: else the key is not the server's and
// the attacks below would prove nothing. Throws then.
void check_capture_answered(const dlc::client::ClientOptions& options, const Capture& captured) {
  dlc::security::AttackSocket victim_socket(options.host, options.port);
  for (const auto& d : captured.datagrams) victim_socket.send(d);
  victim_socket.sniff(std::chrono::milliseconds(1500));
  if (victim_socket.counts().responses == 0)
    throw std::runtime_error("the victim's authentic requests got no answer; wrong key?");
  std::fprintf(stderr, "captured: victim's requests answered with %llu datagrams\n",
               (unsigned long long)victim_socket.counts().responses);
}

// One attack's row: what came back to the attacker, and the server's counters before and after.
Row attack_row(const dlc::security::Attack& attack, const dlc::security::SniffCounts& sniff,
               const dlc::v1::StatusResponse& before, const dlc::v1::StatusResponse& after) {
  Row row;
  row.name = attack.name;
  row.description = attack.description;
  row.sniff = sniff;
  // Between the two snapshots the server also received the observer's second status request and
  // sent its first status answer; those are taken off.
  row.server_received = static_cast<std::int64_t>(after.datagrams_received()) -
                        static_cast<std::int64_t>(before.datagrams_received()) - 1;
  row.server_bytes_dropped = static_cast<std::int64_t>(after.bytes_dropped()) -
                             static_cast<std::int64_t>(before.bytes_dropped());
  row.server_authentic_bytes = static_cast<std::int64_t>(after.bytes_received()) -
                               static_cast<std::int64_t>(before.bytes_received()) -
                               row.server_bytes_dropped;
  row.server_datagrams_sent = static_cast<std::int64_t>(after.datagrams_sent()) -
                              static_cast<std::int64_t>(before.datagrams_sent()) -
                              static_cast<std::int64_t>(status_response_datagrams(before));
  row.server_bytes_sent = static_cast<std::int64_t>(after.bytes_sent()) -
                          static_cast<std::int64_t>(before.bytes_sent()) -
                          static_cast<std::int64_t>(status_response_bytes(before));
  for (const auto& [reason, n] : after.drops()) {
    const auto it = before.drops().find(reason);
    const std::uint64_t was = it == before.drops().end() ? 0 : it->second;
    if (n > was) row.drops[reason] = n - was;
  }
  return row;
}

// Every attack from a socket of its own, between two status snapshots; throws when the server
// does not answer the observer or the captured requests.
std::vector<Row> run_attacks(const dlc::client::ClientOptions& options,
                             dlc::client::PlanClient& observer, const Capture& captured,
                             std::uint64_t victim_session, std::size_t garbage,
                             std::uint64_t seed) {
  server_status(observer);
  check_capture_answered(options, captured);
  const dlc::protocol::Bytes plan_payload(captured.plan_bytes.begin(), captured.plan_bytes.end());
  std::vector<dlc::security::Attack> attacks = {
      dlc::security::wrong_key(plan_payload, seed),
      dlc::security::flipped_bits(captured.datagrams),
      dlc::security::replayed(captured.datagrams, 50),
      dlc::security::spoofed_sender(captured.datagrams, victim_session, seed + 1),
      dlc::security::truncated(captured.datagrams),
      dlc::security::oversized(captured.datagrams, dlc::protocol::kDefaultMaxDatagram, seed + 2),
      dlc::security::garbage(garbage, seed + 3)};
  std::vector<Row> rows;
  for (const auto& attack : attacks) {
    const auto before = server_status(observer);
    dlc::security::AttackSocket attacker(options.host, options.port);
    attacker.send(attack);
    attacker.sniff(std::chrono::milliseconds(500));
    const auto after = server_status(observer);
    const Row row = attack_row(attack, attacker.counts(), before, after);
    rows.push_back(row);
    std::fprintf(stderr, "%-18s %7llu datagrams sent, %llu came back\n", row.name.c_str(),
                 (unsigned long long)row.sniff.datagrams_sent,
                 (unsigned long long)row.sniff.responses);
  }
  return rows;
}

// security_probe.md: a row per attack and the totals; *leaked when any byte came back.
std::string results_table(const std::vector<Row>& rows, const dlc::client::PlanExchange& served,
                          bool* leaked) {
  std::string table =
      "| attack | datagrams | bytes sent | came back to the attacker (datagrams / bytes) | "
      "server: datagrams read | server: bytes dropped | server: authentic bytes read (observer) "
      "| server: bytes sent | bytes sent per byte dropped | drop reasons |\n"
      "|---|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  *leaked = false;
  std::uint64_t total_in = 0, total_back = 0;
  std::int64_t total_server_sent = 0;
  char buf[768];
  for (const Row& r : rows) {
    std::string reasons;
    for (const auto& [k, v] : r.drops)
      reasons += (reasons.empty() ? "" : ", ") + k + " " + std::to_string(v);
    const double ratio =
        r.server_bytes_dropped > 0
            ? static_cast<double>(r.server_bytes_sent) / static_cast<double>(r.server_bytes_dropped)
            : 0.0;
    std::snprintf(buf, sizeof buf,
                  "| %s | %llu | %llu | %llu / %llu | %lld | %lld | %lld | %lld | %g | %s |\n",
                  r.name.c_str(), (unsigned long long)r.sniff.datagrams_sent,
                  (unsigned long long)r.sniff.bytes_sent, (unsigned long long)r.sniff.responses,
                  (unsigned long long)r.sniff.response_bytes, (long long)r.server_received,
                  (long long)r.server_bytes_dropped, (long long)r.server_authentic_bytes,
                  (long long)r.server_bytes_sent, ratio, reasons.c_str());
    table += buf;
    *leaked = *leaked || r.sniff.responses > 0 || r.server_bytes_sent != 0;
    total_in += r.sniff.bytes_sent;
    total_back += r.sniff.response_bytes;
    total_server_sent += r.server_bytes_sent;
  }
  std::snprintf(buf, sizeof buf,
                "\n%llu attack bytes sent; %llu bytes came back to the attackers; the server's "
                "counters: %lld bytes sent beyond the observer's status answers. Afterwards an "
                "authentic plan request was %s.\n",
                (unsigned long long)total_in, (unsigned long long)total_back,
                (long long)total_server_sent,
                served.complete ? "answered" : ("NOT answered (" + served.error + ")").c_str());
  table += buf;
  return table;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Security probe: unauthenticated datagrams against dlc_server"};
  dlc::cli::setup(app, "dlc_security_probe",
                  "6 an unauthenticated sender got bytes back, or the server stopped serving");
  std::string server, key_file, out_dir = "out/security_probe";
  std::size_t garbage = 20000;
  std::uint64_t seed = 1;
  app.add_option("--server", server, "HOST:PORT of dlc_server")->required();
  app.add_option("--key-file", key_file,
                 "a robot key the server holds (default: the client's default path)");
  app.add_option("--garbage", garbage, "random datagrams of the flood")
      ->transform(dlc::cli::unsigned_in(0, 10000000));
  app.add_option("--seed", seed, "seed of the attack datagrams")->transform(dlc::cli::seed());
  app.add_option("--out", out_dir, "output directory, created when missing (its file is replaced)");
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  dlc::client::ClientOptions options;
  if (!dlc::protocol::parse_host_port(server, &options.host, &options.port))
    return dlc::cli::bad_input("dlc_security_probe",
                               "--server must be HOST:PORT, got '" + server + "'");
  // Made and tried before the probe, whose results must not meet a path error.
  if (const std::string err = dlc::cli::prepare_output_dir("--out", out_dir); !err.empty())
    return dlc::cli::bad_input("dlc_security_probe", err);
  options.timeout = std::chrono::milliseconds(3000);
  try {
    options.key = dlc::protocol::read_key_file(key_file.empty() ? dlc::protocol::default_key_path()
                                                                : key_file);
  } catch (const std::exception& e) {
    std::cerr << "dlc_security_probe: " << e.what() << "\n";
    return 1;
  }
  std::unique_ptr<dlc::client::PlanClient> observer_client;
  try {
    observer_client = std::make_unique<dlc::client::PlanClient>(options);
  } catch (const std::exception& e) {  // the --server address does not resolve
    return dlc::cli::bad_input("dlc_security_probe", e.what());
  }

  dlc::protocol::Sealer victim(options.key);
  const Capture captured = capture_victim(victim);
  std::vector<Row> rows;
  try {
    rows = run_attacks(options, *observer_client, captured, victim.session(), garbage, seed);
  } catch (const std::exception& e) {
    std::cerr << "dlc_security_probe: " << e.what() << "\n";
    return 1;
  }
  // Still serving: an authentic plan request after all of it.
  dlc::client::ClientOptions plan_options = options;
  plan_options.timeout = std::chrono::milliseconds(7000);
  dlc::client::PlanClient friendly(plan_options);
  dlc::v1::PlanRequest after_attacks = captured.plan;
  after_attacks.set_request_id(0);
  const auto served = friendly.plan(after_attacks);

  bool leaked = false;
  const std::string table = results_table(rows, served, &leaked);
  std::printf("%s\n", table.c_str());
  try {
    dlc::cli::write_file_atomically(out_dir + "/security_probe.md", table);
  } catch (const std::exception& e) {
    std::cerr << "dlc_security_probe: " << e.what() << "\n";
    return dlc::cli::kExitFailure;
  }
  std::printf("results in %s/security_probe.md\n", out_dir.c_str());
  if (leaked || !served.complete) {
    std::fprintf(
        stderr, "dlc_security_probe: %s\n",
        leaked ? "an unauthenticated sender got bytes back" : "the server stopped serving");
    return 6;
  }
  return 0;
}
