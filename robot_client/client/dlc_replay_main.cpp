// dlc_replay: re-sends the requests of a dlc_client --record log to a server and measures.
//   dlc_replay --server HOST:PORT --log FILE [--rate recorded|max|N] [--concurrency K] [--repeat N]
//              [--encoding compact|samples|both] [--out DIR]
// Every request gets a fresh request id (the server would otherwise answer from its cache), also
// on every pass of --repeat, so each replayed request is solved again. --key-file may be given
// several times, one robot key each: client k uses key k mod n, so --concurrency 2 with two keys
// plans for two robots at once; the summary has a line per robot.
// --encoding both sends every request twice in a row, with each trajectory encoding, and prints
// the chunks and transport of each and their ratio.
// Writes DIR/replay.csv (one row per request, with the reason of each refusal or timeout),
// DIR/summary.txt and DIR/latency_cdf.png; DIR is checked before the first request.
// Exit codes: 0 every request answered and none refused, 1 failure, 2 bad input, 3 some requests
// refused as bad requests (the summary gives each reason), 4 some requests not answered in time.
#include <sys/wait.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <numeric>
#include <sstream>
#include <thread>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/data_dir.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_client/plan_client.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_client/request_log.hpp"
#include "dlc_client/run_stats.hpp"
#include "dlc_protocol/host_port.hpp"
#include "dlc_protocol/key_file.hpp"

namespace {

using Clock = std::chrono::steady_clock;

// Bounds that keep a typo from running for days or from holding millions of rows in memory.
constexpr double kMaxRatePerSecond = 1e6;
constexpr double kMinRatePerSecond = 1e-3;
constexpr double kMaxScheduleSeconds = 24 * 3600;
constexpr std::size_t kMaxRequests = 1000000;

// A CSV field: quoted, with inner quotes doubled, when it holds a comma, quote or line break.
std::string csv_field(const std::string& text) {
  if (text.find_first_of(",\"\n\r") == std::string::npos) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += (c == '\n' || c == '\r') ? ' ' : c;
  }
  return out + "\"";
}

struct Row {
  std::size_t index = 0;
  std::string motion, encoding, robot;
  double scheduled_ms = 0, sent_ms = 0, latency_ms = 0;
  std::string status = "timeout";
  std::string reason;  // the server's error for a refusal, the client's for a timeout
  bool complete = false, verified = false;
  int attempts = 0, ack_requests = 0, busy_answers = 0;
  std::size_t chunks_requested = 0, chunks = 0, bytes = 0;
  // network_ms ("transport"): latency_ms - server_ms. overhead_ms: latency_ms - solve_ms -
  // queue_ms, everything but planning and waiting for a solver (encoding + transport).
  double solve_ms = 0, queue_ms = 0, server_ms = 0, encode_ms = 0, network_ms = 0, overhead_ms = 0;
  // Split of network_ms: first_chunk_ms - server_ms (protobuf serialization, chunking and the first
  // datagram on the server, its trip and verification on the client) and latency_ms -
  // first_chunk_ms (the remaining chunks); outside latency_ms: the client's protobuf decoding
  // (decode_ms) and verify_response (verify_ms).
  double first_chunk_ms = 0, to_first_chunk_ms = 0, rest_chunks_ms = 0, decode_ms = 0,
         verify_ms = 0;
};

// The command line of dlc_replay, as parsed and checked.
struct ReplayArgs {
  std::vector<std::string> key_files;
  std::string server, log, rate = "recorded", out_dir = "out/replay", plot_script,
                           encoding = "compact";
  std::size_t concurrency = 1, repeat = 1;
  std::uint32_t timeout_ms = 0;
  bool no_plot = false;
  dlc::client::ClientOptions options;
  double per_second = 0;  // --rate N; 0 for recorded and max
};

