// Fuzz target: the low-level protocol's decoder (dlc_robot/lowlevel_protocol.hpp), which reads
// every datagram `dlc_sim serve` and SimRobotIO receive. The input is one datagram as received.
// It is checked against an independent model of docs/lowlevel-protocol.md ("Validation"): the
// reason refused must be the first documented check that fails, in the documented order; an
// accepted datagram must encode back to exactly the same bytes (so every field was read, and
// nothing of it is ignored); the counters must count it once, as what it was.
#include <cmath>
#include <cstdint>
#include <cstring>

#include "dlc_robot/lowlevel_protocol.hpp"
#include "fuzz_input.hpp"

namespace {

namespace ll = dlc::robot::lowlevel;
using E = ll::DecodeError;

std::uint64_t le(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = n - 1; i >= 0; --i) v = (v << 8) | p[i];
  return v;
}

double f64_at(const std::uint8_t* p) {
  const std::uint64_t bits = le(p, 8);
  double v;
  std::memcpy(&v, &bits, 8);
  return v;
}

// The checks of docs/lowlevel-protocol.md, in its order, read straight from the bytes.
E model(const std::uint8_t* d, std::size_t n) {
  if (n < 16) return E::too_short;
  if (d[0] != 0x44 || d[1] != 0x4C || d[2] != 0x4C || d[3] != 0x50) return E::bad_magic;
  if (d[4] != 1) return E::bad_version;
  if (le(d + 6, 2) != 16) return E::bad_header_size;
  const int type = d[5];
  if (type < 1 || type > 4) return E::unknown_type;
  const std::size_t payload = type == 1 ? 0 : type == 2 ? 416 : type == 3 ? 488 : 88;
  if (le(d + 12, 2) != payload || n != 16 + payload) return E::bad_payload_size;
  if (le(d + 14, 2) != 0) return E::bad_reserved;
  if (type == 1) return E::ok;
  if (type == 4) {  // truth: tick, then reals
    for (std::size_t at = 24; at < n; at += 8)
      if (!std::isfinite(f64_at(d + at))) return E::not_finite;
    return E::ok;
  }
  const std::uint64_t flags = le(d + 20, 4);
  if (type == 2 ? (flags & ~std::uint64_t{3}) != 0 : flags != 0) return E::bad_reserved;
  const std::size_t first_real = type == 2 ? 32 : 24;
  for (std::size_t at = first_real; at < n; at += 8)
    if (!std::isfinite(f64_at(d + at))) return E::not_finite;
  if (type == 3)
    for (std::size_t at = 216; at < 408; at += 8) {  // kp[12], kd[12]
      const double g = f64_at(d + at);
      if (g < 0 || g > 10000) return E::bad_gain;
    }
  return E::ok;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  ll::Message m;
  ll::Counters counters;
  const E got = counters.decode_counted(data, size, &m);
  const E want = model(data, size);
  DLC_FUZZ_CHECK(got == want, std::string("decode says '") + ll::to_string(got) +
                                  "', the specification '" + ll::to_string(want) + "'");
  DLC_FUZZ_CHECK(counters.received == 1, "one datagram counted");
  DLC_FUZZ_CHECK(counters.malformed == (got == E::ok ? 0u : 1u), "malformed counted once");
  DLC_FUZZ_CHECK(got == E::ok || counters.by_error[static_cast<int>(got)] == 1,
                 "counted under its reason");
  if (got != E::ok) return 0;
  ll::Buffer buf;
  std::size_t n = 0;
  switch (m.type) {
    case ll::MessageType::hello:
      n = ll::encode_hello(m.seq, &buf);
      break;
    case ll::MessageType::sensors:
      DLC_FUZZ_CHECK(m.sensors.seq == m.seq, "sensors carry the header's sequence number");
      n = ll::encode_sensors(m.sensors, &buf);
      break;
    case ll::MessageType::command:
      DLC_FUZZ_CHECK(m.command.seq == m.seq, "a command carries the header's sequence number");
      DLC_FUZZ_CHECK(dlc::robot::check_command(m.command.command).empty(),
                     "an accepted command is one RobotIO::write() would send");
      n = ll::encode_command(m.command, &buf);
      break;
    case ll::MessageType::truth:
      DLC_FUZZ_CHECK(m.truth.seq == m.seq, "truth carries the header's sequence number");
      n = ll::encode_truth(m.truth, &buf);
      break;
  }
  DLC_FUZZ_CHECK(n == size && std::memcmp(buf.data(), data, size) == 0,
                 "an accepted datagram encodes back to the same bytes");
  return 0;
}
