// Protocol dlc.v2 against robots that hold a key (or held one, or captured a robot's traffic), over
// real datagrams on loopback: a forged answer sealed with a second robot's key, a request replayed
// after a server restart or after the freshness window, ChunkAcks and retries from another port,
// a ChunkAck naming one chunk 1 300 times, requests with too many obstacles or bytes, a flood of
// partial messages from one key while a second key plans, a dlc.v1 client, and a tiny status
// request. Each is refused and counted (globally and for the robot), and the other robot is still
// served.
#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <thread>

#include "dlc/optim/differential_evolution.hpp"
#include "dlc/optim/lhs.hpp"
#include "dlc/optim/population.hpp"
#include "dlc/optim/random.hpp"
#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/legacy_v1.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "loopback_support.hpp"

namespace {

using dlc::protocol::Bytes;
using dlc::protocol::DropReason;
using dlc::protocol::MessageType;
using udp = boost::asio::ip::udp;
using namespace std::chrono_literals;

dlc::protocol::Key key_b() {
  dlc::protocol::Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(5 * i + 77);
  return k;
}

dlc::protocol::KeyRing two_robots() {
  dlc::protocol::KeyRing ring;
  ring.add(dlc::protocol::RobotKey(dlc_test::key_a(), "alpha"));
  ring.add(dlc::protocol::RobotKey(key_b(), "beta"));
  return ring;
}

struct TwoRobotServer {
  explicit TwoRobotServer(const dlc::server::ServerConfig& config = dlc_test::loopback_config(),
                          const dlc::server::SolveFn& solve = {})
      : server(config, two_robots(),
               solve
                   ? solve
                   : dlc::server::make_planner_solver(dlc_test::context(), config.planner_threads),
               dlc::server::make_request_preparer(dlc_test::context())) {
    server.start();
  }
  const dlc::server::RobotMetrics& robot(std::size_t k) const {
    return *server.metrics().robots.at(k);
  }
  dlc::server::PlanServer server;
};

// A UDP socket of its own port: sends datagrams to a server and keeps what comes back.
class Peer {
 public:
  explicit Peer(std::uint16_t server_port)
      : socket_(io_, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)),
        server_(boost::asio::ip::make_address("127.0.0.1"), server_port) {
    socket_.non_blocking(true);
    // Room for bursts of whole plans: what the kernel drops here the test would miss.
    socket_.set_option(boost::asio::socket_base::receive_buffer_size(4 << 20));
  }
  void send(const Bytes& d) {
    boost::system::error_code ec;
    socket_.send_to(boost::asio::buffer(d), server_, 0, ec);
  }
  void send(const std::vector<Bytes>& ds) {
    for (const auto& d : ds) send(d);
  }
  // Everything that arrives within the time.
  std::vector<Bytes> collect(std::chrono::milliseconds time) {
    std::vector<Bytes> got;
    const auto end = std::chrono::steady_clock::now() + time;
    std::vector<std::uint8_t> buf(65536);
    while (std::chrono::steady_clock::now() < end) {
      udp::endpoint from;
      boost::system::error_code ec;
      const std::size_t n = socket_.receive_from(boost::asio::buffer(buf), from, 0, ec);
      if (ec) {
        std::this_thread::sleep_for(1ms);
        continue;
      }
      got.emplace_back(buf.begin(), buf.begin() + static_cast<std::ptrdiff_t>(n));
    }
    return got;
  }

 private:
  boost::asio::io_context io_;
  udp::socket socket_;
  udp::endpoint server_;
};

std::size_t total_bytes(const std::vector<Bytes>& ds) {
  std::size_t n = 0;
  for (const auto& d : ds) n += d.size();
  return n;
}

// A plan request of the given id sealed as one robot's client would send it.
std::vector<Bytes> request_datagrams(dlc::protocol::Sealer& sealer, dlc::v1::PlanRequest r,
                                     std::uint64_t id) {
  r.set_request_id(id);
  return dlc::protocol::chunk_message(sealer, MessageType::plan_request, id, r.SerializeAsString());
}

