// Fuzz target: the chunk reassembler. Up to three valid messages are chunked (split_message) and
// their chunks delivered in any order, any number of times, interleaved with junk chunks of other
// messages (any header, any payload), time steps and expiry. Invariants:
//  * a message completed under a valid message's key is exactly that message (junk never uses
//    those keys);
//  * while nothing was evicted or refused for memory, the reassembler behaves as a model that
//    holds each valid message's chunk indices: it completes a message exactly when its last
//    missing chunk arrives, reports duplicates, and lists the same missing chunks;
//  * memory stays bounded: at most max_partial_messages partial messages holding at most
//    max_partial_bytes (the reassembler's own accounting, held_bytes()), and the heap it really
//    holds, measured by the allocator, stays within 2 x max_partial_bytes plus 2 KiB per partial
//    message.
#include <chrono>
#include <vector>

#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "fuzz_formats.hpp"
#include "fuzz_input.hpp"

#if defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DLC_FUZZ_ASAN 1
#endif
#endif
#if defined(__SANITIZE_ADDRESS__)
#define DLC_FUZZ_ASAN 1
#endif
#ifdef DLC_FUZZ_ASAN
// From the sanitizer runtime (declared here: g++ does not install its sanitizer headers).
extern "C" std::size_t __sanitizer_get_current_allocated_bytes();
#else
#include <malloc.h>
#endif

namespace {

using dlc::protocol::DropCounters;
using dlc::protocol::DropReason;
using dlc::protocol::MessageType;
using Clock = dlc::protocol::Reassembler::Clock;

// Heap bytes in use by the whole process (the allocator's count, not the reassembler's).
std::size_t heap_in_use() {
#ifdef DLC_FUZZ_ASAN
  return __sanitizer_get_current_allocated_bytes();
#else
  const struct mallinfo2 m = mallinfo2();
  return m.uordblks + m.hblkhd;
#endif
}

constexpr MessageType kValidType = MessageType::plan_response;

struct ValidMessage {
  std::string bytes;
  std::vector<std::string> chunks;
  std::vector<bool> held;  // the model's partial message (allocated up front: no heap later)
  std::size_t held_count = 0;
  bool partial = false;
  std::uint64_t request_id = 0;
};

class Run {
 public:
  Run(dlc::protocol::ReassemblerOptions options, std::vector<ValidMessage> messages)
      : options_(options), reassembler_(options), messages_(std::move(messages)) {}

  void start() { baseline_ = heap_in_use(); }

  // check_missing: compare missing() with the model afterwards (O(chunk count)).
  void deliver_valid(std::size_t k, std::size_t index, bool check_missing_after = true) {
    ValidMessage& m = messages_[k];
    dlc::protocol::Datagram d;
    d.header.type = kValidType;
    d.header.session = dlc_fuzz::kValidSender;
    d.header.request_id = m.request_id;
    d.header.chunk_index = static_cast<std::uint16_t>(index);
    d.header.chunk_count = static_cast<std::uint16_t>(m.chunks.size());
    d.payload = m.chunks[index];
    d.header.payload_length = static_cast<std::uint16_t>(d.payload.size());
    const std::uint64_t duplicates = drops_.get(DropReason::duplicate_chunk);
    {
      const auto done = reassembler_.add(d, now_, drops_);
      if (done) {
        DLC_FUZZ_CHECK(done->bytes == m.bytes,
                       "a valid message was reassembled into different bytes");
        DLC_FUZZ_CHECK(done->session == dlc_fuzz::kValidSender && done->type == kValidType &&
                           done->request_id == m.request_id,
                       "a reassembled message carries another key");
      }
      update_strictness();
      if (strict_) {
        const bool duplicate = m.partial && m.held[index];
        const std::size_t have = m.partial ? m.held_count : 0;
        const bool completes = m.chunks.size() == 1 || (!duplicate && have + 1 == m.chunks.size());
        DLC_FUZZ_CHECK(done.has_value() == completes,
                       completes ? "the last missing chunk did not complete its message"
                                 : "a message completed before all its chunks arrived");
        if (m.chunks.size() > 1) {
          DLC_FUZZ_CHECK(
              (drops_.get(DropReason::duplicate_chunk) == duplicates + 1) == duplicate,
              duplicate ? "a duplicate chunk was not counted" : "a new chunk counted as duplicate");
          if (!duplicate) {
            if (!m.partial) {
              std::fill(m.held.begin(), m.held.end(), false);
              m.partial = true;
              m.held_count = 0;
            }
            m.held[index] = true;
            ++m.held_count;
          }
          if (completes) m.partial = false;
        }
      }
    }
    d.payload.clear();
    d.payload.shrink_to_fit();
    check_bounds();
    if (strict_ && check_missing_after) check_missing(m);
  }

  void deliver_junk(dlc_fuzz::FuzzInput& in) {
    dlc::protocol::Datagram d;
    d.header.session = 1 + in.u8() % 4;
    d.header.type = static_cast<MessageType>(in.u8());
    d.header.request_id = in.u64();
    if (d.header.session == dlc_fuzz::kValidSender) d.header.request_id |= 0x100;
    d.header.chunk_index = in.u16();
    d.header.chunk_count = in.u16();
    d.payload = in.blob();
    d.header.payload_length = static_cast<std::uint16_t>(d.payload.size());
    {
      const auto done = reassembler_.add(d, now_, drops_);
      if (done) {
        DLC_FUZZ_CHECK(done->request_id == d.header.request_id && done->session == d.header.session,
                       "a junk chunk completed a message of another key");
        DLC_FUZZ_CHECK(
            done->bytes.size() <= std::size_t{d.header.chunk_count} * options_.max_chunk_payload,
            "a reassembled message is longer than its chunks can carry");
      }
    }
    d.payload.clear();
    d.payload.shrink_to_fit();
    update_strictness();
    check_bounds();
  }

