// dlc_transport_bench: where the time of a plan's way from the planner to the robot goes, part by
// part, without the planner and without the server's threads: each request of a recorded log is
// planned once, then each part is timed --runs times per plan.
//   dlc_transport_bench [--log FILE] [--runs N] [--max-datagram N] [--encoding E] [--out DIR]
// Parts: the server's encoding (planner result -> PlanResponse), for comparison the plan file's
// JSON (the first half of the former encoding path), protobuf serialization, chunking, sealing
// (encrypting, XChaCha20-Poly1305) every chunk, the burst of sealed datagrams on loopback to a
// receiving thread that opens and reassembles them (send start -> message complete), opening
// (decrypting) every chunk alone, opening and reassembling alone, the client's protobuf parsing
// (with the expansion of a compact trajectory) and verify_response. Each part is timed for both
// trajectory encodings (samples and compact, alternating), unless --encoding names one. Prints
// p50/p90/p99/max per part and writes DIR/transport_bench.csv and DIR/summary.txt.
// Exit codes: 0 done, 1 failure, 2 bad input (including a log with no request the planner takes).
#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "dlc/plan_file.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_client/request_log.hpp"
#include "dlc_client/run_stats.hpp"
#include "dlc_proto/compact_trajectory.hpp"
#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "dlc_server/datagram_sender.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "dlc_server/request_mapping.hpp"

namespace {

using Clock = std::chrono::steady_clock;
using udp = boost::asio::ip::udp;

double ms_since(Clock::time_point t) {
  return std::chrono::duration<double, std::milli>(Clock::now() - t).count();
}

// Receives datagrams on its own thread like the robot client does (poll, then drain), opens and
// reassembles them, and stamps the moment a message is complete.
class Receiver {
 public:
  Receiver(const dlc::protocol::Key& key, std::size_t max_datagram)
      : socket_(io_, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)),
        key_(key),
        max_datagram_(max_datagram) {
    socket_.set_option(boost::asio::socket_base::receive_buffer_size(4 << 20));
    thread_ = std::thread([this] { loop(); });
  }
  ~Receiver() {
    stop_ = true;
    thread_.join();
  }
  udp::endpoint endpoint() const { return socket_.local_endpoint(); }
  // Waits for the next complete message; returns its completion time.
  Clock::time_point wait_complete() {
    while (completed_.load() == taken_) std::this_thread::yield();
    ++taken_;
    return Clock::time_point(Clock::duration(last_complete_.load()));
  }

 private:
  void loop() {
    dlc::protocol::OpenerOptions oo;
    oo.max_datagram = max_datagram_;
    dlc::protocol::Opener opener(key_, oo);
    dlc::protocol::ReassemblerOptions ro;
    ro.max_chunk_payload = max_datagram_ - dlc::protocol::kOverhead;
    dlc::protocol::Reassembler reassembler(ro);
    dlc::protocol::DropCounters drops;
    std::vector<std::uint8_t> buf(max_datagram_ + 1);
    socket_.non_blocking(true);
    while (!stop_) {
      boost::system::error_code ec;
      const std::size_t n = socket_.receive(boost::asio::buffer(buf), 0, ec);
      if (ec == boost::asio::error::would_block) {
        socket_.wait(udp::socket::wait_read, ec);  // blocks; the sender's next burst wakes it
        continue;
      }
      if (ec) continue;
      const auto d = opener.open(buf.data(), n, drops);
      if (!d) continue;
      if (const auto m = reassembler.add(*d, Clock::now(), drops)) {
        last_complete_ = Clock::now().time_since_epoch().count();
        ++completed_;
      }
    }
  }
  boost::asio::io_context io_;
  udp::socket socket_;
  dlc::protocol::Key key_;
  std::size_t max_datagram_;
  std::thread thread_;
  std::atomic<bool> stop_{false};
  std::atomic<std::uint64_t> completed_{0};
  std::uint64_t taken_ = 0;
  std::atomic<Clock::rep> last_complete_{0};
};

}  // namespace