// Parses the command line into *a; an exit code when the program ends here (--help, --version,
// a bad option).
std::optional<int> parse_args(int argc, char** argv, ReplayArgs* a) {
  CLI::App app{"Replay a recorded request log against dlc_server and measure latency"};
  dlc::cli::setup(app, "dlc_replay",
                  "3 some requests refused as bad requests (reasons in the summary), 4 some "
                  "requests not answered in time");
  app.add_option("--server", a->server, "HOST:PORT of dlc_server")->required();
  app.add_option("--key-file", a->key_files,
                 "robot key file (default: the client's default path); repeat it for several "
                 "robots: client k uses key k mod n");
  app.add_option("--log", a->log, "request log written by dlc_client --record")->required();
  app.add_option("--rate", a->rate,
                 "recorded (keep the recorded gaps), max (as fast as the concurrency allows) or "
                 "N requests per second, N in [0.001, 1e6]; the schedule may last at most 24 h");
  app.add_option("--concurrency", a->concurrency, "requests in flight at once (clients)")
      ->transform(dlc::cli::unsigned_in(1, 256));
  app.add_option("--repeat", a->repeat,
                 "replay the log N times in a row (pass p keeps the log's order; with --rate "
                 "recorded it starts one recorded span plus one mean gap after pass p-1)")
      ->transform(dlc::cli::unsigned_in(1, kMaxRequests));
  app.add_option("--out", a->out_dir,
                 "output directory, created when missing (its replay.csv and summary.txt are "
                 "replaced)");
  app.add_option("--realtime-priority", a->options.realtime_priority,
                 "SCHED_FIFO priority (1-99) of each client while it waits for and receives an "
                 "answer (needs CAP_SYS_NICE; 0 = normal scheduling)")
      ->transform(dlc::cli::signed_in(0, 99));
  app.add_option("--encoding", a->encoding,
                 "trajectory encoding asked for: compact (default), samples (float32, as old "
                 "clients) or both (every request twice in a row, once with each)")
      ->check(CLI::IsMember({"compact", "samples", "both"}));
  app.add_option("--max-datagram", a->options.max_datagram,
                 "largest datagram sent and accepted (bytes; as the server's)")
      ->transform(dlc::cli::unsigned_in(132, 65507));
  app.add_option("--timeout-ms", a->timeout_ms, "per-request timeout (0: deadline + 5000 ms)")
      ->transform(dlc::cli::unsigned_in(0, 3600000));
  app.add_option("--plot-script", a->plot_script,
                 "latency plot script (default scripts/plot_replay.py)");
  app.add_flag("--no-plot", a->no_plot, "skip the PNG latency plot");
  return dlc::cli::parse(app, argc, argv);
}

// The server address, --rate and the results directory, checked (and the directory made) before
// anything is read or sent: a replay must not end in a path error. An exit code (2) when one
// fails.
std::optional<int> check_args(ReplayArgs* a) {
  if (!dlc::protocol::parse_host_port(a->server, &a->options.host, &a->options.port))
    return dlc::cli::bad_input("dlc_replay", "--server must be HOST:PORT, got '" + a->server + "'");
  if (a->rate != "recorded" && a->rate != "max") {
    const std::optional<double> r = dlc::cli::parse_finite(a->rate);
    if (!r || *r < kMinRatePerSecond || *r > kMaxRatePerSecond)
      return dlc::cli::bad_input("dlc_replay",
                                 "--rate: expected recorded, max or a number of requests per "
                                 "second in [0.001, 1000000], got '" +
                                     a->rate + "'");
    a->per_second = *r;
  }
  if (const std::string err = dlc::cli::prepare_output_dir("--out", a->out_dir); !err.empty())
    return dlc::cli::bad_input("dlc_replay", err);
  return std::nullopt;
}

// What is replayed: the log's requests, the robots' keys and when each request is sent.
struct Replay {
  std::vector<dlc::v1::RecordedRequest> records;
  std::vector<dlc::protocol::Key> keys;
  std::vector<std::string> robots;  // the key files' names, one per key
  std::size_t n_log = 0, per_request = 1, total = 0;
  std::vector<double> offset_ms;  // per request, from the start of the replay
};

// Request k replays record (k / per_request) % n_log; with --encoding both, k even asks for
// samples and k odd for compact.
void schedule(const ReplayArgs& a, Replay* p) {
  p->offset_ms.assign(p->total, 0.0);
  std::vector<double> recorded_ms(p->n_log, 0.0);
  for (std::size_t i = 0; i < p->n_log; ++i)
    recorded_ms[i] = std::max(0.0, (static_cast<double>(p->records[i].send_time_us()) -
                                    static_cast<double>(p->records[0].send_time_us())) /
                                       1000.0);
  // One pass of a recorded log lasts its span plus one mean gap, so pass p+1 does not start with
  // two requests at once.
  const double pass_ms = p->n_log > 1 ? recorded_ms.back() * static_cast<double>(p->n_log) /
                                            static_cast<double>(p->n_log - 1)
                                      : 0.0;
  for (std::size_t k = 0; k < p->total; ++k) {
    const std::size_t j = k / p->per_request;
    if (a.rate == "recorded")
      // j / n_log: the number of whole passes through the log before this request.
      p->offset_ms[k] =
          static_cast<double>(j / p->n_log) * pass_ms +  // NOLINT(bugprone-integer-division)
          recorded_ms[j % p->n_log];
    else if (a.per_second > 0)
      p->offset_ms[k] = 1000.0 * static_cast<double>(k) / a.per_second;
  }
}

