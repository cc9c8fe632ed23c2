#pragma once
// Reassembles messages from chunks that arrive in any order, with bounded memory: at most
// max_partial_messages incomplete messages holding at most max_partial_bytes (their payload and
// their bookkeeping: a slot of slot_bytes() per chunk of the message, taken when its first chunk
// arrives), each evicted when no chunk of it arrived for timeout; and per key (the robot whose key
// sealed the chunks) at most max_partial_messages_per_key messages holding
// max_partial_bytes_per_key, so that one robot filling its share leaves every other robot its own.
// Messages are keyed by (key, session, type, request id). Completed messages are forgotten at once:
// a retry of a whole message (same key) is reassembled again, and a late duplicate chunk of a
// completed message opens a partial message that is evicted. Not thread-safe.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <tuple>
#include <vector>

#include "dlc_protocol/drop_counters.hpp"
#include "dlc_protocol/framing.hpp"

namespace dlc::protocol {

struct ReassemblerOptions {
  std::size_t max_partial_messages = 64;
  std::size_t max_partial_bytes = 16u << 20;  // held by incomplete messages: payload + slots
  std::size_t max_partial_messages_per_key = 64;
  std::size_t max_partial_bytes_per_key = 16u << 20;
  std::size_t max_message_bytes = 8u << 20;  // chunk_count * largest chunk payload
  std::size_t max_chunk_payload = kDefaultMaxDatagram - kOverhead;
  std::chrono::milliseconds timeout{2000};
};

struct Message {
  MessageType type = MessageType::plan_request;
  std::uint32_t key = 0;  // index of the sealing key on the opener's ring
  std::uint64_t session = 0;
  std::uint64_t request_id = 0;
  std::string bytes;
  std::size_t datagram_bytes = 0;  // of the datagrams that carried it (headers and tags too)
};

class Reassembler {
 public:
  using Clock = std::chrono::steady_clock;
  explicit Reassembler(ReassemblerOptions options = {});

  // Adds one opened datagram. Returns the message when this chunk completed it.
  std::optional<Message> add(const Datagram& d, Clock::time_point now, DropCounters& drops);
  // Evicts partial messages idle for longer than the timeout (counted as evicted).
  void expire(Clock::time_point now, DropCounters& drops);
  // Missing chunk indices of a partial message (empty when unknown or complete).
  std::vector<std::uint16_t> missing(std::uint32_t key, std::uint64_t session, MessageType type,
                                     std::uint64_t request_id) const;
  // Number of chunks of a partial message seen so far (0 when unknown).
  std::size_t received(std::uint32_t key, std::uint64_t session, MessageType type,
                       std::uint64_t request_id) const;
  // Partial messages and bytes held (payload and slots) for one key.
  std::size_t partial_messages(std::uint32_t key) const;
  std::size_t held_bytes(std::uint32_t key) const;
  std::size_t partial_messages() const { return partials_.size(); }
  // Payload bytes of the partial messages.
  std::size_t partial_bytes() const { return bytes_; }
  // What max_partial_bytes bounds: the payload and the chunk slots of the partial messages.
  std::size_t held_bytes() const { return held_; }
  // Bookkeeping of a partial message of chunk_count chunks (a string and a flag per chunk).
  static std::size_t slot_bytes(std::size_t chunk_count);
  const ReassemblerOptions& options() const { return options_; }

 private:
  using Key = std::tuple<std::uint32_t, std::uint64_t, std::uint8_t, std::uint64_t>;
  struct PerKey {
    std::size_t messages = 0, held = 0;
  };
  struct Partial {
    std::uint16_t chunk_count = 0;
    std::size_t received = 0;
    std::size_t bytes = 0;
    std::size_t datagram_bytes = 0;
    std::vector<std::string> chunks;
    std::vector<bool> have;
    Clock::time_point last;
  };
  void erase(std::map<Key, Partial>::iterator it);

  ReassemblerOptions options_;
  std::map<Key, Partial> partials_;
  std::map<std::uint32_t, PerKey> per_key_;
  std::size_t bytes_ = 0;  // payload
  std::size_t held_ = 0;   // payload + slot_bytes() of every partial message
};

}  // namespace dlc::protocol
