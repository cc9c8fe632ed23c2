#pragma once
// The fixed datagram header of the DLC protocol, version 2 (proto/README.md, "Datagram layout").
// All integers are big-endian (network byte order). The header travels in the clear and is the
// associated data of the AEAD that encrypts the payload; bytes [12, 36) (session, sequence,
// timestamp) are the AEAD's 24-byte nonce.
#include <cstddef>
#include <cstdint>

namespace dlc::protocol {

constexpr std::uint32_t kMagic = 0x444C4350;  // "DLCP"
constexpr std::uint8_t kProtocolVersion = 2;
constexpr std::size_t kHeaderSize = 52;
constexpr std::size_t kTagSize = 16;  // crypto_aead_xchacha20poly1305_ietf_ABYTES
constexpr std::size_t kOverhead = kHeaderSize + kTagSize;
constexpr std::size_t kNonceOffset = 12;  // session, sequence, timestamp_us
constexpr std::size_t kNonceSize = 24;    // crypto_aead_xchacha20poly1305_ietf_NPUBBYTES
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
// True for the types a robot sends to the server (plan_request, chunk_ack, status_request): they
// are sealed with the robot-to-server key, the others with the server-to-robot key.
bool is_to_server(MessageType t);

struct Header {
  std::uint32_t magic = kMagic;
  std::uint8_t version = kProtocolVersion;
  MessageType type = MessageType::plan_request;
  std::uint16_t flags = 0;         // reserved, must be 0
  std::uint32_t key_id = 0;        // names the robot key (derived from it, key_id())
  std::uint64_t session = 0;       // random per process start, non-zero
  std::uint64_t sequence = 0;      // per session, from 1, +1 per datagram
  std::uint64_t timestamp_us = 0;  // sender's clock, microseconds since the Unix epoch
  std::uint64_t request_id = 0;    // non-zero
  std::uint16_t chunk_index = 0;
  std::uint16_t chunk_count = 1;
  std::uint16_t payload_length = 0;  // bytes of ciphertext between header and tag
  std::uint16_t reserved = 0;        // must be 0
};

// Writes exactly kHeaderSize bytes.
void encode_header(const Header& h, std::uint8_t* out);
// Reads exactly kHeaderSize bytes; no validation.
Header decode_header(const std::uint8_t* in);

}  // namespace dlc::protocol