// Reads the keys and the log, bounds the number of requests and the schedule's length, and
// schedules the requests. An exit code when the replay cannot run: 1 for an unreadable key or
// log, 2 for an empty log or too many requests.
std::optional<int> load_replay(ReplayArgs* a, Replay* p) {
  try {
    if (a->key_files.empty()) a->key_files.push_back(dlc::protocol::default_key_path());
    for (const std::string& f : a->key_files) {
      p->keys.push_back(dlc::protocol::read_key_file(f));
      p->robots.push_back(std::filesystem::path(f).stem().string());
    }
    p->records = dlc::client::read_records(a->log);
  } catch (const std::exception& e) {
    std::cerr << "dlc_replay: " << e.what() << "\n";
    return 1;
  }
  if (p->records.empty()) return dlc::cli::bad_input("dlc_replay", a->log + " holds no requests");
  p->n_log = p->records.size();
  p->per_request = a->encoding == "both" ? 2 : 1;
  const std::size_t n_log = p->n_log, per_request = p->per_request, repeat = a->repeat;
  if (n_log * per_request > kMaxRequests / repeat)
    return dlc::cli::bad_input("dlc_replay", "--repeat " + std::to_string(repeat) + " would send " +
                                                 std::to_string(n_log * per_request) + " x " +
                                                 std::to_string(repeat) + " requests; at most " +
                                                 std::to_string(kMaxRequests) + " per replay");
  p->total = n_log * repeat * per_request;
  const double per_second = a->per_second;
  if (per_second > 0 && static_cast<double>(p->total) / per_second > kMaxScheduleSeconds)
    return dlc::cli::bad_input(
        "dlc_replay", "--rate " + a->rate + " would spread " + std::to_string(p->total) +
                          " requests over " +
                          std::to_string(static_cast<double>(p->total) / per_second / 3600) +
                          " h; the schedule may last at most 24 h");
  schedule(*a, p);
  return std::nullopt;
}

// A row's answer: the exchange's transport counts and, when complete, the server's times, the
// derived splits and the verification. call_ms: the whole client call (decoding included).
void record_answer(const dlc::client::PlanExchange& ex, double call_ms, Row* row) {
  row->latency_ms = ex.latency_ms;
  row->first_chunk_ms = ex.first_chunk_ms;
  row->complete = ex.complete;
  row->attempts = ex.attempts;
  row->ack_requests = ex.ack_requests;
  row->busy_answers = ex.busy_answers;
  row->chunks_requested = ex.chunks_requested;
  row->chunks = ex.chunks;
  row->bytes = ex.bytes;
  if (!ex.complete) {
    if (ex.busy_answers > 0) row->status = "busy_timeout";
    row->reason = ex.error;
    return;
  }
  const auto& r = ex.response;
  row->status = dlc::v1::Status_Name(r.status());
  if (r.status() != dlc::v1::STATUS_OK) row->reason = r.error();
  row->solve_ms = r.summary().solve_ms();
  row->queue_ms = r.summary().queue_ms();
  row->server_ms = r.summary().server_ms();
  row->encode_ms = std::max(0.0, row->server_ms - row->solve_ms - row->queue_ms);
  row->network_ms = std::max(0.0, row->latency_ms - row->server_ms);
  row->overhead_ms = std::max(0.0, row->latency_ms - row->solve_ms - row->queue_ms);
  row->to_first_chunk_ms = std::max(0.0, row->first_chunk_ms - row->server_ms);
  row->rest_chunks_ms = std::max(0.0, row->latency_ms - row->first_chunk_ms);
  row->decode_ms = std::max(0.0, call_ms - row->latency_ms);
  const auto verify_start = Clock::now();
  row->verified = dlc::client::verify_response(r, nullptr).empty();
  row->verify_ms = std::chrono::duration<double, std::milli>(Clock::now() - verify_start).count();
}

