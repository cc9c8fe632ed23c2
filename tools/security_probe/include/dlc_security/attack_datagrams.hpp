#pragma once
// Datagrams an attacker without the key can produce: from scratch, or from authentic datagrams it
// captured on the network (which it can replay, cut, extend or alter, but not re-seal; it cannot
// read their encrypted payload either). Every one
// of them must be dropped by a receiver, and none may be answered (proto/README.md).
#include <cstdint>
#include <string>
#include <vector>

#include "dlc_protocol/framing.hpp"

namespace dlc::security {

using dlc::protocol::Bytes;

struct Attack {
  std::string name;
  std::string description;
  std::vector<Bytes> datagrams;
};

// Requests sealed with another key (the attacker's guess).
Attack wrong_key(const Bytes& plan_request_payload, std::uint64_t seed);
// Every single-bit flip of each captured datagram (8 * size variants per datagram).
Attack flipped_bits(const std::vector<Bytes>& captured);
// The captured datagrams again, byte for byte, as many times as given.
Attack replayed(const std::vector<Bytes>& captured, std::size_t times);
// The captured datagrams with another session, key id or a newer timestamp written into the
// header (tag unchanged), and the attacker's own datagrams claiming the victim's key id and session
// with sequences far ahead (sealed with a wrong key): none may be accepted, nor move the victim's
// replay window.
Attack spoofed_sender(const std::vector<Bytes>& captured, std::uint64_t victim_session,
                      std::uint64_t seed);
// Every proper prefix (0 .. size - 1 bytes) of each captured datagram.
Attack truncated(const std::vector<Bytes>& captured);
// Captured datagrams with bytes appended, a header claiming more payload than max_datagram allows,
// and datagrams of max_datagram + 1, 9000 and 65507 bytes.
Attack oversized(const std::vector<Bytes>& captured, std::size_t max_datagram, std::uint64_t seed);
// count random datagrams (seeded): random bytes of random length up to 1500, a third of them
// behind a valid magic and version, a third with a self-consistent header and random tag.
Attack garbage(std::size_t count, std::uint64_t seed);

}  // namespace dlc::security