  void advance(std::uint16_t ms) { now_ += std::chrono::milliseconds(ms); }
  void expire() {
    reassembler_.expire(now_, drops_);
    update_strictness();
    check_bounds();
  }
  std::size_t messages() const { return messages_.size(); }
  std::size_t chunk_count(std::size_t k) const { return messages_[k].chunks.size(); }

 private:
  // After anything was evicted or refused for memory the model no longer knows the partial
  // messages; only the always-true invariants are checked from then on.
  void update_strictness() {
    if (drops_.get(DropReason::evicted) > 0 || drops_.get(DropReason::memory_bound) > 0)
      strict_ = false;
  }
  void check_bounds() {
    DLC_FUZZ_CHECK(reassembler_.partial_messages() <= options_.max_partial_messages,
                   "more partial messages than max_partial_messages");
    DLC_FUZZ_CHECK(reassembler_.held_bytes() <= options_.max_partial_bytes,
                   "partial messages hold more than max_partial_bytes");
    DLC_FUZZ_CHECK(reassembler_.partial_bytes() <= reassembler_.held_bytes(),
                   "the payload held exceeds what is accounted");
    DLC_FUZZ_CHECK(reassembler_.partial_messages() > 0 || reassembler_.held_bytes() == 0,
                   "bytes accounted without partial messages");
    const std::size_t now = heap_in_use();
    const std::size_t held = now > baseline_ ? now - baseline_ : 0;
    const std::size_t bound =
        2 * options_.max_partial_bytes + 2048 * options_.max_partial_messages + 65536;
    DLC_FUZZ_CHECK(held <= bound,
                   "the reassembler holds " + std::to_string(held) +
                       " heap bytes, above the bound " + std::to_string(bound) +
                       " (max_partial_bytes " + std::to_string(options_.max_partial_bytes) + ", " +
                       std::to_string(reassembler_.partial_messages()) + " partial messages)");
  }
  void check_missing(const ValidMessage& m) {
    if (m.chunks.size() == 1) return;
    const auto missing = reassembler_.missing(0, dlc_fuzz::kValidSender, kValidType, m.request_id);
    std::size_t expected = 0;
    if (m.partial) {
      for (std::size_t i = 0, j = 0; i < m.chunks.size(); ++i) {
        if (m.held[i]) continue;
        ++expected;
        DLC_FUZZ_CHECK(j < missing.size() && missing[j] == i,
                       "missing() does not list the chunks the model misses");
        ++j;
      }
    }
    DLC_FUZZ_CHECK(missing.size() == expected, "missing() lists chunks that arrived");
    DLC_FUZZ_CHECK(reassembler_.received(0, dlc_fuzz::kValidSender, kValidType, m.request_id) ==
                       (m.partial ? m.held_count : 0),
                   "received() differs from the chunks the model holds");
  }

  dlc::protocol::ReassemblerOptions options_;
  dlc::protocol::Reassembler reassembler_;
  std::vector<ValidMessage> messages_;
  DropCounters drops_;
  Clock::time_point now_{};
  std::size_t baseline_ = 0;
  bool strict_ = true;
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dlc_fuzz::FuzzInput in(data, size);
  const std::size_t max_datagram = in.in_range(dlc::protocol::kMinDatagram, 9000);
  dlc::protocol::ReassemblerOptions options;
  options.max_chunk_payload = dlc::protocol::max_chunk_payload(max_datagram);
  options.max_partial_messages = in.in_range(1, 64);
  options.max_partial_bytes = in.in_range(0, 16u << 20);
  options.timeout = std::chrono::milliseconds(in.in_range(1, 5000));

  std::vector<ValidMessage> messages(1 + in.u8() % 3);
  for (std::size_t k = 0; k < messages.size(); ++k) {
    messages[k].bytes = in.blob();
    messages[k].chunks = dlc::protocol::split_message(messages[k].bytes, max_datagram);
    messages[k].held.assign(messages[k].chunks.size(), false);
    messages[k].request_id = k + 1;
  }
  Run run(options, std::move(messages));
  run.start();
  while (!in.empty()) {
    switch (in.u8() % 5) {
      case dlc_fuzz::kChunk: {
        const std::size_t k = in.u8() % run.messages();
        run.deliver_valid(k, in.u16() % run.chunk_count(k));
        break;
      }
      case dlc_fuzz::kJunk:
        run.deliver_junk(in);
        break;
      case dlc_fuzz::kAdvance:
        run.advance(in.u16());
        break;
      case dlc_fuzz::kExpire:
        run.expire();
        break;
      default: {
        const std::size_t k = in.u8() % run.messages();
        const std::size_t n = run.chunk_count(k);
        const int order = in.u8() % 3;
        for (std::size_t j = 0; j < n; ++j) {
          std::size_t i = j;
          if (order == 1) i = n - 1 - j;
          if (order == 2) i = j < n / 2 ? 2 * j + 1 : 2 * (j - n / 2);
          run.deliver_valid(k, i, j == n / 2 || j + 1 == n);  // missing() half way and at the end
        }
      }
    }
  }
  return 0;
}
