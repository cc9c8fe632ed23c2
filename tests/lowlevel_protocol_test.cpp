// The low-level protocol (dlc_robot/lowlevel_protocol.hpp, docs/lowlevel-protocol.md): every
// message survives a round trip bit for bit, the wire is little-endian as documented, and every
// malformed datagram is refused with its reason and counted.
#include "dlc_robot/lowlevel_protocol.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

namespace ll = dlc::robot::lowlevel;
using dlc::robot::kJoints;

namespace {

ll::SensorsMessage some_sensors(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-30, 30);
  ll::SensorsMessage m;
  m.seq = static_cast<std::uint32_t>(rng());
  m.ack = static_cast<std::uint32_t>(rng());
  m.flags = ll::kFlagDamping;
  m.tick = rng();
  m.data.time = 12.25;
  for (int i = 0; i < kJoints; ++i) {
    m.data.q[i] = u(rng);
    m.data.qd[i] = u(rng);
    m.data.tau_est[i] = u(rng);
  }
  m.data.quat = {0.5, -0.5, 0.5, -0.5};
  for (int k = 0; k < 3; ++k) {
    m.data.rpy[k] = u(rng);
    m.data.gyro[k] = u(rng);
    m.data.accel[k] = u(rng);
  }
  return m;
}

ll::CommandMessage some_command(std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-30, 30), g(0, 100);
  ll::CommandMessage m;
  m.seq = static_cast<std::uint32_t>(rng());
  m.ack = static_cast<std::uint32_t>(rng());
  for (int i = 0; i < kJoints; ++i) {
    m.command.q_des[i] = u(rng);
    m.command.qd_des[i] = u(rng);
    m.command.kp[i] = g(rng);
    m.command.kd[i] = g(rng);
    m.command.tau_ff[i] = u(rng);
  }
  return m;
}

std::vector<std::uint8_t> encoded_command(const ll::CommandMessage& m) {
  ll::Buffer buf;
  const std::size_t n = ll::encode_command(m, &buf);
  return {buf.begin(), buf.begin() + static_cast<long>(n)};
}

void put_f64(std::vector<std::uint8_t>* d, std::size_t offset, double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, 8);
  for (int i = 0; i < 8; ++i) (*d)[offset + i] = static_cast<std::uint8_t>(bits >> (8 * i));
}

}  // namespace

TEST_CASE("low-level messages survive a round trip bit for bit", "[robot_io]") {
  std::mt19937_64 rng(19);
  ll::Buffer buf;
  ll::Message out;

  const std::size_t nh = ll::encode_hello(77, &buf);
  CHECK(nh == ll::kHeaderSize);
  REQUIRE(ll::decode(buf.data(), nh, &out) == ll::DecodeError::ok);
  CHECK(out.type == ll::MessageType::hello);
  CHECK(out.seq == 77);

  for (int trial = 0; trial < 20; ++trial) {
    const ll::SensorsMessage s = some_sensors(rng);
    const std::size_t ns = ll::encode_sensors(s, &buf);
    CHECK(ns == ll::kHeaderSize + ll::kSensorsPayloadSize);
    REQUIRE(ll::decode(buf.data(), ns, &out) == ll::DecodeError::ok);
    CHECK(out.type == ll::MessageType::sensors);
    CHECK(out.seq == s.seq);
    CHECK(out.sensors.ack == s.ack);
    CHECK(out.sensors.flags == s.flags);
    CHECK(out.sensors.tick == s.tick);
    CHECK(out.sensors.data.time == s.data.time);
    CHECK(out.sensors.data.q == s.data.q);
    CHECK(out.sensors.data.qd == s.data.qd);
    CHECK(out.sensors.data.tau_est == s.data.tau_est);
    CHECK(out.sensors.data.quat == s.data.quat);
    CHECK(out.sensors.data.rpy == s.data.rpy);
    CHECK(out.sensors.data.gyro == s.data.gyro);
    CHECK(out.sensors.data.accel == s.data.accel);

    const ll::CommandMessage c = some_command(rng);
    const std::size_t nc = ll::encode_command(c, &buf);
    CHECK(nc == ll::kHeaderSize + ll::kCommandPayloadSize);
    REQUIRE(ll::decode(buf.data(), nc, &out) == ll::DecodeError::ok);
    CHECK(out.type == ll::MessageType::command);
    CHECK(out.seq == c.seq);
    CHECK(out.command.ack == c.ack);
    CHECK(out.command.command.q_des == c.command.q_des);
    CHECK(out.command.command.qd_des == c.command.qd_des);
    CHECK(out.command.command.kp == c.command.kp);
    CHECK(out.command.command.kd == c.command.kd);
    CHECK(out.command.command.tau_ff == c.command.tau_ff);
  }
}

TEST_CASE("the low-level wire is little-endian as documented", "[robot_io]") {
  ll::CommandMessage c;
  c.seq = 0x01020304;
  c.ack = 0x0A0B0C0D;
  c.command.q_des[0] = 1.0;  // 0x3FF0000000000000
  const std::vector<std::uint8_t> d = encoded_command(c);
  REQUIRE(d.size() == 504);
  const std::vector<std::uint8_t> header{'D', 'L', 'L', 'P', 1,    3, 16, 0,
                                         4,   3,   2,   1,   0xE8, 1, 0,  0};
  CHECK(std::vector<std::uint8_t>(d.begin(), d.begin() + 16) == header);  // 488 = 0x01E8
  CHECK(std::vector<std::uint8_t>(d.begin() + 16, d.begin() + 20) ==
        std::vector<std::uint8_t>{0x0D, 0x0C, 0x0B, 0x0A});
  CHECK(std::vector<std::uint8_t>(d.begin() + 24, d.begin() + 32) ==
        std::vector<std::uint8_t>{0, 0, 0, 0, 0, 0, 0xF0, 0x3F});
}