// The replay's outcome: one row per request, its wall time, and the first client that could not
// be set up (the replay stops) or could not get real-time scheduling (it goes on).
struct ReplayRun {
  std::vector<Row> rows;
  double wall_ms = 0;
  std::string setup_error, realtime_error;
};

// Sends every request on its schedule from --concurrency clients (client k with key k mod n).
ReplayRun run_replay(const ReplayArgs& a, const Replay& p) {
  ReplayRun run;
  run.rows.resize(p.total);
  std::atomic<std::size_t> next{0};
  const auto start = Clock::now();
  std::mutex error_mutex;
  std::atomic<std::size_t> next_worker{0};
  auto worker = [&] {
    const std::size_t robot = next_worker.fetch_add(1) % p.keys.size();
    std::unique_ptr<dlc::client::PlanClient> client;
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= p.total) return;
      dlc::v1::PlanRequest req = p.records[(i / p.per_request) % p.n_log].request();
      req.set_request_id(dlc::protocol::random_request_id());
      const bool samples = a.encoding == "samples" || (a.encoding == "both" && i % 2 == 0);
      req.set_trajectory_encoding(samples ? dlc::v1::TRAJECTORY_ENCODING_SAMPLES
                                          : dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
      dlc::client::ClientOptions o = a.options;
      o.key = p.keys[robot];
      o.timeout = std::chrono::milliseconds(
          a.timeout_ms ? a.timeout_ms : (req.deadline_ms() ? req.deadline_ms() : 2000) + 5000);
      try {
        if (!client || o.timeout != a.options.timeout)
          client = std::make_unique<dlc::client::PlanClient>(o);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lock(error_mutex);
        run.setup_error = e.what();
        return;
      }
      Row& row = run.rows[i];
      row.index = i;
      row.motion = req.motion();
      row.robot = p.robots[robot];
      row.encoding = samples ? "samples" : "compact";
      row.scheduled_ms = p.offset_ms[i];
      std::this_thread::sleep_until(
          start + std::chrono::microseconds(static_cast<long long>(p.offset_ms[i] * 1000)));
      row.sent_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      const auto call_start = Clock::now();
      const auto ex = client->plan(req);
      if (!client->realtime_error().empty()) {
        std::lock_guard<std::mutex> lock(error_mutex);
        run.realtime_error = client->realtime_error();
      }
      record_answer(
          ex, std::chrono::duration<double, std::milli>(Clock::now() - call_start).count(), &row);
    }
  };
  std::vector<std::thread> threads;
  for (std::size_t k = 0; k < std::min(a.concurrency, p.total); ++k) threads.emplace_back(worker);
  for (auto& t : threads) t.join();
  run.wall_ms = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
  return run;
}

// replay.csv: one row per request, the reason of a refusal or timeout last.
std::string csv_text(const std::vector<Row>& rows) {
  std::string csv_text =
      "index,motion,scheduled_ms,sent_ms,latency_ms,status,complete,verified,attempts,"
      "ack_requests,chunks_requested,chunks,busy_answers,solve_ms,queue_ms,server_ms,encode_ms,"
      "network_ms,first_chunk_ms,to_first_chunk_ms,rest_chunks_ms,decode_ms,verify_ms,overhead_"
      "ms,encoding,bytes,robot,reason\n";
  for (const Row& r : rows) {
    char buf[640];
    std::snprintf(buf, sizeof buf,
                  "%zu,%s,%.3f,%.3f,%.3f,%s,%d,%d,%d,%d,%zu,%zu,%d,%.3f,%.3f,%.3f,%.3f,%.3f,%.3f,"
                  "%.3f,%.3f,%.3f,%.3f,%.3f,%s,%zu,%s,",
                  r.index, r.motion.c_str(), r.scheduled_ms, r.sent_ms, r.latency_ms,
                  r.status.c_str(), r.complete, r.verified, r.attempts, r.ack_requests,
                  r.chunks_requested, r.chunks, r.busy_answers, r.solve_ms, r.queue_ms, r.server_ms,
                  r.encode_ms, r.network_ms, r.first_chunk_ms, r.to_first_chunk_ms,
                  r.rest_chunks_ms, r.decode_ms, r.verify_ms, r.overhead_ms, r.encoding.c_str(),
                  r.bytes, r.robot.c_str());
    csv_text += buf + csv_field(r.reason) + "\n";
  }
  return csv_text;
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : *std::max_element(v.begin(), v.end());
}

