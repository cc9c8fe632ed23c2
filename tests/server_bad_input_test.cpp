// Bad input over the wire, against a real server on loopback (extends the bad-request test of
// server_loopback_test.cpp): every target and terrain number that is not finite, targets out of
// range, unknown motion names, absurd deadlines, authentic datagrams whose bytes are no message,
// a request id that differs from the header's, and a huge request. Each is answered with the
// reason (or, for bytes that are no message, counted and not answered), and a good request right
// after is served. Also dlc_plan: non-finite numbers and absurd deadlines are refused with a clear
// message and a non-zero exit.
#include <boost/asio.hpp>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>
#include <thread>

#include "dlc_client/plan_client.hpp"
#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "dlc_server/plan_server.hpp"
#include "dlc_server/planner_solver.hpp"
#include "test_support.hpp"

namespace {

using Catch::Matchers::Contains;
using dlc::protocol::DropReason;
using dlc::protocol::MessageType;
using Clock = std::chrono::steady_clock;

dlc::protocol::Key bad_input_key() {
  dlc::protocol::Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(5 * i + 2);
  return k;
}

dlc::server::ServerConfig bad_input_config() {
  dlc::server::ServerConfig c;
  c.bind = "127.0.0.1";
  c.port = 0;
  c.solver_threads = 1;
  c.planner_threads = 2;
  return c;
}

struct BadInputServer {
  explicit BadInputServer(const dlc::server::ServerConfig& config = bad_input_config(),
                          const dlc::server::SolveFn& solve = {})
      : server(config, bad_input_key(),
               solve
                   ? solve
                   : dlc::server::make_planner_solver(dlc_test::context(), config.planner_threads),
               dlc::server::make_request_preparer(dlc_test::context())) {
    server.start();
  }
  dlc::server::PlanServer server;
};

dlc::client::PlanClient client_of(const BadInputServer& s) {
  dlc::client::ClientOptions o;
  o.host = "127.0.0.1";
  o.port = s.server.port();
  o.key = bad_input_key();
  o.timeout = std::chrono::milliseconds(8000);
  return dlc::client::PlanClient(o);
}

dlc::v1::PlanRequest good_request() {
  dlc::v1::PlanRequest r;
  r.set_motion("vertical_jump");
  r.mutable_target()->set_apex(0.6);
  r.set_seed(1);
  return r;
}

// Sends arbitrary message bytes in authentic datagrams (what a buggy client in another language
// could send) and reassembles what comes back, asking for missing chunks again (ChunkAck) after
// 50 ms without one, as the robot client does.
class RawClient {
 public:
  explicit RawClient(std::uint16_t port)
      : socket_(io_, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)),
        server_(boost::asio::ip::make_address("127.0.0.1"), port),
        sealer_(bad_input_key()),
        opener_(bad_input_key()) {
    socket_.non_blocking(true);
  }
  void send(MessageType type, std::uint64_t request_id, const std::string& bytes) {
    for (const auto& d : dlc::protocol::chunk_message(sealer_, type, request_id, bytes)) {
      boost::system::error_code ec;
      socket_.send_to(boost::asio::buffer(d), server_, 0, ec);
    }
  }
  // The bytes of the first complete message of that type and id within the timeout.
  std::optional<std::string> receive(MessageType type, std::uint64_t request_id,
                                     std::chrono::milliseconds timeout) {
    dlc::protocol::Reassembler reassembler;
    dlc::protocol::DropCounters drops;
    std::vector<std::uint8_t> buf(65536);
    const auto end = Clock::now() + timeout;
    auto last_chunk = Clock::now();
    std::optional<std::uint64_t> server_sender;
    while (Clock::now() < end) {
      udp::endpoint from;
      boost::system::error_code ec;
      const std::size_t n = socket_.receive_from(boost::asio::buffer(buf), from, 0, ec);
      if (ec) {
        if (server_sender && Clock::now() - last_chunk > std::chrono::milliseconds(50)) {
          dlc::v1::ChunkAck ack;
          ack.set_request_id(request_id);
          for (const auto i : reassembler.missing(0, *server_sender, type, request_id))
            ack.add_missing(i);
          send(MessageType::chunk_ack, request_id, ack.SerializeAsString());
          last_chunk = Clock::now();
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        continue;
      }
      const auto d = opener_.open(buf.data(), n, drops);
      if (!d || d->header.type != type || d->header.request_id != request_id) continue;
      server_sender = d->header.session;
      last_chunk = Clock::now();
      if (auto m = reassembler.add(*d, Clock::now(), drops)) return m->bytes;
    }
    return std::nullopt;
  }

 private:
  using udp = boost::asio::ip::udp;
  boost::asio::io_context io_;
  udp::socket socket_;
  udp::endpoint server_;
  dlc::protocol::Sealer sealer_;
  dlc::protocol::Opener opener_;
};

void expect_refused(dlc::client::PlanClient& client, const dlc::v1::PlanRequest& request,
                    const std::string& mention) {
  const auto ex = client.plan(request);
  INFO("request: " << request.ShortDebugString());
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_BAD_REQUEST);
  CHECK_THAT(ex.response.error(), Contains(mention));
  CHECK(ex.response.trajectory().samples_size() == 0);
}

