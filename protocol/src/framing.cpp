#include "dlc_protocol/framing.hpp"

#include <sodium.h>

#include <cstring>
#include <stdexcept>

namespace dlc::protocol {

Sealer::Sealer(const Key& key, std::uint32_t sender_id, std::uint64_t first_sequence)
    : key_(key), sender_id_(sender_id), next_sequence_(first_sequence == 0 ? 1 : first_sequence) {}

std::size_t Sealer::seal_into(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
                              std::uint16_t chunk_count, const std::uint8_t* payload,
                              std::size_t size, std::uint8_t* out) {
  if (size > 0xFFFF) throw std::invalid_argument("datagram payload longer than 65535 bytes");
  Header h;
  h.type = type;
  h.sender_id = sender_id_;
  h.request_id = request_id;
  h.chunk_index = chunk_index;
  h.chunk_count = chunk_count;
  h.payload_length = static_cast<std::uint16_t>(size);
  {
    std::lock_guard<std::mutex> lock(mutex_);
    h.sequence = next_sequence_++;
  }
  encode_header(h, out);
  if (size > 0) std::memcpy(out + kHeaderSize, payload, size);
  key_.tag(out, kHeaderSize + size, out + kHeaderSize + size);
  return kOverhead + size;
}

Bytes Sealer::seal(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
                   std::uint16_t chunk_count, const std::uint8_t* payload, std::size_t size) {
  if (size > 0xFFFF) throw std::invalid_argument("datagram payload longer than 65535 bytes");
  Bytes out(kOverhead + size);
  seal_into(type, request_id, chunk_index, chunk_count, payload, size, out.data());
  return out;
}

Opener::Opener(const Key& key, OpenerOptions options)
    : key_(key), options_(options), replay_(options.replay_window, options.max_senders) {}

std::optional<Datagram> Opener::open(const std::uint8_t* data, std::size_t size,
                                     DropCounters& drops) {
  if (size > options_.max_datagram) {
    drops.count(DropReason::oversize);
    return std::nullopt;
  }
  if (size < 4) {
    drops.count(DropReason::truncated);
    return std::nullopt;
  }
  const Header peek_magic = size >= kHeaderSize ? decode_header(data) : Header{};
  const std::uint32_t magic = (std::uint32_t{data[0]} << 24) | (std::uint32_t{data[1]} << 16) |
                              (std::uint32_t{data[2]} << 8) | data[3];
  if (magic != kMagic) {
    drops.count(DropReason::bad_magic);
    return std::nullopt;
  }
  if (size < kOverhead) {
    drops.count(DropReason::truncated);
    return std::nullopt;
  }
  const Header& h = peek_magic;
  if (h.version != kProtocolVersion) {
    drops.count(DropReason::bad_version);
    return std::nullopt;
  }
  if (!is_known_type(static_cast<std::uint8_t>(h.type))) {
    drops.count(DropReason::bad_type);
    return std::nullopt;
  }
  const std::size_t expected = kOverhead + h.payload_length;
  if (size < expected) {
    drops.count(DropReason::truncated);
    return std::nullopt;
  }
  if (size > expected) {
    drops.count(DropReason::oversize);
    return std::nullopt;
  }
  if (!key_.verify(data, kHeaderSize + h.payload_length, data + kHeaderSize + h.payload_length)) {
    drops.count(DropReason::bad_tag);
    return std::nullopt;
  }
  // Only authentic datagrams move the replay window, so forged ones cannot poison it.
  if (!replay_.accept(h.sender_id, h.sequence)) {
    drops.count(DropReason::replay);
    return std::nullopt;
  }
  if (h.chunk_count == 0 || h.chunk_index >= h.chunk_count) {
    drops.count(DropReason::bad_chunk_index);
    return std::nullopt;
  }
  Datagram d;
  d.header = h;
  d.payload.assign(reinterpret_cast<const char*>(data + kHeaderSize), h.payload_length);
  return d;
}

std::uint32_t random_sender_id() {
  ensure_sodium();
  std::uint32_t v = 0;
  while (v == 0) v = randombytes_random();
  return v;
}

std::uint64_t random_request_id() {
  ensure_sodium();
  std::uint64_t v = 0;
  while (v == 0) randombytes_buf(&v, sizeof v);
  return v;
}

}  // namespace dlc::protocol