double mean_of(const std::vector<double>& v) {
  return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / static_cast<double>(v.size());
}

// The answered requests' times and the counts of each outcome.
struct Tally {
  std::vector<double> lat, solve, queue, encode, network, overhead, to_first, rest, decode, verify;
  std::size_t ok = 0, best_effort = 0, bad = 0, timeouts = 0, retries = 0, acks = 0, chunks_req = 0,
              busy = 0;
};

Tally tally(const std::vector<Row>& rows) {
  Tally t;
  for (const Row& r : rows) {
    t.retries += static_cast<std::size_t>(std::max(0, r.attempts - 1));
    t.acks += static_cast<std::size_t>(r.ack_requests);
    t.chunks_req += r.chunks_requested;
    t.busy += static_cast<std::size_t>(r.busy_answers);
    if (!r.complete) {
      ++t.timeouts;
      continue;
    }
    t.lat.push_back(r.latency_ms);
    t.solve.push_back(r.solve_ms);
    t.queue.push_back(r.queue_ms);
    t.encode.push_back(r.encode_ms);
    t.network.push_back(r.network_ms);
    t.overhead.push_back(r.overhead_ms);
    t.to_first.push_back(r.to_first_chunk_ms);
    t.rest.push_back(r.rest_chunks_ms);
    t.decode.push_back(r.decode_ms);
    t.verify.push_back(r.verify_ms);
    if (r.status == "STATUS_OK" && r.verified)
      ++t.ok;
    else if (r.status == "STATUS_BAD_REQUEST")
      ++t.bad;
    else
      ++t.best_effort;
  }
  return t;
}

// Each refusal's reason, one line per distinct reason with the requests it refused.
void summarize_refusals(const std::vector<Row>& rows, std::ostringstream& s) {
  std::map<std::string, std::vector<std::size_t>> refusals;
  for (const Row& r : rows)
    if (r.complete && r.status == "STATUS_BAD_REQUEST")
      refusals[r.motion + ": " + r.reason].push_back(r.index);
  for (const auto& [reason, indices] : refusals) {
    std::string which;
    for (std::size_t k = 0; k < indices.size() && k < 10; ++k)
      which += (k ? ", " : "") + std::to_string(indices[k]);
    if (indices.size() > 10) which += ", ...";
    s << "refused         " << indices.size() << " x " << reason << " (request " << which << ")\n";
  }
}

// The latency lines: round trip, its parts (solve, queue, transport, overhead) and the client's.
void summarize_latency(const Tally& t, std::ostringstream& s) {
  using dlc::client::percentile;
  char buf[256];
  std::snprintf(buf, sizeof buf,
                "retransmission  %zu request retries, %zu chunk re-requests (%zu chunks), %zu busy "
                "answers\n",
                t.retries, t.acks, t.chunks_req, t.busy);
  s << buf;
  std::snprintf(buf, sizeof buf, "latency ms      p50 %.1f  p90 %.1f  p99 %.1f  max %.1f\n",
                percentile(t.lat, 0.5), percentile(t.lat, 0.9), percentile(t.lat, 0.99),
                max_of(t.lat));
  s << buf;
  std::snprintf(buf, sizeof buf,
                "median ms       solve %.1f  queue %.1f  server encoding %.2f  transport+client "
                "%.2f (round trip - server time)\n",
                percentile(t.solve, 0.5), percentile(t.queue, 0.5), percentile(t.encode, 0.5),
                percentile(t.network, 0.5));
  s << buf;
  std::snprintf(buf, sizeof buf, "solve ms        p50 %.1f  p90 %.1f  p99 %.1f  max %.1f\n",
                percentile(t.solve, 0.5), percentile(t.solve, 0.9), percentile(t.solve, 0.99),
                max_of(t.solve));
  s << buf;
  std::snprintf(
      buf, sizeof buf,
      "transport ms    p50 %.2f  p90 %.2f  p99 %.2f  max %.2f (round trip - server time)\n",
      percentile(t.network, 0.5), percentile(t.network, 0.9), percentile(t.network, 0.99),
      max_of(t.network));
  s << buf;
  std::snprintf(
      buf, sizeof buf,
      "overhead ms     p50 %.2f  p90 %.2f  p99 %.2f  max %.2f (round trip - solve - queue: "
      "encoding + transport)\n",
      percentile(t.overhead, 0.5), percentile(t.overhead, 0.9), percentile(t.overhead, 0.99),
      max_of(t.overhead));
  s << buf;
  std::snprintf(buf, sizeof buf,
                "  split p50/p99 first chunk %.2f/%.2f (server serialization + first datagram), "
                "other chunks %.2f/%.2f\n",
                percentile(t.to_first, 0.5), percentile(t.to_first, 0.99), percentile(t.rest, 0.5),
                percentile(t.rest, 0.99));
  s << buf;
  std::snprintf(
      buf, sizeof buf,
      "client ms       p50/p99 decode %.2f/%.2f  verify %.2f/%.2f (after the round trip)\n",
      percentile(t.decode, 0.5), percentile(t.decode, 0.99), percentile(t.verify, 0.5),
      percentile(t.verify, 0.99));
  s << buf;
}