void expect_served(dlc::client::PlanClient& client) {
  const auto ok = client.plan(good_request());
  REQUIRE(ok.complete);
  CHECK(ok.response.status() == dlc::v1::STATUS_OK);
  CHECK(ok.response.trajectory().samples_size() > 100);
}

}  // namespace

TEST_CASE("bad input: every target and terrain number that is NaN or infinite is refused by name",
          "[server][udp][bad_input]") {
  BadInputServer s;
  auto client = client_of(s);
  const double values[] = {std::nan(""), std::numeric_limits<double>::infinity(),
                           -std::numeric_limits<double>::infinity()};
  using Setter = void (*)(dlc::v1::PlanRequest&, double);
  const std::pair<const char*, Setter> fields[] = {
      {"target.x", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_x(v); }},
      {"target.y", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_y(v); }},
      {"target.z", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_z(v); }},
      {"target.roll", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_roll(v); }},
      {"target.pitch", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_pitch(v); }},
      {"target.yaw", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_yaw(v); }},
      {"target.apex", [](dlc::v1::PlanRequest& r, double v) { r.mutable_target()->set_apex(v); }},
      {"terrain.ground_start",
       [](dlc::v1::PlanRequest& r, double v) { r.mutable_terrain()->set_ground_start(v); }},
      {"terrain.ground_land",
       [](dlc::v1::PlanRequest& r, double v) { r.mutable_terrain()->set_ground_land(v); }},
      {"terrain.edge", [](dlc::v1::PlanRequest& r, double v) { r.mutable_terrain()->set_edge(v); }},
      {"terrain.heading",
       [](dlc::v1::PlanRequest& r, double v) { r.mutable_terrain()->set_heading(v); }},
      {"terrain.obstacles[0]",
       [](dlc::v1::PlanRequest& r, double v) {
         auto* o = r.mutable_terrain()->add_obstacles();
         o->set_u_min(-2);
         o->set_u_max(-1.9);
         o->set_z_min(0);
         o->set_z_max(v);
       }},
  };
  std::size_t refused = 0;
  for (const auto& [name, set] : fields)
    for (const double v : values) {
      dlc::v1::PlanRequest r = good_request();
      set(r, v);
      expect_refused(client, r, std::string(name) + " is not a finite number");
      ++refused;
    }
  CHECK(s.server.metrics().bad_requests == refused);
  CHECK(s.server.metrics().solves == 0);
  expect_served(client);
  CHECK(s.server.metrics().solves == 1);
}

TEST_CASE("bad input: targets out of their motion's range are refused naming field and range",
          "[server][udp][bad_input]") {
  BadInputServer s;
  auto client = client_of(s);
  struct Case {
    const char* motion;
    void (*set)(dlc::v1::Target*, double);
    double value;
    const char* mention;
  };
  const Case cases[] = {
      {"front_jump", [](dlc::v1::Target* t, double v) { t->set_x(v); }, 5, "x = 5 is outside"},
      {"front_jump", [](dlc::v1::Target* t, double v) { t->set_x(v); }, -1e300, "is outside"},
      {"front_jump", [](dlc::v1::Target* t, double v) { t->set_z(v); }, 0.01, "z = 0.01"},
      {"front_jump", [](dlc::v1::Target* t, double v) { t->set_z(v); }, 1e308, "z = "},
      {"vertical_jump", [](dlc::v1::Target* t, double v) { t->set_apex(v); }, 0.1, "apex"},
      {"vertical_jump", [](dlc::v1::Target* t, double v) { t->set_apex(v); }, 100, "apex"},
      {"rear_jump", [](dlc::v1::Target* t, double v) { t->set_x(v); }, 0.3, "x = 0.3"},
      {"yaw_spin", [](dlc::v1::Target* t, double v) { t->set_yaw(v); }, 100, "yaw"},
  };
  for (const Case& c : cases) {
    dlc::v1::PlanRequest r;
    r.set_motion(c.motion);
    c.set(r.mutable_target(), c.value);
    expect_refused(client, r, c.mention);
  }
  CHECK(s.server.metrics().solves == 0);
  expect_served(client);
}

