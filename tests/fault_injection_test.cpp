// The fault proxy (seeded decisions, counters) and a short fault-injection campaign: plans
// requested through 20 % loss and corruption in both directions arrive complete and equal to the
// plan fetched without faults, and no damaged plan is ever accepted.
#include <boost/asio.hpp>
#include <catch2/catch.hpp>
#include <set>
#include <thread>

#include "dlc_fault/fault_campaign.hpp"
#include "dlc_fault/fault_decider.hpp"
#include "dlc_fault/fault_proxy.hpp"
#include "dlc_fault/plan_identity.hpp"
#include "loopback_support.hpp"
#include "test_support.hpp"

namespace {

using dlc::fault::FaultDecider;
using dlc::fault::FaultSettings;
using udp = boost::asio::ip::udp;

FaultSettings all_faults(double p) {
  FaultSettings s;
  s.loss = s.duplicate = s.reorder = s.corrupt = p;
  return s;
}

// A plain UDP echo server on loopback, for proxy tests that need no protocol.
class EchoServer {
 public:
  EchoServer() : socket_(io_, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0)) {
    receive();
    thread_ = std::thread([this] { io_.run(); });
  }
  ~EchoServer() {
    io_.stop();
    thread_.join();
  }
  std::uint16_t port() const { return socket_.local_endpoint().port(); }

 private:
  void receive() {
    socket_.async_receive_from(boost::asio::buffer(buf_), from_,
                               [this](const boost::system::error_code& ec, std::size_t n) {
                                 if (ec) return;
                                 boost::system::error_code e;
                                 socket_.send_to(boost::asio::buffer(buf_.data(), n), from_, 0, e);
                                 receive();
                               });
  }
  boost::asio::io_context io_;
  udp::socket socket_;
  std::array<std::uint8_t, 65536> buf_{};
  udp::endpoint from_;
  std::thread thread_;
};

}  // namespace

TEST_CASE("fault decider: a seed gives the same decisions, at the configured rates", "[fault]") {
  const FaultSettings s = all_faults(0.2);
  FaultDecider a(s, 42), b(s, 42), c(s, 43);
  std::size_t drops = 0, corrupts = 0, dups = 0, reorders = 0, differ = 0;
  const std::size_t n = 20000;
  for (std::size_t i = 0; i < n; ++i) {
    const auto da = a.next(100), db = b.next(100), dc = c.next(100);
    REQUIRE(da.drop == db.drop);
    REQUIRE(da.corrupt == db.corrupt);
    REQUIRE(da.corrupt_bit == db.corrupt_bit);
    REQUIRE(da.duplicate == db.duplicate);
    REQUIRE(da.delay_ms == db.delay_ms);
    if (da.drop != dc.drop) ++differ;
    drops += da.drop;
    if (!da.drop) {
      corrupts += da.corrupt;
      dups += da.duplicate;
      reorders += da.reorder;
      CHECK(da.corrupt_bit < 800);
      if (da.reorder) CHECK(da.delay_ms == s.reorder_ms);
    }
  }
  const double kept = static_cast<double>(n - drops);
  CHECK(static_cast<double>(drops) / n == Approx(0.2).margin(0.015));
  CHECK(corrupts / kept == Approx(0.2).margin(0.015));
  CHECK(dups / kept == Approx(0.2).margin(0.015));
  CHECK(reorders / kept == Approx(0.2).margin(0.015));
  CHECK(differ > n / 10);  // another seed, another stream
  CHECK(dlc::fault::validate(all_faults(1.5)) == "loss = 1.5 is not a probability in [0, 1]");
  CHECK(dlc::fault::describe(all_faults(0.1)) == "loss 10% dup 10% reorder 10% corrupt 10%");
}

