#include "dlc_protocol/legacy_v1.hpp"

#include <cstring>

namespace dlc::protocol {
namespace {

std::uint64_t read_be(const std::uint8_t* p, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

void write_be(std::uint8_t* p, std::uint64_t v, std::size_t n) {
  for (std::size_t i = 0; i < n; ++i) p[i] = static_cast<std::uint8_t>(v >> (8 * (n - 1 - i)));
}

}  // namespace

bool is_legacy_v1(const std::uint8_t* data, std::size_t size) {
  return size >= 5 && read_be(data, 4) == kMagic && data[4] == kLegacyVersion;
}

std::optional<LegacyDatagram> open_legacy_v1(const KeyRing& ring, const std::uint8_t* data,
                                             std::size_t size) {
  if (!is_legacy_v1(data, size) || size < kLegacyHeaderSize + kLegacyTagSize) return std::nullopt;
  const std::size_t payload = read_be(data + 32, 2);
  if (size != kLegacyHeaderSize + payload + kLegacyTagSize || !is_known_type(data[5]))
    return std::nullopt;
  for (std::size_t k = 0; k < ring.size(); ++k) {
    if (!verify_tag(ring.at(k).master(), data, kLegacyHeaderSize + payload,
                    data + kLegacyHeaderSize + payload))
      continue;
    LegacyDatagram d;
    d.key = static_cast<std::uint32_t>(k);
    d.type = static_cast<MessageType>(data[5]);
    d.sender_id = static_cast<std::uint32_t>(read_be(data + 8, 4));
    d.sequence = read_be(data + 12, 8);
    d.request_id = read_be(data + 20, 8);
    return d;
  }
  return std::nullopt;
}

Bytes seal_legacy_v1(const Key& key, MessageType type, std::uint32_t sender_id,
                     std::uint64_t sequence, std::uint64_t request_id, const std::string& payload) {
  Bytes out(kLegacyHeaderSize + payload.size() + kLegacyTagSize, 0);
  std::uint8_t* p = out.data();
  write_be(p, kMagic, 4);
  p[4] = kLegacyVersion;
  p[5] = static_cast<std::uint8_t>(type);
  write_be(p + 8, sender_id, 4);
  write_be(p + 12, sequence, 8);
  write_be(p + 20, request_id, 8);
  write_be(p + 28, 0, 2);  // chunk_index
  write_be(p + 30, 1, 2);  // chunk_count
  write_be(p + 32, payload.size(), 2);
  // A binary payload, not a string: no terminator.
  // NOLINTNEXTLINE(bugprone-not-null-terminated-result)
  if (!payload.empty()) std::memcpy(p + kLegacyHeaderSize, payload.data(), payload.size());
  compute_tag(key, p, kLegacyHeaderSize + payload.size(), p + kLegacyHeaderSize + payload.size());
  return out;
}

}  // namespace dlc::protocol