TEST_CASE("bad input: unknown, empty and odd motion names are refused with the known ones listed",
          "[server][udp][bad_input]") {
  BadInputServer s;
  auto client = client_of(s);
  dlc::v1::PlanRequest r = good_request();
  r.set_motion("");
  expect_refused(client, r, "motion is empty");
  for (const std::string& name :
       {std::string("moonwalk"), std::string("FRONT_JUMP"), std::string("front_jump "),
        std::string("front\0jump", 10), std::string("saut\xc3\xa9"), std::string(3000, 'j')}) {
    r.set_motion(name);
    expect_refused(client, r, "unknown motion");
    expect_refused(client, r, "known: ");
  }
  CHECK(s.server.metrics().solves == 0);
  expect_served(client);
}

TEST_CASE("bad input: absurd deadlines are answered (0 = the default, huge or negative = the cap)",
          "[server][udp][bad_input]") {
  dlc::server::ServerConfig config = bad_input_config();
  config.default_deadline_ms = 2000;
  config.max_deadline_ms = 3000;
  std::mutex mutex;
  std::vector<double> budgets_ms;  // deadline - start of the solve, per solve
  std::size_t unprepared = 0;      // solves that got no request prepared on the I/O thread
  const auto planner =
      dlc::server::make_planner_solver(dlc_test::context(), config.planner_threads);
  auto recording = [&](const dlc::v1::PlanRequest& request,
                       const dlc::server::PreparedRequest* prepared, Clock::time_point deadline) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      budgets_ms.push_back(
          std::chrono::duration<double, std::milli>(deadline - Clock::now()).count());
      // The request was parsed and validated once, before it was queued.
      if (!prepared || prepared->motion != request.motion()) ++unprepared;
    }
    return planner(request, prepared, deadline);
  };
  BadInputServer s(config, recording);
  auto client = client_of(s);
  auto plan_with_deadline = [&](std::uint32_t deadline_ms) {
    dlc::v1::PlanRequest r = good_request();
    r.set_deadline_ms(deadline_ms);
    return client.plan(r);
  };
  // 0: the server's default.
  auto ex = plan_with_deadline(0);
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_OK);
  // The largest value: capped at the server's maximum.
  ex = plan_with_deadline(std::numeric_limits<std::uint32_t>::max());
  REQUIRE(ex.complete);
  CHECK(ex.response.status() == dlc::v1::STATUS_OK);
  // A negative deadline from a client that encodes the field as int32 -1 (10-byte varint): a
  // uint32 reader sees 4294967295, i.e. the cap again.
  RawClient raw(s.server.port());
  dlc::v1::PlanRequest negative = good_request();
  negative.set_request_id(4242);
  negative.set_seed(2);
  const std::string bytes = negative.SerializeAsString() +
                            std::string("\x30\xff\xff\xff\xff\xff\xff\xff\xff\xff\x01", 11);
  dlc::v1::PlanRequest reread;
  REQUIRE(reread.ParseFromString(bytes));
  CHECK(reread.deadline_ms() == std::numeric_limits<std::uint32_t>::max());
  raw.send(MessageType::plan_request, 4242, bytes);
  const auto answer = raw.receive(MessageType::plan_response, 4242, std::chrono::seconds(8));
  REQUIRE(answer);
  dlc::v1::PlanResponse response;
  REQUIRE(response.ParseFromString(*answer));
  CHECK(response.status() == dlc::v1::STATUS_OK);
  // 1 ms: no time to plan; answered, never refused, and when no feasible plan was found in time
  // the answer says why.
  ex = plan_with_deadline(1);
  REQUIRE(ex.complete);
  if (ex.response.status() != dlc::v1::STATUS_OK) {
    CHECK(ex.response.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED);
    CHECK_THAT(ex.response.error(), Contains("deadline"));
  }
  {
    std::lock_guard<std::mutex> lock(mutex);
    REQUIRE(budgets_ms.size() >= 3);
    CHECK(budgets_ms[0] <= 2000);
    CHECK(budgets_ms[0] > 1000);  // the default, less the time in the queue
    CHECK(budgets_ms[1] <= 3000);
    CHECK(budgets_ms[1] > 2000);  // the cap, not the default nor 49 days
    CHECK(budgets_ms[2] <= 3000);
    CHECK(budgets_ms[2] > 2000);
    CHECK(unprepared == 0);
  }
  CHECK(s.server.metrics().bad_requests == 0);
  expect_served(client);
}