void expect_served(std::uint16_t port, const dlc::protocol::Key& key) {
  dlc::client::PlanClient client(dlc_test::client_options(port, key));
  const auto ex = client.plan(dlc_test::vertical_jump_request());
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_OK);
}

}  // namespace

TEST_CASE("dlc.v2: an answer forged with a second robot's key is refused by the robot",
          "[network][security]") {
  TwoRobotServer s;
  // A relay holding beta's key answers alpha's request itself: it reads the request id from the
  // header (in the clear) and seals a response under beta's key, once with beta's key id and once
  // with alpha's written into the header.
  boost::asio::io_context io;
  udp::socket relay(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  relay.non_blocking(true);
  std::atomic<bool> stop{false};
  std::atomic<int> forged{0};
  std::thread relay_thread([&] {
    dlc::protocol::Sealer beta(key_b());
    std::vector<std::uint8_t> buf(65536);
    while (!stop) {
      udp::endpoint from;
      boost::system::error_code ec;
      const std::size_t n = relay.receive_from(boost::asio::buffer(buf), from, 0, ec);
      if (ec || n < dlc::protocol::kHeaderSize) {
        std::this_thread::sleep_for(1ms);
        continue;
      }
      const auto h = dlc::protocol::decode_header(buf.data());
      if (h.type != MessageType::plan_request) continue;
      dlc::v1::PlanResponse fake;
      fake.set_request_id(h.request_id);
      fake.set_schema_version(1);
      fake.set_status(dlc::v1::STATUS_OK);
      fake.set_motion("renamed_entry");
      for (int variant = 0; variant < 2; ++variant) {
        Bytes d =
            beta.seal(MessageType::plan_response, h.request_id, 0, 1, fake.SerializeAsString());
        if (variant == 1) {
          auto fh = dlc::protocol::decode_header(d.data());
          fh.key_id = dlc::protocol::key_id(dlc_test::key_a());
          dlc::protocol::encode_header(fh, d.data());
        }
        relay.send_to(boost::asio::buffer(d), from, 0, ec);
        ++forged;
      }
    }
  });
  auto o = dlc_test::client_options(relay.local_endpoint().port(), dlc_test::key_a());
  o.timeout = 900ms;
  dlc::client::PlanClient alpha(o);
  const auto ex = alpha.plan(dlc_test::vertical_jump_request());
  stop = true;
  relay_thread.join();
  CHECK(forged >= 2);
  CHECK_FALSE(ex.complete);
  CHECK(alpha.drops().get(DropReason::unknown_key) >= 1);  // beta's key id is not alpha's
  CHECK(alpha.drops().get(DropReason::bad_tag) >= 1);      // alpha's key id, beta's key
  // Towards the server, beta claiming alpha's key id is refused too.
  Peer beta_peer(s.server.port());
  dlc::protocol::Sealer beta_sealer(key_b());
  auto d = request_datagrams(beta_sealer, dlc_test::vertical_jump_request(), 0xbe7a);
  auto fh = dlc::protocol::decode_header(d[0].data());
  fh.key_id = dlc::protocol::key_id(dlc_test::key_a());
  dlc::protocol::encode_header(fh, d[0].data());
  beta_peer.send(d);
  CHECK(beta_peer.collect(300ms).empty());
  CHECK(s.server.metrics().drops.get(DropReason::bad_tag) == 1);
  CHECK(s.server.metrics().requests == 0);
  // Both robots are served by the real server.
  expect_served(s.server.port(), dlc_test::key_a());
  expect_served(s.server.port(), key_b());
  CHECK(s.robot(0).solves == 1);
  CHECK(s.robot(1).solves == 1);
}

TEST_CASE("dlc.v2: a captured request replayed after a restart or the window gets no bytes",
          "[network][security]") {
  auto config = dlc_test::loopback_config();
  config.freshness_window = std::chrono::seconds(1);
  std::vector<Bytes> captured;
  std::uint16_t port = 0;
  {
    TwoRobotServer first(config);
    port = first.server.port();
    dlc::protocol::Sealer alpha(dlc_test::key_a());
    captured = request_datagrams(alpha, dlc_test::vertical_jump_request(), 0xcab);
    Peer victim(port);
    victim.send(captured);
    CHECK_FALSE(victim.collect(300ms).empty());  // answered once
    // At once again: a replay within the window.
    Peer attacker(port);
    attacker.send(captured);
    CHECK(attacker.collect(200ms).empty());
    CHECK(first.robot(0).refused.get(DropReason::replay) == captured.size());
    // After the window, without a restart: stale.
    std::this_thread::sleep_for(1200ms);
    attacker.send(captured);
    CHECK(attacker.collect(200ms).empty());
    CHECK(first.robot(0).refused.get(DropReason::stale) == captured.size());
    CHECK(first.server.metrics().solves == 1);
  }
  // A new server on the same port: its replay windows are empty, but the captured timestamp is
  // older than its start.
  config.port = port;
  config.freshness_window = std::chrono::seconds(10);
  TwoRobotServer second(config);
  Peer attacker(port);
  attacker.send(captured);
  CHECK(attacker.collect(300ms).empty());
  CHECK(second.robot(0).refused.get(DropReason::stale) == captured.size());
  CHECK(second.server.metrics().requests == 0);
  CHECK(second.server.metrics().datagrams_sent == 0);
  expect_served(port, dlc_test::key_a());
}

TEST_CASE("dlc.v2: acks and retries from another port get nothing, missing is de-duplicated",
          "[network][security]") {
  TwoRobotServer s;
  dlc::protocol::Sealer alpha(dlc_test::key_a());
  Peer robot(s.server.port());
  const std::uint64_t id = 0xac1d;
  dlc::v1::PlanRequest request = dlc_test::vertical_jump_request();
  request.set_trajectory_encoding(dlc::v1::TRAJECTORY_ENCODING_SAMPLES);  // many chunks
  robot.send(request_datagrams(alpha, request, id));
  const auto answer = robot.collect(1500ms);
  REQUIRE(answer.size() > 10);
  const std::size_t chunks = dlc::protocol::decode_header(answer[0].data()).chunk_count;
  // The response's datagram bytes as the server counted them (the socket here may have lost some).
  const std::size_t response_bytes = s.robot(0).bytes_sent;
  CHECK(total_bytes(answer) <= response_bytes);

  // The same key from another port: a ChunkAck naming chunk 0 1 300 times, and a retry.
  dlc::v1::ChunkAck flood;
  flood.set_request_id(id);
  for (int i = 0; i < 1300; ++i) flood.add_missing(0);
  Peer other(s.server.port());
  other.send(
      dlc::protocol::chunk_message(alpha, MessageType::chunk_ack, id, flood.SerializeAsString()));
  other.send(request_datagrams(alpha, request, id));
  CHECK(other.collect(300ms).empty());
  CHECK(s.robot(0).refused.get(DropReason::foreign_sender) == 2);

  // From the robot's own port the 1 300 indices are one chunk, sent once.
  robot.send(
      dlc::protocol::chunk_message(alpha, MessageType::chunk_ack, id, flood.SerializeAsString()));
  const auto resent = robot.collect(300ms);
  CHECK(resent.size() == 1);
  // However often it asks, the server sends at most kSendBudgetFactor times the response.
  dlc::v1::ChunkAck all;
  all.set_request_id(id);
  for (std::size_t i = 0; i < chunks; ++i) all.add_missing(static_cast<std::uint32_t>(i));
  std::size_t more = 0;
  for (int k = 0; k < 20; ++k) {
    robot.send(
        dlc::protocol::chunk_message(alpha, MessageType::chunk_ack, id, all.SerializeAsString()));
    robot.send(request_datagrams(alpha, request, id));  // retries answered from the cache
    more += total_bytes(robot.collect(40ms));
  }
  more += total_bytes(robot.collect(200ms));
  CHECK(s.robot(0).bytes_sent <= dlc::server::kSendBudgetFactor * response_bytes);
  CHECK(total_bytes(answer) + total_bytes(resent) + more <= s.robot(0).bytes_sent);
  CHECK(more > 2 * response_bytes);  // the budget allowed real re-sends first
  CHECK(s.robot(0).refused.get(DropReason::send_budget) > 0);
  CHECK(s.server.metrics().solves == 1);
  expect_served(s.server.port(), key_b());
}

TEST_CASE("dlc.v2: too many obstacles or bytes are refused unsolved, the other robot planned",
          "[network][security]") {
  TwoRobotServer s;
  dlc::protocol::Sealer alpha(dlc_test::key_a());
  Peer robot(s.server.port());
  dlc::v1::PlanRequest huge = dlc_test::vertical_jump_request();
  for (int i = 0; i < 50000; ++i) {
    auto* o = huge.mutable_terrain()->add_obstacles();
    o->set_u_min(-10 - i);
    o->set_u_max(-9.5 - i);
    o->set_z_max(1);
  }
  robot.send(request_datagrams(alpha, huge, 0x0b5));
  CHECK(robot.collect(300ms).empty());
  CHECK(s.robot(0).refused.get(DropReason::request_too_large) > 0);
  CHECK(s.server.metrics().requests == 0);
  dlc::v1::PlanRequest many = dlc_test::vertical_jump_request();
  for (int i = 0; i < 65; ++i)
    *many.mutable_terrain()->add_obstacles() = huge.terrain().obstacles(i);
  dlc::client::PlanClient client(dlc_test::client_options(s.server.port(), dlc_test::key_a()));
  const auto ex = client.plan(many);
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
  CHECK_THAT(ex.response.error(), Catch::Matchers::Contains("at most 64"));
  CHECK(s.server.metrics().solves == 0);
  CHECK(s.robot(0).bad_requests == 1);
  expect_served(s.server.port(), key_b());
}

TEST_CASE("dlc.v2: one key flooding partial messages does not starve a second key",
          "[network][security]") {
  TwoRobotServer s;
  dlc::protocol::Sealer alpha(dlc_test::key_a());
  Peer flooder(s.server.port());
  // First chunks of 2-chunk requests, never completed: 64 of them, each another request id.
  const std::string half(1000, 'x');
  for (std::uint64_t id = 1; id <= 64; ++id)
    flooder.send(alpha.seal(MessageType::plan_request, 0xf100 + id, 0, 2, half));
  // Beta's multi-chunk request (obstacles far behind the robot make it 3 chunks).
  dlc::v1::PlanRequest r = dlc_test::vertical_jump_request();
  for (int i = 0; i < 64; ++i) {
    auto* o = r.mutable_terrain()->add_obstacles();
    o->set_u_min(-100.123456789 - i);
    o->set_u_max(-99.123456789 - i);
    o->set_z_min(0.000123456789);
    o->set_z_max(0.5123456789);
  }
  REQUIRE(r.ByteSizeLong() > 1332);
  for (int i = 0; i < 30; ++i)  // keep the flood up while beta plans
    flooder.send(alpha.seal(MessageType::plan_request, 0xf200 + i, 0, 2, half));
  dlc::client::PlanClient beta(dlc_test::client_options(s.server.port(), key_b()));
  const auto ex = beta.plan(r);
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_OK);
  CHECK(s.robot(0).refused.get(DropReason::key_memory_bound) ==
        64 + 30 - dlc_test::loopback_config().max_partial_messages_per_key);
  CHECK(s.robot(1).refused.get(DropReason::key_memory_bound) == 0);
  CHECK(s.server.metrics().drops.get(DropReason::memory_bound) == 0);
  CHECK(s.robot(1).solves == 1);
}