TEST_CASE("fault proxy: forwards both ways and counts what it did", "[fault]") {
  EchoServer echo;
  dlc::fault::ProxyOptions po;
  po.server_port = echo.port();
  po.to_server.duplicate = 1;  // every datagram twice to the server, so four echoes come back
  po.to_client.corrupt = 1;    // and every echo has one bit flipped
  dlc::fault::FaultProxy proxy(po);
  proxy.start();
  boost::asio::io_context io;
  udp::socket sock(io, udp::endpoint(boost::asio::ip::make_address("127.0.0.1"), 0));
  const udp::endpoint to(boost::asio::ip::make_address("127.0.0.1"), proxy.port());
  const std::vector<std::uint8_t> sent(64, 0x5A);
  sock.send_to(boost::asio::buffer(sent), to);
  sock.send_to(boost::asio::buffer(sent), to);
  std::vector<std::uint8_t> got(128);
  int flipped_bits_total = 0;
  for (int i = 0; i < 4; ++i) {
    udp::endpoint from;
    const std::size_t n = sock.receive_from(boost::asio::buffer(got), from);
    REQUIRE(n == sent.size());
    for (std::size_t k = 0; k < n; ++k)
      flipped_bits_total += __builtin_popcount(static_cast<unsigned>(got[k] ^ sent[k]));
  }
  CHECK(flipped_bits_total == 4);  // exactly one bit per echoed datagram
  // The proxy counts a datagram after handing it to the socket, so the last count may land just
  // after the datagram arrived here.
  auto c = proxy.counts();
  for (int i = 0; i < 200 && c.to_client.forwarded < 4; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    c = proxy.counts();
  }
  CHECK(c.to_server.received == 2);
  CHECK(c.to_server.duplicated == 2);
  CHECK(c.to_server.forwarded == 4);
  CHECK(c.to_client.received == 4);
  CHECK(c.to_client.corrupted == 4);
  CHECK(c.to_client.forwarded == 4);
  CHECK(c.clients == 1);
}

TEST_CASE("fault proxy: refuses settings that are not probabilities", "[fault]") {
  dlc::fault::ProxyOptions po;
  po.server_port = 9;
  po.to_client.loss = -0.1;
  CHECK_THROWS_WITH(dlc::fault::FaultProxy(po),
                    Catch::Contains("loss = -0.1 is not a probability"));
  dlc_test::TempDir dir("fault_proxy_cli");
  const auto run =
      dlc_test::run_tool(dir, "dlc_fault_proxy", "--listen 0 --server 127.0.0.1:9 --corrupt 2");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("--corrupt: expected a number in [0, 1], got '2'"));
}

TEST_CASE("plan identity: equal plans, timings aside, any changed sample differs", "[fault]") {
  dlc::v1::PlanResponse a;
  a.set_request_id(1);
  a.set_status(dlc::v1::STATUS_OK);
  a.mutable_summary()->set_solve_ms(3);
  auto* s = a.mutable_trajectory()->add_samples();
  s->add_q(0.25f);
  dlc::v1::PlanResponse b = a;
  b.set_request_id(2);
  b.mutable_summary()->set_solve_ms(4);
  b.mutable_summary()->set_server_ms(9);
  CHECK(dlc::fault::plan_identity(a) == dlc::fault::plan_identity(b));
  b.mutable_trajectory()->mutable_samples(0)->set_q(0, 0.2500001f);
  CHECK(dlc::fault::plan_identity(a) != dlc::fault::plan_identity(b));
}

TEST_CASE("fault campaign (short): 20 % loss and corruption, no damaged plan accepted",
          "[fault][udp]") {
  dlc_test::LoopbackServer s;
  dlc::fault::CampaignOptions options;
  options.client = dlc_test::client_options(s.server.port(), dlc_test::key_a());
  options.client.timeout = std::chrono::milliseconds(7000);  // dlc_client's default budget
  options.requests_per_mix = 6;
  options.concurrency = 2;
  const std::vector<dlc::v1::PlanRequest> set = {dlc_test::vertical_jump_request()};
  const auto references = dlc::fault::fetch_references(options.client, set);
  REQUIRE(references.size() == 1);
  REQUIRE(references[0].trajectory().samples_size() > 100);

  dlc::fault::FaultMix mix{"loss 20% + corrupt 10%", {}};
  mix.faults.loss = 0.2;
  mix.faults.corrupt = 0.1;
  mix.faults.duplicate = 0.05;
  mix.faults.reorder = 0.05;
  const auto r = dlc::fault::run_mix(mix, 7, options, set, references);
  INFO(dlc::fault::results_markdown({r}));
  CHECK(r.accepted_wrong() == 0);
  CHECK(r.rejected_by_verification() == 0);
  CHECK(r.delivered_correct() >= 5);  // all six in practice; one may run out of budget
  // The faults really happened and the corrupted datagrams were refused before reassembly.
  CHECK(r.proxy.to_client.dropped > 0);
  CHECK(r.proxy.to_client.corrupted > 0);
  CHECK(r.client_rejected >= r.proxy.to_client.corrupted / 2);
}
