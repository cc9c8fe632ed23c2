// Senders without the key, over real datagrams on loopback: wrong key, one flipped bit at any
// position, replayed datagrams, spoofed sender ids, truncated and oversized datagrams and a flood
// of random garbage. Every one is dropped and counted, and the server sends not a single byte in
// reply (sniffed on the attacker's socket and taken from the server's byte counters).
#include <algorithm>
#include <catch2/catch.hpp>
#include <thread>

#include "dlc_protocol/framing.hpp"
#include "dlc_security/attack_datagrams.hpp"
#include "dlc_security/attack_socket.hpp"
#include "loopback_support.hpp"

namespace {

using dlc::protocol::DropReason;
using dlc::protocol::MessageType;

dlc::v1::PlanResponse quick_answer(const dlc::v1::PlanRequest&, const dlc::server::PreparedRequest*,
                                   std::chrono::steady_clock::time_point) {
  dlc::v1::PlanResponse r;
  r.set_status(dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
  r.set_error("test solver");
  return r;
}

struct Snapshot {
  std::uint64_t received, bytes_received, bytes_dropped, sent, bytes_sent;
  std::uint64_t drops[dlc::protocol::kDropReasons];
};

Snapshot snapshot(const dlc::server::Metrics& m) {
  Snapshot s{m.datagrams_received, m.bytes_received, m.bytes_dropped,
             m.datagrams_sent,     m.bytes_sent,     {}};
  for (std::size_t r = 0; r < dlc::protocol::kDropReasons; ++r)
    s.drops[r] = m.drops.get(static_cast<DropReason>(r));
  return s;
}

std::uint64_t delta(const Snapshot& a, const Snapshot& b, DropReason r) {
  return b.drops[static_cast<std::size_t>(r)] - a.drops[static_cast<std::size_t>(r)];
}

// Sends the attack from a fresh socket, waits until the server has read every datagram and
// checks that nothing came back and every byte was dropped before reassembly.
Snapshot run_attack(const dlc::server::PlanServer& server, const dlc::security::Attack& attack,
                    Snapshot* before_out) {
  const Snapshot before = snapshot(server.metrics());
  dlc::security::AttackSocket attacker("127.0.0.1", server.port());
  attacker.send(attack);
  const std::uint64_t sent = attacker.counts().datagrams_sent;
  for (int i = 0; i < 400 && server.metrics().datagrams_received - before.received < sent; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  attacker.sniff(std::chrono::milliseconds(150));
  const Snapshot after = snapshot(server.metrics());
  INFO(attack.name << ": " << attack.datagrams.size() << " datagrams");
  CHECK(sent == attack.datagrams.size());
  CHECK(after.received - before.received == sent);
  CHECK(attacker.counts().responses == 0);
  CHECK(attacker.counts().response_bytes == 0);
  CHECK(after.sent == before.sent);
  CHECK(after.bytes_sent == before.bytes_sent);  // 0 bytes out per byte in
  // The server reads at most max_datagram + 1 bytes of a datagram (the kernel drops the rest),
  // and counts what it read.
  std::uint64_t readable = 0;
  for (const auto& d : attack.datagrams)
    readable += std::min<std::uint64_t>(d.size(), dlc::protocol::kDefaultMaxDatagram + 1);
  CHECK(after.bytes_received - before.bytes_received == readable);
  CHECK(after.bytes_dropped - before.bytes_dropped == readable);
  *before_out = before;
  return after;
}

}  // namespace

TEST_CASE("security: unauthenticated datagrams are dropped, counted and never answered",
          "[security][udp]") {
  dlc_test::LoopbackServer s(dlc_test::loopback_config(), quick_answer);
  // What an eavesdropper captured: a victim's status and plan requests, accepted by the server.
  dlc::protocol::Sealer victim(dlc_test::key_a());
  dlc::v1::PlanRequest plan = dlc_test::vertical_jump_request();
  plan.set_request_id(0x5eed);
  const std::string plan_bytes = plan.SerializeAsString();
  dlc::v1::StatusRequest status;
  status.set_request_id(0xab);
  const std::vector<dlc::protocol::Bytes> captured = {
      victim.seal(MessageType::status_request, 0xab, 0, 1, status.SerializeAsString()),
      victim.seal(MessageType::plan_request, 0x5eed, 0, 1, plan_bytes)};
  {
    dlc::security::AttackSocket victim_socket("127.0.0.1", s.server.port());
    for (const auto& d : captured) victim_socket.send(d);
    for (int i = 0; i < 200 && s.server.metrics().solves == 0; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
    victim_socket.sniff(std::chrono::milliseconds(200));
    REQUIRE(victim_socket.counts().responses >= 2);  // the status answer and the plan answer
  }
  const auto bytes_sent_to_victim = s.server.metrics().bytes_sent.load();
  CHECK(bytes_sent_to_victim > 0);
  Snapshot before{};

  SECTION("wrong key") {
    const auto a = dlc::security::wrong_key({plan_bytes.begin(), plan_bytes.end()}, 1);
    const auto after = run_attack(s.server, a, &before);
    // A guessed key has another key id: refused before any decryption is tried.
    CHECK(delta(before, after, DropReason::unknown_key) == a.datagrams.size());
  }
  SECTION("one flipped bit, at every position") {
    const auto a = dlc::security::flipped_bits(captured);
    CHECK(a.datagrams.size() == 8 * (captured[0].size() + captured[1].size()));
    const auto after = run_attack(s.server, a, &before);
    CHECK(delta(before, after, DropReason::bad_tag) > a.datagrams.size() / 2);
    CHECK(delta(before, after, DropReason::bad_magic) == 2 * 32);  // the magic's 32 bits
  }
  SECTION("replayed datagrams, from another address") {
    const auto a = dlc::security::replayed(captured, 20);
    const auto after = run_attack(s.server, a, &before);
    CHECK(delta(before, after, DropReason::replay) == a.datagrams.size());
    CHECK(s.server.metrics().solves == 1);
  }
  SECTION("spoofed sender") {
    const auto a = dlc::security::spoofed_sender(captured, victim.session(), 2);
    const auto after = run_attack(s.server, a, &before);
    CHECK(delta(before, after, DropReason::bad_tag) +
              delta(before, after, DropReason::unknown_key) ==
          a.datagrams.size());
    CHECK(delta(before, after, DropReason::unknown_key) == captured.size());
    // The forgeries under the victim's id far ahead did not move its replay window: its next
    // authentic datagram is still accepted.
    dlc::security::AttackSocket victim_socket("127.0.0.1", s.server.port());
    dlc::v1::StatusRequest again;
    again.set_request_id(0xac);
    victim_socket.send(
        victim.seal(MessageType::status_request, 0xac, 0, 1, again.SerializeAsString()));
    victim_socket.sniff(std::chrono::milliseconds(300));
    CHECK(victim_socket.counts().responses == 1);
  }
  SECTION("truncated") {
    const auto a = dlc::security::truncated(captured);
    const auto after = run_attack(s.server, a, &before);
    CHECK(delta(before, after, DropReason::truncated) +
              delta(before, after, DropReason::bad_magic) ==
          a.datagrams.size());
  }
  SECTION("oversized") {
    const auto a = dlc::security::oversized(captured, dlc::protocol::kDefaultMaxDatagram, 3);
    const auto after = run_attack(s.server, a, &before);
    CHECK(delta(before, after, DropReason::oversize) == a.datagrams.size());
  }
  SECTION("a flood of random garbage") {
    const auto a = dlc::security::garbage(6000, 4);
    run_attack(s.server, a, &before);
  }
  // After every attack the server still answers its own clients.
  dlc::client::PlanClient friendly(dlc_test::client_options(s.server.port(), dlc_test::key_a()));
  const auto st = friendly.status();
  REQUIRE(st.complete);
  CHECK(st.response.bytes_dropped() == s.server.metrics().bytes_dropped);
  CHECK(st.response.bytes_received() > st.response.bytes_dropped());
}
