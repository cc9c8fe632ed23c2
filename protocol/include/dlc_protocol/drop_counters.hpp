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
};
constexpr std::size_t kDropReasons = 14;
const char* to_string(DropReason r);

class DropCounters {
 public:
  void count(DropReason r) { counts_[static_cast<std::size_t>(r)].fetch_add(1); }
  std::uint64_t get(DropReason r) const { return counts_[static_cast<std::size_t>(r)].load(); }
  std::uint64_t total() const;

 private:
  std::array<std::atomic<std::uint64_t>, kDropReasons> counts_{};
};

}  // namespace dlc::protocol