int run(const std::string& log, const std::string& out_dir, std::size_t runs,
        std::size_t max_datagram, const std::string& encoding);

int main(int argc, char** argv) {
  CLI::App app{"Time the parts of a plan's way from the planner to the robot"};
  dlc::cli::setup(app, "dlc_transport_bench");
  std::string log = dlc::default_data_dir() + "/recordings/sample.dlcrec",
              out_dir = "out/transport_bench";
  std::size_t runs = 50, max_datagram = dlc::protocol::kDefaultMaxDatagram;
  app.add_option("--log", log, "request log (dlc_client --record); default the sample recording");
  app.add_option("--runs", runs, "timed runs of each part per plan")
      ->transform(dlc::cli::unsigned_in(1, 100000));
  app.add_option("--max-datagram", max_datagram, "largest datagram (bytes)")
      ->transform(dlc::cli::unsigned_in(132, 65507));
  app.add_option("--out", out_dir,
                 "output directory, created when missing (its files are replaced)");
  std::string encoding = "both";
  app.add_option("--encoding", encoding,
                 "trajectory encoding: samples (float32), compact (COMPACT_V1) or both, "
                 "alternating run by run (default)")
      ->check(CLI::IsMember({"samples", "compact", "both"}));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (const std::string err = dlc::cli::prepare_output_dir("--out", out_dir); !err.empty())
    return dlc::cli::bad_input("dlc_transport_bench", err);
  try {
    return run(log, out_dir, runs, max_datagram, encoding);
  } catch (const std::exception& e) {
    std::cerr << "dlc_transport_bench: " << e.what() << "\n";
    return dlc::cli::kExitFailure;
  }
}

namespace {

const char* const kParts[] = {"encode",   "plan_file_json",  "serialize",      "split", "seal_all",
                              "open_all", "open_reassemble", "burst_loopback", "parse", "verify"};

// Per encoding: the times of each part, and chunk and byte counts per plan.
struct Results {
  std::map<std::string, std::vector<double>> times;
  std::vector<std::size_t> chunk_counts, byte_counts;
};

using Encodings = std::vector<std::pair<std::string, dlc::v1::TrajectoryEncoding>>;

// The log's requests the planner takes (a refused one is skipped with a message).
std::vector<dlc::server::MappedRequest> map_requests(
    const std::vector<dlc::v1::RecordedRequest>& records, const dlc::PlannerContext& ctx) {
  std::vector<dlc::server::MappedRequest> mapped;
  for (const auto& rec : records) {
    dlc::server::MappedRequest m = dlc::server::map_request(rec.request(), ctx);
    if (!m.error.empty()) {
      std::cerr << "dlc_transport_bench: skipping a request: " << m.error << "\n";
      continue;
    }
    mapped.push_back(std::move(m));
  }
  return mapped;
}

// Each request planned once, as the server would (its library warm start when asked for).
std::vector<dlc::Plan> plan_all(const dlc::PlannerContext& ctx,
                                const std::vector<dlc::server::MappedRequest>& mapped) {
  const dlc::PremotionLibrary library =
      dlc::PremotionLibrary::load(dlc::PremotionLibrary::default_dir(), ctx.model.hash());
  dlc::optim::ThreadPool pool(2);
  std::vector<dlc::Plan> plans;
  for (const dlc::server::MappedRequest& m : mapped) {
    dlc::PlannerParameters params;
    params.seed = m.seed;
    if (m.use_library) params.warm_start.library = &library;
    plans.push_back(dlc::plan_jump(ctx, m.motion, m.request, params, &pool));
  }
  return plans;
}

dlc::protocol::Key bench_key() {
  dlc::protocol::Key key{};
  for (std::size_t i = 0; i < key.size(); ++i) key[i] = static_cast<std::uint8_t>(i * 13 + 1);
  return key;
}

// One timed run of every part for one plan in one encoding.
struct PartRun {
  std::map<std::string, double> t;  // ms per part
  std::size_t bytes = 0;            // the serialized response
  std::uint16_t chunks = 0;
  int samples = 0;                         // the parsed response's trajectory samples
  std::string expand_error, verify_error;  // empty: the response parses and verifies
};

// The way from the planner's result to the robot: the sealer, the sending socket and the
// receiving thread on loopback, with the message ids so far.
class Transport {
 public:
  explicit Transport(std::size_t max_datagram)
      : max_datagram_(max_datagram),
        sealer_(key_, 7),
        sender_(max_datagram),
        receiver_(key_, max_datagram),
        to_(receiver_.endpoint()),
        send_socket_(io_, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)),
        sealed_(max_datagram) {
    send_socket_.set_option(boost::asio::socket_base::send_buffer_size(4 << 20));
  }

