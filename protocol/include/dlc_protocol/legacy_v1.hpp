#pragma once
// Migration from dlc.v1 (proto/README.md, "Migration"): recognises an authentic dlc.v1 datagram
// (36-byte header with version 1, HMAC-SHA512-256 tag under one of the ring's keys) and seals the
// one dlc.v1 datagram the server answers it with, a PlanResponse refusing the version.
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "dlc_protocol/framing.hpp"

namespace dlc::protocol {

constexpr std::uint8_t kLegacyVersion = 1;
constexpr std::size_t kLegacyHeaderSize = 36;
constexpr std::size_t kLegacyTagSize = 32;

struct LegacyDatagram {
  std::uint32_t key = 0;  // index on the ring of the key whose tag verified
  MessageType type = MessageType::plan_request;
  std::uint32_t sender_id = 0;
  std::uint64_t sequence = 0;
  std::uint64_t request_id = 0;
};

// True when the datagram says it is dlc.v1 ("DLCP", version 1).
bool is_legacy_v1(const std::uint8_t* data, std::size_t size);
// The datagram when it is well formed dlc.v1 and its tag verifies under a key of the ring (tried
// in turn; at most ring.size() HMACs), otherwise nothing.
std::optional<LegacyDatagram> open_legacy_v1(const KeyRing& ring, const std::uint8_t* data,
                                             std::size_t size);
// One dlc.v1 datagram (chunk 0 of 1) of type with payload, tagged with key.
Bytes seal_legacy_v1(const Key& key, MessageType type, std::uint32_t sender_id,
                     std::uint64_t sequence, std::uint64_t request_id, const std::string& payload);

}  // namespace dlc::protocol