// Per encoding: chunks and bytes per plan and the transport, and with both their ratios.
void summarize_encodings(const std::vector<Row>& rows, std::ostringstream& s) {
  using dlc::client::percentile;
  struct PerEncoding {
    std::vector<double> chunks, bytes, network;
  };
  std::map<std::string, PerEncoding> by_encoding;
  for (const Row& r : rows) {
    if (!r.complete || r.status == "STATUS_BAD_REQUEST") continue;
    PerEncoding& e = by_encoding[r.encoding];
    e.chunks.push_back(static_cast<double>(r.chunks));
    e.bytes.push_back(static_cast<double>(r.bytes));
    e.network.push_back(r.network_ms);
  }
  char buf[256];
  for (const auto& [name, e] : by_encoding) {
    std::snprintf(buf, sizeof buf,
                  "%-8s        %zu plans: chunks mean %.1f (max %.0f), bytes mean %.0f; transport "
                  "ms p50 %.2f  p90 %.2f  p99 %.2f  max %.2f\n",
                  name.c_str(), e.chunks.size(), mean_of(e.chunks), max_of(e.chunks),
                  mean_of(e.bytes), percentile(e.network, 0.5), percentile(e.network, 0.9),
                  percentile(e.network, 0.99), max_of(e.network));
    s << buf;
  }
  if (by_encoding.count("samples") && by_encoding.count("compact")) {
    const PerEncoding& a = by_encoding["samples"];
    const PerEncoding& b = by_encoding["compact"];
    std::snprintf(buf, sizeof buf,
                  "ratio           samples / compact: chunks %.2f x, bytes %.2f x, transport p50 "
                  "%.2f x, p90 %.2f x, p99 %.2f x\n",
                  mean_of(a.chunks) / mean_of(b.chunks), mean_of(a.bytes) / mean_of(b.bytes),
                  percentile(a.network, 0.5) / percentile(b.network, 0.5),
                  percentile(a.network, 0.9) / percentile(b.network, 0.9),
                  percentile(a.network, 0.99) / percentile(b.network, 0.99));
    s << buf;
  }
}

// With several keys, a line per robot.
void summarize_robots(const std::vector<Row>& rows, const std::vector<std::string>& robots,
                      std::ostringstream& s) {
  char buf[256];
  for (const std::string& name : robots) {
    std::vector<double> net;
    std::size_t asked = 0, answered_ok = 0;
    for (const Row& r : rows) {
      if (r.robot != name) continue;
      ++asked;
      if (!r.complete) continue;
      net.push_back(r.network_ms);
      if (r.status == "STATUS_OK" && r.verified) ++answered_ok;
    }
    std::snprintf(buf, sizeof buf,
                  "robot %-10s %zu requests, %zu answered, %zu ok (verified); transport ms p50 "
                  "%.2f  p99 %.2f\n",
                  name.c_str(), asked, net.size(), answered_ok, dlc::client::percentile(net, 0.5),
                  dlc::client::percentile(net, 0.99));
    s << buf;
  }
}

// Draws DIR/latency_cdf.png from the CSV with the plot script; its summary line.
std::string draw_plot(const ReplayArgs& a, const std::string& csv) {
  const std::string plot_script =
      a.plot_script.empty() ? dlc::cli::default_scripts_dir() + "/plot_replay.py" : a.plot_script;
  const std::string png = a.out_dir + "/latency_cdf.png";
  // The script's own message (a missing matplotlib, a CSV it cannot read) goes to stderr.
  const std::string cmd =
      "/usr/bin/python3 '" + plot_script + "' '" + csv + "' '" + png + "' >/dev/null";
  const int status = std::system(cmd.c_str());
  std::ostringstream s;
  if (status == 0)
    s << "latency plot    " << png << "\n";
  else
    s << "latency plot    not drawn (" << plot_script << " exited with status "
      << (WIFEXITED(status) ? WEXITSTATUS(status) : status)
      << "; it needs python3-matplotlib, its message is on stderr)\n";
  return s.str();
}

