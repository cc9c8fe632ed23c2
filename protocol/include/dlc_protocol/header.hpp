#pragma once
// The fixed datagram header of the DLC protocol (proto/README.md, "Datagram layout"). All integers
// are big-endian (network byte order).
#include <cstddef>
#include <cstdint>

namespace dlc::protocol {

constexpr std::uint32_t kMagic = 0x444C4350;  // "DLCP"
constexpr std::uint8_t kProtocolVersion = 1;
constexpr std::size_t kHeaderSize = 36;
constexpr std::size_t kTagSize = 32;  // crypto_auth_BYTES (HMAC-SHA512-256)
constexpr std::size_t kOverhead = kHeaderSize + kTagSize;
constexpr std::size_t kDefaultMaxDatagram = 1400;
constexpr std::size_t kMinDatagram = kOverhead + 64;  // smallest max_datagram we accept

enum class MessageType : std::uint8_t {
  plan_request = 1,
  plan_response = 2,
  chunk_ack = 3,
  status_request = 4,
  status_response = 5,
};
bool is_known_type(std::uint8_t t);
const char* to_string(MessageType t);

struct Header {
  std::uint32_t magic = kMagic;
  std::uint8_t version = kProtocolVersion;
  MessageType type = MessageType::plan_request;
  std::uint16_t flags = 0;  // reserved, 0
  std::uint32_t sender_id = 0;
  std::uint64_t sequence = 0;
  std::uint64_t request_id = 0;
  std::uint16_t chunk_index = 0;
  std::uint16_t chunk_count = 1;
  std::uint16_t payload_length = 0;
  std::uint16_t reserved = 0;
};

// Writes exactly kHeaderSize bytes.
void encode_header(const Header& h, std::uint8_t* out);
// Reads exactly kHeaderSize bytes; no validation.
Header decode_header(const std::uint8_t* in);

}  // namespace dlc::protocol