TEST_CASE("dlc.v2: a robot has at most 2 requests queued or solving, the other robot queues",
          "[network][security]") {
  auto slow = [](const dlc::v1::PlanRequest&, const dlc::server::PreparedRequest*,
                 std::chrono::steady_clock::time_point) {
    std::this_thread::sleep_for(400ms);
    dlc::v1::PlanResponse r;
    r.set_status(dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
    r.set_error("test solver");
    return r;
  };
  TwoRobotServer s(dlc_test::loopback_config(), slow);
  dlc::protocol::Sealer alpha(dlc_test::key_a());
  Peer robot(s.server.port());
  for (std::uint64_t id = 1; id <= 3; ++id)
    robot.send(request_datagrams(alpha, dlc_test::vertical_jump_request(), 0x500 + id));
  const auto got = robot.collect(150ms);
  REQUIRE(got.size() == 1);  // the third, at once; the first two are queued or solving
  dlc::protocol::Opener opener(dlc_test::key_a());
  dlc::protocol::DropCounters drops;
  const auto d = opener.open(got[0].data(), got[0].size(), drops);
  REQUIRE(d);
  CHECK(d->header.request_id == 0x503);
  dlc::v1::PlanResponse busy;
  REQUIRE(busy.ParseFromString(d->payload));
  CHECK(busy.status() == dlc::v1::STATUS_BUSY);
  CHECK_THAT(busy.error(), Catch::Matchers::Contains("robot 'alpha'"));
  // Beta is not refused: it waits behind alpha's two and is planned.
  dlc::client::PlanClient beta(dlc_test::client_options(s.server.port(), key_b()));
  const auto ex = beta.plan(dlc_test::vertical_jump_request());
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
  CHECK(ex.busy_answers == 0);
  CHECK(s.robot(0).busy == 1);
  CHECK(s.robot(1).busy == 0);
  CHECK(s.robot(0).solves == 2);
}

TEST_CASE("dlc.v2: a dlc.v1 client gets one error datagram naming the version",
          "[network][security]") {
  TwoRobotServer s;
  dlc::v1::PlanRequest r = dlc_test::vertical_jump_request();
  r.set_request_id(0x1e9);
  Peer old_client(s.server.port());
  old_client.send(dlc::protocol::seal_legacy_v1(dlc_test::key_a(), MessageType::plan_request, 77, 1,
                                                0x1e9, r.SerializeAsString()));
  const auto got = old_client.collect(300ms);
  REQUIRE(got.size() == 1);
  const Bytes& d = got[0];
  REQUIRE(dlc::protocol::is_legacy_v1(d.data(), d.size()));
  const std::size_t body = d.size() - dlc::protocol::kLegacyTagSize;
  CHECK(dlc::protocol::verify_tag(dlc_test::key_a(), d.data(), body, d.data() + body));
  dlc::v1::PlanResponse answer;
  REQUIRE(answer.ParseFromArray(d.data() + dlc::protocol::kLegacyHeaderSize,
                                static_cast<int>(body - dlc::protocol::kLegacyHeaderSize)));
  CHECK(answer.status() == dlc::v1::STATUS_BAD_REQUEST);
  CHECK_THAT(answer.error(), Catch::Matchers::Contains("dlc.v1 is no longer served"));
  CHECK_THAT(answer.error(), Catch::Matchers::Contains("dlc.v2"));
  // Its retries get nothing more, and a v1 datagram under a key the server lacks nothing at all.
  old_client.send(dlc::protocol::seal_legacy_v1(dlc_test::key_a(), MessageType::plan_request, 77, 2,
                                                0x1e9, r.SerializeAsString()));
  dlc::protocol::Key stranger = key_b();
  stranger[3] ^= 0x40;
  Peer unknown(s.server.port());
  unknown.send(dlc::protocol::seal_legacy_v1(stranger, MessageType::plan_request, 78, 1, 0x1ea,
                                             r.SerializeAsString()));
  CHECK(old_client.collect(300ms).empty());
  CHECK(unknown.collect(100ms).empty());
  CHECK(s.robot(0).refused.get(DropReason::old_version) == 2);
  CHECK(s.server.metrics().drops.get(DropReason::bad_version) == 1);
  CHECK(s.server.metrics().requests == 0);
}

TEST_CASE("dlc.v2: a status answer is at most 4 times the request's bytes", "[network][security]") {
  TwoRobotServer s;
  dlc::protocol::Sealer alpha(dlc_test::key_a());
  Peer robot(s.server.port());
  dlc::v1::StatusRequest tiny;
  tiny.set_request_id(0x57a);
  const auto request = dlc::protocol::chunk_message(alpha, MessageType::status_request, 0x57a,
                                                    tiny.SerializeAsString());
  robot.send(request);
  const auto got = robot.collect(300ms);
  REQUIRE(got.size() == 1);
  CHECK(total_bytes(got) <= dlc::server::kStatusAnswerFactor * total_bytes(request));
  dlc::protocol::Opener opener(dlc_test::key_a());
  dlc::protocol::DropCounters drops;
  const auto d = opener.open(got[0].data(), got[0].size(), drops);
  REQUIRE(d);
  dlc::v1::StatusResponse short_answer;
  REQUIRE(short_answer.ParseFromString(d->payload));
  CHECK(short_answer.status_request_bytes_needed() > total_bytes(request));
  CHECK(short_answer.robots_size() == 0);
  // The client pads its request as asked and gets the whole status, with both robots' counters.
  dlc::client::PlanClient client(dlc_test::client_options(s.server.port(), key_b()));
  const auto st = client.status();
  REQUIRE(st.complete);
  CHECK(st.response.robots_size() == 2);
  CHECK(st.response.robots().at("alpha").datagrams_received() == 1);
}

// A problem whose every evaluation takes 4 ms (as a request with many obstacles would).
class SlowSphere : public dlc::optim::Problem {
 public:
  std::size_t dimension() const override { return 3; }
  dlc::optim::Bounds bounds() const override { return {{-1, -1, -1}, {1, 1, 1}}; }
  double fitness(const dlc::optim::Vector& x) const override {
    std::this_thread::sleep_for(4ms);
    return 10 + x[0] * x[0] + x[1] * x[1] + x[2] * x[2];
  }
};

TEST_CASE("differential evolution: the deadline stops a generation between evaluations",
          "[optim][deadline]") {
  const SlowSphere problem;
  dlc::optim::Rng rng(1);
  dlc::optim::Population pop;
  pop.members = dlc::optim::latin_hypercube(problem.bounds(), 40, rng);
  dlc::optim::evaluate(problem, pop, nullptr);  // the initial 40 evaluations: 160 ms, unbounded
  dlc::optim::DeParameters params;
  params.stop_fitness = 0;  // never reached: only the deadline stops it
  const auto start = std::chrono::steady_clock::now();
  params.deadline = start + 30ms;  // a generation takes 160 ms
  const auto result = dlc::optim::DifferentialEvolution(params).evolve(problem, pop, rng, nullptr);
  const double took =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  CHECK(result.stop_reason == dlc::optim::DeResult::StopReason::deadline);
  CHECK(took < 100);  // one evaluation past the deadline and scheduling slack; a generation: 160
  CHECK(result.generations == 0);
  // Some evaluations ran before the deadline (about 7 of 4 ms; fewer when the machine is loaded
  // and the sleeps overrun), and the generation did not finish.
  CHECK(result.evaluations >= 1);
  CHECK(result.evaluations < 40);
  CHECK(result.best_fitness <= *std::min_element(pop.fitness.begin(), pop.fitness.end()));
  CHECK(result.best.size() == 3);
}