// The summary of the replay (summary.txt and stdout). csv_error: why replay.csv was not written
// ("" when it was); the plot is drawn only from a written CSV.
std::string summary_text(const ReplayArgs& a, const Replay& p, const ReplayRun& run, const Tally& t,
                         const std::string& load_before, const std::string& csv,
                         const std::string& csv_error) {
  std::ostringstream s;
  char buf[256];
  std::snprintf(
      buf, sizeof buf,
      "requests        %zu (%zu in the log x %zu%s, rate %s, concurrency %zu) in %.1f s\n",
      run.rows.size(), p.n_log, a.repeat, p.per_request == 2 ? " x 2 encodings" : "",
      a.rate.c_str(), a.concurrency, run.wall_ms / 1000.0);
  s << buf;
  std::snprintf(
      buf, sizeof buf,
      "answered        %zu: %zu ok (verified), %zu best effort/deadline, %zu bad request; "
      "%zu timeouts\n",
      t.lat.size(), t.ok, t.best_effort, t.bad, t.timeouts);
  s << buf;
  summarize_refusals(run.rows, s);
  summarize_latency(t, s);
  summarize_encodings(run.rows, s);
  if (p.keys.size() > 1) summarize_robots(run.rows, p.robots, s);
  if (a.options.realtime_priority > 0)
    s << "scheduling      "
      << (run.realtime_error.empty()
              ? "SCHED_FIFO priority " + std::to_string(a.options.realtime_priority) +
                    " while waiting for and receiving each answer"
              : "normal: " + run.realtime_error)
      << "\n";
  s << "machine load    " << load_before << " before, " << dlc::client::load_average() << " after ("
    << std::thread::hardware_concurrency() << " cores; 1, 5, 15 min load averages)\n";
  if (csv_error.empty())
    s << "results         " << csv << "\n";
  else
    s << "results         NOT written: " << csv_error << "\n";
  if (!a.no_plot && csv_error.empty()) s << draw_plot(a, csv);
  return s.str();
}

}  // namespace

int main(int argc, char** argv) {
  ReplayArgs a;
  if (const auto rc = parse_args(argc, argv, &a)) return *rc;
  if (const auto rc = check_args(&a)) return *rc;
  Replay p;
  if (const auto rc = load_replay(&a, &p)) return *rc;
  try {
    dlc::client::ClientOptions o = a.options;
    o.key = p.keys[0];
    dlc::client::PlanClient probe(o);  // resolves --server before the first request
  } catch (const std::exception& e) {
    return dlc::cli::bad_input("dlc_replay", e.what());
  }
  const std::string load_before = dlc::client::load_average();
  const ReplayRun run = run_replay(a, p);
  if (!run.setup_error.empty()) {
    std::cerr << "dlc_replay: " << run.setup_error << "\n";
    return 1;
  }

  const std::string csv = a.out_dir + "/replay.csv";
  std::string write_error;
  try {
    dlc::cli::write_file_atomically(csv, csv_text(run.rows));
  } catch (const std::exception& e) {
    write_error = e.what();
  }
  const Tally t = tally(run.rows);
  const std::string summary = summary_text(a, p, run, t, load_before, csv, write_error);
  // The summary reaches stdout even when the directory went away during the replay.
  std::printf("%s", summary.c_str());
  try {
    dlc::cli::write_file_atomically(a.out_dir + "/summary.txt", summary);
  } catch (const std::exception& e) {
    if (write_error.empty()) write_error = e.what();
  }
  if (!write_error.empty()) {
    std::cerr << "dlc_replay: " << write_error << "\n";
    return dlc::cli::kExitFailure;
  }
  if (t.timeouts > 0) return 4;
  if (t.bad > 0) {
    std::cerr << "dlc_replay: " << t.bad << " of " << run.rows.size()
              << " requests refused as bad requests (reasons above and in " << csv << ")\n";
    return 3;
  }
  return 0;
}