TEST_CASE("bad input: authentic datagrams whose bytes are no message are counted, not answered",
          "[server][udp][bad_input]") {
  BadInputServer s;
  RawClient raw(s.server.port());
  const std::string whole = [] {
    dlc::v1::PlanRequest r = good_request();
    r.set_request_id(99);
    return r.SerializeAsString();
  }();
  const std::pair<MessageType, std::string> garbage[] = {
      {MessageType::plan_request, std::string("\xff\xff\xff\xff", 4)},    // invalid wire type
      {MessageType::plan_request, whole.substr(0, whole.size() - 3)},     // cut inside a field
      {MessageType::plan_request, std::string("\x12\x7f", 2) + "short"},  // length past the end
      {MessageType::chunk_ack, std::string("\x12\x05\x01", 3)},
      {MessageType::status_request, std::string("\x08", 1)},
  };
  for (const auto& [type, bytes] : garbage) raw.send(type, 99, bytes);
  CHECK_FALSE(raw.receive(MessageType::plan_response, 99, std::chrono::milliseconds(300)));
  const auto drops = s.server.metrics().drops.get(DropReason::malformed_message);
  CHECK(drops == std::size(garbage));
  CHECK(s.server.metrics().requests == 0);
  // A request whose body names another request id than its header.
  dlc::v1::PlanRequest other = good_request();
  other.set_request_id(1234);
  raw.send(MessageType::plan_request, 5678, other.SerializeAsString());
  const auto answer = raw.receive(MessageType::plan_response, 5678, std::chrono::seconds(5));
  REQUIRE(answer);
  dlc::v1::PlanResponse response;
  REQUIRE(response.ParseFromString(*answer));
  CHECK(response.status() == dlc::v1::STATUS_BAD_REQUEST);
  CHECK_THAT(response.error(), Contains("differs from the datagram header's"));
  auto client = client_of(s);
  expect_served(client);
}

TEST_CASE("bad input: a huge request (10 000 obstacles, hundreds of chunks) is refused unsolved",
          "[server][udp][bad_input][network]") {
  BadInputServer s;
  auto client = client_of(s);
  dlc::v1::PlanRequest r = good_request();
  for (int i = 0; i < 10000; ++i) {
    auto* o = r.mutable_terrain()->add_obstacles();
    o->set_u_min(-10 - i);
    o->set_u_max(-9.5 - i);
    o->set_z_min(0);
    o->set_z_max(1);
  }
  REQUIRE(r.ByteSizeLong() > 200 * 1332);  // more than 200 chunks, above the 64 KiB bound
  {
    dlc::client::ClientOptions o;
    o.port = s.server.port();
    o.key = bad_input_key();
    o.timeout = std::chrono::milliseconds(600);
    dlc::client::PlanClient quick(o);
    const auto ex = quick.plan(r);
    CHECK_FALSE(ex.complete);  // its first chunk names more chunks than a request may have
  }
  CHECK(s.server.metrics().drops.get(dlc::protocol::DropReason::request_too_large) > 0);
  CHECK(s.server.metrics().requests == 0);
  // Within the byte bound, more than 64 obstacles: refused before planning, naming the bound.
  r.mutable_terrain()->mutable_obstacles()->DeleteSubrange(65, 10000 - 65);
  REQUIRE(r.ByteSizeLong() < (64u << 10));
  expect_refused(client, r, "at most 64 are planned around");
  CHECK(s.server.metrics().solves == 0);
  r.mutable_terrain()->mutable_obstacles()->DeleteSubrange(64, 1);
  const auto ok = client.plan(r);
  REQUIRE(ok.complete);
  CHECK(ok.response.status() != dlc::v1::STATUS_BAD_REQUEST);
  expect_served(client);
}

TEST_CASE("bad input: dlc_plan refuses non-finite numbers and absurd deadlines, exit 2",
          "[cli][bad_input]") {
  dlc_test::TempDir dir("bad_input_cli");
  const std::pair<std::string, std::string> cases[] = {
      {"--motion front_jump --z nan", "finite"},
      {"--motion front_jump --pitch inf", "finite"},
      {"--motion vertical_jump --apex -inf", "finite"},
      {"--motion front_jump --heading nan", "finite"},
      {"--motion front_jump --deadline-ms 0", "--deadline-ms: expected a number in (0, 3600000]"},
      {"--motion front_jump --deadline-ms -5", "--deadline-ms: expected a number in (0, 3600000]"},
      {"--motion front_jump --deadline-ms nan", "--deadline-ms: expected a number in (0, 3600000]"},
      {"--motion front_jump --deadline-ms 1e12",
       "--deadline-ms: expected a number in (0, 3600000]"},
  };
  const std::string out = dir.file("plan.json");
  for (const auto& [args, mention] : cases) {
    const auto r = dlc_test::run_tool(dir, "dlc_plan", args + " --out " + out);
    INFO("dlc_plan " << args << "\nstderr: " << r.err);
    CHECK(r.exit_code == 2);
    CHECK_THAT(r.err, Contains(mention));
    CHECK_FALSE(std::filesystem::exists(out));
  }
}