  PartRun time_parts(const dlc::RobotModel& model, const dlc::Plan& plan, double dt,
                     dlc::v1::TrajectoryEncoding enc);

 private:
  void time_opening(const std::vector<dlc::protocol::Bytes>& datagrams, PartRun* r) const;

  const dlc::protocol::Key key_ = bench_key();
  std::size_t max_datagram_;
  dlc::protocol::Sealer sealer_;
  dlc::server::DatagramSender sender_;
  Receiver receiver_;
  udp::endpoint to_;
  boost::asio::io_context io_;
  udp::socket send_socket_;
  std::vector<std::uint8_t> sealed_;
  std::uint64_t message_id_ = 0;
};

PartRun Transport::time_parts(const dlc::RobotModel& model, const dlc::Plan& plan, double dt,
                              dlc::v1::TrajectoryEncoding enc) {
  PartRun r;
  std::map<std::string, double>& t = r.t;
  auto t0 = Clock::now();
  dlc::v1::PlanResponse response;
  dlc::server::encode_plan(model, plan, dt, &response, enc);
  t["encode"] = ms_since(t0);
  t0 = Clock::now();
  const auto doc = dlc::plan_to_json(model, plan, dt);
  t["plan_file_json"] = ms_since(t0);
  const std::uint64_t id = ++message_id_;
  response.set_request_id(id);
  response.set_schema_version(1);
  response.set_status(plan.feasible ? dlc::v1::STATUS_OK : dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
  t0 = Clock::now();
  const std::string bytes = response.SerializeAsString();
  t["serialize"] = ms_since(t0);
  t0 = Clock::now();
  const auto chunks = dlc::protocol::split_message(bytes, max_datagram_);
  t["split"] = ms_since(t0);
  const auto count = static_cast<std::uint16_t>(chunks.size());
  std::vector<dlc::protocol::Bytes> datagrams;
  t0 = Clock::now();
  for (std::uint16_t i = 0; i < count; ++i)
    sealer_.seal_into(dlc::protocol::MessageType::plan_response, id, i, count,
                      reinterpret_cast<const std::uint8_t*>(chunks[i].data()), chunks[i].size(),
                      sealed_.data());
  t["seal_all"] = ms_since(t0);
  for (std::uint16_t i = 0; i < count; ++i)
    datagrams.push_back(
        sealer_.seal(dlc::protocol::MessageType::plan_response, id, i, count, chunks[i]));
  time_opening(datagrams, &r);
  t0 = Clock::now();
  sender_.send(send_socket_.native_handle(), to_.data(), static_cast<socklen_t>(to_.size()),
               sealer_, dlc::protocol::MessageType::plan_response, id, chunks);
  const auto done = receiver_.wait_complete();
  t["burst_loopback"] = std::chrono::duration<double, std::milli>(done - t0).count();
  // Parsing as PlanClient::plan does it: protobuf, then a compact trajectory expanded.
  dlc::v1::PlanResponse parsed;
  t0 = Clock::now();
  parsed.ParseFromString(bytes);
  r.expand_error = dlc::compact::expand_response(&parsed);
  t["parse"] = ms_since(t0);
  t0 = Clock::now();
  r.verify_error = dlc::client::verify_response(parsed, nullptr);
  t["verify"] = ms_since(t0);
  r.bytes = bytes.size();
  r.chunks = count;
  r.samples = parsed.trajectory().samples_size();
  return r;
}

// Opening every datagram alone, and opening with reassembly, as the robot's opener does it.
void Transport::time_opening(const std::vector<dlc::protocol::Bytes>& datagrams, PartRun* r) const {
  dlc::protocol::OpenerOptions oo;
  oo.max_datagram = max_datagram_;
  oo.freshness.check_time = false;  // the robot's opener
  {
    dlc::protocol::Opener opener(key_, oo);
    dlc::protocol::DropCounters drops;
    const auto t0 = Clock::now();
    for (const auto& dg : datagrams) opener.open(dg.data(), dg.size(), drops);
    r->t["open_all"] = ms_since(t0);
  }
  {
    dlc::protocol::Opener opener(key_, oo);
    dlc::protocol::ReassemblerOptions ro;
    ro.max_chunk_payload = max_datagram_ - dlc::protocol::kOverhead;
    dlc::protocol::Reassembler reassembler(ro);
    dlc::protocol::DropCounters drops;
    const auto t0 = Clock::now();
    for (const auto& dg : datagrams)
      if (const auto d = opener.open(dg.data(), dg.size(), drops)) reassembler.add(*d, t0, drops);
    r->t["open_reassemble"] = ms_since(t0);
  }
}

double mean(const std::vector<std::size_t>& v) {
  double sum = 0;
  for (const std::size_t x : v) sum += static_cast<double>(x);
  return v.empty() ? 0.0 : sum / static_cast<double>(v.size());
}

// The printed summary (also summary.txt): sizes per encoding, then the parts' percentiles.
std::string summary_text(std::size_t plans, const std::string& log, std::size_t runs,
                         std::size_t max_datagram, const Encodings& encodings,
                         const std::map<std::string, Results>& results,
                         const std::string& load_before, const std::string& out_dir) {
  std::ostringstream s;
  char buf[256];
  std::snprintf(buf, sizeof buf, "plans           %zu (%s), %zu runs each, max datagram %zu B\n",
                plans, log.c_str(), runs, max_datagram);
  s << buf;
  for (const auto& [name, enc] : encodings) {
    const Results& res = results.at(name);
    const auto& c = res.chunk_counts;
    const auto& b = res.byte_counts;
    std::snprintf(buf, sizeof buf,
                  "%-8s        chunks per plan %zu..%zu (mean %.1f), bytes %zu..%zu (mean %.0f)\n",
                  name.c_str(), *std::min_element(c.begin(), c.end()),
                  *std::max_element(c.begin(), c.end()), mean(c),
                  *std::min_element(b.begin(), b.end()), *std::max_element(b.begin(), b.end()),
                  mean(b));
    s << buf;
  }
  if (encodings.size() == 2) {
    const Results& a = results.at("samples");
    const Results& b = results.at("compact");
    std::snprintf(buf, sizeof buf,
                  "ratio           samples / compact: %.2f x the chunks, %.2f x the bytes "
                  "(means)\n",
                  mean(a.chunk_counts) / mean(b.chunk_counts),
                  mean(a.byte_counts) / mean(b.byte_counts));
    s << buf;
  }
  s << "part (ms)          encoding      p50      p90      p99      max\n";
  for (const char* p : kParts) {
    for (const auto& [name, enc] : encodings) {
      const auto& v = results.at(name).times.at(p);
      std::snprintf(buf, sizeof buf, "%-18s %-8s %8.3f %8.3f %8.3f %8.3f\n", p, name.c_str(),
                    dlc::client::percentile(v, 0.5), dlc::client::percentile(v, 0.9),
                    dlc::client::percentile(v, 0.99), *std::max_element(v.begin(), v.end()));
      s << buf;
    }
  }
  s << "machine load    " << load_before << " before, " << dlc::client::load_average() << " after ("
    << std::thread::hardware_concurrency() << " cores)\n";
  s << "results         " << out_dir << "/transport_bench.csv\n";
  return s.str();
}

}  // namespace

