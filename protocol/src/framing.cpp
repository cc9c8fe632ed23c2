#include "dlc_protocol/framing.hpp"

#include <sodium.h>

#include <cstring>
#include <stdexcept>

namespace dlc::protocol {

static_assert(kTagSize == crypto_aead_xchacha20poly1305_ietf_ABYTES, "tag size");
static_assert(kNonceSize == crypto_aead_xchacha20poly1305_ietf_NPUBBYTES, "nonce size");
static_assert(kKeySize == crypto_aead_xchacha20poly1305_ietf_KEYBYTES, "key size");

Sealer::Sealer(const RobotKey& key, std::uint64_t session, std::uint64_t first_sequence)
    : key_(key),
      session_(session == 0 ? random_session() : session),
      next_sequence_(first_sequence == 0 ? 1 : first_sequence) {}

Sealer::Sealer(const Sealer& other)
    : key_(other.key_),
      session_(other.session_),
      next_sequence_(other.next_sequence_),
      clock_offset_us_(other.clock_offset_us_.load()) {}

std::size_t seal_datagram(const RobotKey& key, Header h, const std::uint8_t* payload,
                          std::size_t size, std::uint8_t* out) {
  if (size > 0xFFFF) throw std::invalid_argument("datagram payload longer than 65535 bytes");
  h.payload_length = static_cast<std::uint16_t>(size);
  encode_header(h, out);
  const Key& k = is_to_server(h.type) ? key.to_server() : key.to_robot();
  crypto_aead_xchacha20poly1305_ietf_encrypt_detached(out + kHeaderSize, out + kHeaderSize + size,
                                                      nullptr, payload, size, out, kHeaderSize,
                                                      nullptr, out + kNonceOffset, k.data());
  return kOverhead + size;
}

std::size_t Sealer::seal_into(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
                              std::uint16_t chunk_count, const std::uint8_t* payload,
                              std::size_t size, std::uint8_t* out) {
  if (size > 0xFFFF) throw std::invalid_argument("datagram payload longer than 65535 bytes");
  Header h;
  h.type = type;
  h.key_id = key_.id();
  h.session = session_;
  h.request_id = request_id;
  h.chunk_index = chunk_index;
  h.chunk_count = chunk_count;
  h.payload_length = static_cast<std::uint16_t>(size);
  h.timestamp_us = static_cast<std::uint64_t>(wall_clock_us() + clock_offset_us_.load());
  {
    std::lock_guard<std::mutex> lock(mutex_);
    h.sequence = next_sequence_++;
  }
  encode_header(h, out);
  const Key& k = is_to_server(type) ? key_.to_server() : key_.to_robot();
  unsigned long long tag_length = 0;
  crypto_aead_xchacha20poly1305_ietf_encrypt_detached(out + kHeaderSize, out + kHeaderSize + size,
                                                      &tag_length, payload, size, out, kHeaderSize,
                                                      nullptr, out + kNonceOffset, k.data());
  return kOverhead + size;
}

Bytes Sealer::seal(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
                   std::uint16_t chunk_count, const std::uint8_t* payload, std::size_t size) {
  if (size > 0xFFFF) throw std::invalid_argument("datagram payload longer than 65535 bytes");
  Bytes out(kOverhead + size);
  seal_into(type, request_id, chunk_index, chunk_count, payload, size, out.data());
  return out;
}

Opener::Opener(const KeyRing& ring, OpenerOptions options)
    : ring_(ring), options_(options), freshness_(ring.size(), options.freshness) {
  ensure_sodium();
}

std::optional<Datagram> Opener::open(const std::uint8_t* data, std::size_t size,
                                     DropCounters& drops) {
  last_refused_key_ = -1;
  auto drop = [&](DropReason r) -> std::optional<Datagram> {
    drops.count(r);
    return std::nullopt;
  };
  if (size > options_.max_datagram) return drop(DropReason::oversize);
  if (size < 4) return drop(DropReason::truncated);
  const std::uint32_t magic = (std::uint32_t{data[0]} << 24) | (std::uint32_t{data[1]} << 16) |
                              (std::uint32_t{data[2]} << 8) | data[3];
  if (magic != kMagic) return drop(DropReason::bad_magic);
  if (size < 5) return drop(DropReason::truncated);
  if (data[4] != kProtocolVersion) return drop(DropReason::bad_version);
  if (size < kOverhead) return drop(DropReason::truncated);
  const Header h = decode_header(data);
  if (!is_known_type(static_cast<std::uint8_t>(h.type))) return drop(DropReason::bad_type);
  if (h.flags != 0 || h.reserved != 0) return drop(DropReason::bad_header);
  const std::size_t expected = kOverhead + h.payload_length;
  if (size < expected) return drop(DropReason::truncated);
  if (size > expected) return drop(DropReason::oversize);
  if (h.request_id == 0 || h.session == 0) return drop(DropReason::bad_header);
  const int key = ring_.find(h.key_id);
  if (key < 0) return drop(DropReason::unknown_key);
  const RobotKey& rk = ring_.at(static_cast<std::size_t>(key));
  const Key& k = is_to_server(h.type) ? rk.to_server() : rk.to_robot();
  Datagram d;
  d.payload.resize(h.payload_length);
  if (crypto_aead_xchacha20poly1305_ietf_decrypt_detached(
          reinterpret_cast<unsigned char*>(d.payload.data()), nullptr, data + kHeaderSize,
          h.payload_length, data + kHeaderSize + h.payload_length, data, kHeaderSize,
          data + kNonceOffset, k.data()) != 0)
    return drop(DropReason::bad_tag);
  // Only authentic datagrams move the replay windows, so forged ones cannot poison them.
  const auto verdict =
      freshness_.accept(static_cast<std::size_t>(key), h.session, h.sequence,
                        static_cast<std::int64_t>(h.timestamp_us), wall_clock_us());
  auto refuse = [&](DropReason r) {
    last_refused_key_ = key;
    last_refused_reason_ = r;
    return drop(r);
  };
  if (verdict != FreshnessGuard::Verdict::fresh)
    return refuse(verdict == FreshnessGuard::Verdict::stale    ? DropReason::stale
                  : verdict == FreshnessGuard::Verdict::replay ? DropReason::replay
                                                               : DropReason::session_limit);
  if (h.chunk_count == 0 || h.chunk_index >= h.chunk_count)
    return refuse(DropReason::bad_chunk_index);
  d.header = h;
  d.key = static_cast<std::uint32_t>(key);
  return d;
}

std::uint64_t random_session() {
  ensure_sodium();
  std::uint64_t v = 0;
  while (v == 0) randombytes_buf(&v, sizeof v);
  return v;
}

std::uint64_t random_request_id() {
  ensure_sodium();
  std::uint64_t v = 0;
  while (v == 0) randombytes_buf(&v, sizeof v);
  return v;
}

}  // namespace dlc::protocol
