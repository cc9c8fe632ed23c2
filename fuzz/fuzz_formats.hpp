#pragma once
// What the fuzz targets' input bytes mean: shared by the targets and the seed-corpus generator
// (make_seed_corpus.cpp), so that the seeds are inputs the targets read as intended.
#include <cstdint>

#include "dlc_protocol/auth.hpp"

namespace dlc_fuzz {

// The robot key of every fuzz target (the seeds carry datagrams sealed with it).
inline dlc::protocol::Key fuzz_key() {
  dlc::protocol::Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(11 * i + 5);
  return k;
}

// fuzz_datagram: the opener's options, then operations until the input ends.
//   options: u32 max_datagram (in_range kMinDatagram..2048), u8 window words (window = 64 * (1 +
//            v % 16) sequences), u8 max sessions (1 + v % 4)
//   op u8 % 2:
//     kRawDatagram:    blob                  -- the bytes as received
//     kSealedDatagram: u8 sender (v < 240: session 1 + v % 5 under the fuzz key's key id; 240..244:
//                      session 1 + v % 5 under a u32 key id that follows; 245..249: session
//                      1 + v % 5 with u16 flags that follow; 250..255: session 0), u64 timestamp,
//                      u8 sequence mode (% 4: 0 raw u64 follows, 1 the
//                      sender's highest + int8 delta follows, 2 the sender's last accepted again,
//                      3 zero), u8 type, u64 request id, u16 chunk index, u16 chunk count, blob
//                      payload, u8 damage (% 8: 0 flip: u16 position, u8 mask; 1 truncate: u16
//                      length; 2 append: blob; 3 version byte: u8; else none)
enum DatagramOp : std::uint8_t { kRawDatagram = 0, kSealedDatagram = 1 };
enum SequenceMode : std::uint8_t {
  kSequenceRaw = 0,
  kSequenceNext = 1,
  kSequenceAgain = 2,
  kSequenceZero = 3
};
enum Damage : std::uint8_t {
  kDamageFlip = 0,
  kDamageTruncate = 1,
  kDamageAppend = 2,
  kDamageVersion = 3,
  kDamageNone = 4
};

// fuzz_reassembler: the options, the valid messages, then operations until the input ends.
//   options:  u32 max_datagram (in_range kMinDatagram..9000), u32 max partial messages (in_range
//             1..64), u32 max partial bytes (in_range 0..16 MiB), u32 timeout ms (in_range
//             1..5000)
//   messages: u8 count (1 + v % 3), then each a blob (the message; chunked with split_message)
//   op u8 % 5:
//     kChunk:      u8 message, u16 chunk index (% chunk count)
//     kJunk:       u8 sender (1 + v % 4), u8 type, u64 request id, u16 index, u16 count, blob
//     kAdvance:    u16 milliseconds
//     kExpire:     (nothing)
//     kAllChunks:  u8 message, u8 order (% 3: 0 in order, 1 reversed, 2 odd then even)
enum ReassemblerOp : std::uint8_t {
  kChunk = 0,
  kJunk = 1,
  kAdvance = 2,
  kExpire = 3,
  kAllChunks = 4
};
constexpr std::uint32_t kValidSender = 1;  // valid messages: sender 1, request ids 1..3

// fuzz_request: the bytes are a serialized dlc.v1.PlanRequest (as reassembled by the server).
// fuzz_response: the bytes are a serialized dlc.v1.PlanResponse (as reassembled by the client).

}  // namespace dlc_fuzz
