#pragma once
// Why an incoming datagram (or a partial message) was thrown away, counted per reason.
#include <array>
#include <atomic>
#include <cstddef>
#include <cstdint>

namespace dlc::protocol {

enum class DropReason : std::size_t {
  bad_magic,                 // first 4 bytes are not "DLCP"
  bad_version,               // protocol version is not ours
  bad_type,                  // unknown message type
  truncated,                 // shorter than header + tag, or than its payload length says
  oversize,                  // longer than the receiver's max datagram, or trailing bytes
  bad_tag,                   // authentication failed (never answered)
  replay,                    // sequence already seen or older than the replay window
  bad_chunk_index,           // chunk_count 0 or chunk_index >= chunk_count
  duplicate_chunk,           // chunk already held (or its message already completed)
  inconsistent_chunk_count,  // chunk_count differs from earlier chunks of the message
  evicted,                   // partial message dropped after the reassembly timeout
  memory_bound,              // chunk refused: partial-message count or byte bound reached
  malformed_message,         // reassembled bytes are not a valid message of the header's type
  unexpected_type,           // authentic, but not a type this endpoint accepts
  bad_header,                // flags or reserved not 0, request id or session 0
  unknown_key,               // the key id names no key of the receiver
  stale,                     // timestamp outside the freshness window or before the server start
  session_limit,             // the key already has the most sessions the window allows
  foreign_sender,            // ack or retry from another address than the request's
  send_budget,               // answer refused: the request's send budget is spent
  old_version,        // an authentic dlc.v1 datagram (answered once with the migration error)
  request_too_large,  // a message of more chunks or bytes than the receiver's bound
  key_memory_bound,   // the key already holds its most partial messages or bytes
};
constexpr std::size_t kDropReasons = 23;
const char* to_string(DropReason r);

class DropCounters {
 public:
  void count(DropReason r) { counts_[static_cast<std::size_t>(r)].fetch_add(1); }
  std::uint64_t get(DropReason r) const { return counts_[static_cast<std::size_t>(r)].load(); }
  std::uint64_t total() const;
  // Adds every count of other to this one.
  void add(const DropCounters& other);
  void reset();

 private:
  std::array<std::atomic<std::uint64_t>, kDropReasons> counts_{};
};

}  // namespace dlc::protocol