TEST_CASE("malformed low-level datagrams are refused with their reason and counted", "[robot_io]") {
  std::mt19937_64 rng(5);
  const std::vector<std::uint8_t> good = encoded_command(some_command(rng));
  ll::Counters counters;
  ll::Message out;
  auto refused = [&](std::vector<std::uint8_t> d) {
    return counters.decode_counted(d.data(), d.size(), &out);
  };
  using E = ll::DecodeError;
  CHECK(refused({}) == E::too_short);
  CHECK(refused(std::vector<std::uint8_t>(good.begin(), good.begin() + 15)) == E::too_short);
  auto changed = [&](std::size_t at, std::uint8_t v) {
    std::vector<std::uint8_t> d = good;
    d[at] = v;
    return d;
  };
  CHECK(refused(changed(0, 'X')) == E::bad_magic);
  CHECK(refused(changed(4, 2)) == E::bad_version);
  CHECK(refused(changed(6, 20)) == E::bad_header_size);
  CHECK(refused(changed(5, 0)) == E::unknown_type);
  CHECK(refused(changed(5, 9)) == E::unknown_type);
  CHECK(refused(changed(5, 1)) == E::bad_payload_size);  // a hello with a command's payload
  CHECK(refused(changed(12, 0)) == E::bad_payload_size);
  CHECK(refused(std::vector<std::uint8_t>(good.begin(), good.end() - 1)) == E::bad_payload_size);
  std::vector<std::uint8_t> longer = good;
  longer.push_back(0);
  CHECK(refused(longer) == E::bad_payload_size);
  CHECK(refused(changed(14, 1)) == E::bad_reserved);
  CHECK(refused(changed(20, 1)) == E::bad_reserved);  // command flags
  std::vector<std::uint8_t> d = good;
  put_f64(&d, 24, std::numeric_limits<double>::quiet_NaN());  // q_des[0]
  CHECK(refused(d) == E::not_finite);
  d = good;
  put_f64(&d, 24 + 8 * 12 * 4 + 8 * 11, std::numeric_limits<double>::infinity());  // tau_ff[11]
  CHECK(refused(d) == E::not_finite);
  d = good;
  put_f64(&d, 24 + 8 * 12 * 2, -1.0);  // kp[0]
  CHECK(refused(d) == E::bad_gain);
  d = good;
  put_f64(&d, 24 + 8 * 12 * 3 + 8 * 5, 1e5);  // kd[5]
  CHECK(refused(d) == E::bad_gain);
  ll::Buffer buf;
  ll::SensorsMessage s = some_sensors(rng);
  s.data.accel[2] = std::numeric_limits<double>::infinity();
  std::size_t n = ll::encode_sensors(s, &buf);
  CHECK(counters.decode_counted(buf.data(), n, &out) == E::not_finite);
  s = some_sensors(rng);
  s.flags = 1u << 7;
  n = ll::encode_sensors(s, &buf);
  CHECK(counters.decode_counted(buf.data(), n, &out) == E::bad_reserved);
  CHECK(counters.received == 19);
  CHECK(counters.malformed == 19);
  CHECK(counters.by_error[static_cast<int>(E::bad_payload_size)] == 4);
  CHECK(counters.by_error[static_cast<int>(E::not_finite)] == 3);
  CHECK(counters.by_error[static_cast<int>(E::ok)] == 0);
  REQUIRE(counters.decode_counted(good.data(), good.size(), &out) == E::ok);
  CHECK(counters.received == 20);
  CHECK(counters.malformed == 19);
}

TEST_CASE("random and bit-flipped datagrams never crash the decoder", "[robot_io]") {
  std::mt19937_64 rng(11);
  const std::vector<std::uint8_t> good = encoded_command(some_command(rng));
  ll::Counters counters;
  ll::Message out;
  std::uint64_t ok = 0;
  for (int trial = 0; trial < 20000; ++trial) {
    std::vector<std::uint8_t> d;
    if (trial % 2) {
      d.resize(rng() % 600);
      for (auto& b : d) b = static_cast<std::uint8_t>(rng());
    } else {
      d = good;
      d[rng() % d.size()] ^= static_cast<std::uint8_t>(1u << (rng() % 8));
    }
    if (counters.decode_counted(d.data(), d.size(), &out) == ll::DecodeError::ok) ++ok;
  }
  CHECK(counters.received == 20000);
  CHECK(counters.malformed + ok == 20000);
  CHECK(counters.malformed >= 10000);  // every random one; a flipped mantissa bit may still decode
}

TEST_CASE("low-level sequence numbers compare across the wrap", "[robot_io]") {
  CHECK(ll::seq_newer(2, 1));
  CHECK_FALSE(ll::seq_newer(1, 1));
  CHECK_FALSE(ll::seq_newer(1, 2));
  CHECK(ll::seq_newer(3, 0xFFFFFFFEu));
}