int run(const std::string& log, const std::string& out_dir, std::size_t runs,
        std::size_t max_datagram, const std::string& encoding) {
  std::vector<dlc::v1::RecordedRequest> records;
  try {
    records = dlc::client::read_records(log);
  } catch (const std::exception& e) {
    return dlc::cli::bad_input("dlc_transport_bench", "--log: " + std::string(e.what()));
  }
  if (records.empty())
    return dlc::cli::bad_input("dlc_transport_bench", "--log " + log + " holds no requests");
  const dlc::PlannerContext ctx = dlc::PlannerContext::load(dlc::default_data_dir());
  // Every request is mapped before any is planned, so a log the planner refuses stops here.
  const std::vector<dlc::server::MappedRequest> mapped = map_requests(records, ctx);
  if (mapped.empty())
    return dlc::cli::bad_input("dlc_transport_bench",
                               "--log " + log + ": the planner refuses every request in it");
  const double dt = 1.0 / ctx.model.control_rate_hz;
  const std::vector<dlc::Plan> plans = plan_all(ctx, mapped);
  std::fprintf(stderr, "dlc_transport_bench: %zu plans, %zu runs each\n", plans.size(), runs);

  Transport transport(max_datagram);
  Encodings encodings;
  if (encoding != "compact")
    encodings.emplace_back("samples", dlc::v1::TRAJECTORY_ENCODING_SAMPLES);
  if (encoding != "samples")
    encodings.emplace_back("compact", dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
  std::map<std::string, Results> results;
  const std::string load_before = dlc::client::load_average();
  std::ostringstream csv_rows;
  csv_rows << "plan,motion,encoding,samples,bytes,chunks,run";
  for (const char* p : kParts) csv_rows << "," << p << "_ms";
  csv_rows << "\n";
  for (std::size_t k = 0; k < plans.size(); ++k) {
    const dlc::Plan& plan = plans[k];
    // The encodings alternate run by run, so both see the same moments of the machine's load.
    for (std::size_t run = 0; run < runs; ++run) {
      for (const auto& [name, enc] : encodings) {
        Results& res = results[name];
        PartRun r = transport.time_parts(ctx.model, plan, dt, enc);
        if (run == 0 && (!r.verify_error.empty() || !r.expand_error.empty()) && plan.feasible)
          std::fprintf(stderr, "dlc_transport_bench: plan %zu (%s) does not verify: %s%s\n", k,
                       name.c_str(), r.expand_error.c_str(), r.verify_error.c_str());
        csv_rows << k << "," << plan.motion << "," << name << "," << r.samples << "," << r.bytes
                 << "," << r.chunks << "," << run;
        for (const char* p : kParts) {
          res.times[p].push_back(r.t[p]);
          csv_rows << "," << r.t[p];
        }
        csv_rows << "\n";
        if (run == 0) {
          res.chunk_counts.push_back(r.chunks);
          res.byte_counts.push_back(r.bytes);
        }
      }
    }
  }
  const std::string summary =
      summary_text(plans.size(), log, runs, max_datagram, encodings, results, load_before, out_dir);
  std::printf("%s", summary.c_str());
  dlc::cli::write_file_atomically(out_dir + "/transport_bench.csv", csv_rows.str());
  dlc::cli::write_file_atomically(out_dir + "/summary.txt", summary);
  return 0;
}
