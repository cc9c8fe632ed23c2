#include "dlc_protocol/drop_counters.hpp"

namespace dlc::protocol {

const char* to_string(DropReason r) {
  switch (r) {
    case DropReason::bad_magic:
      return "bad_magic";
    case DropReason::bad_version:
      return "bad_version";
    case DropReason::bad_type:
      return "bad_type";
    case DropReason::truncated:
      return "truncated";
    case DropReason::oversize:
      return "oversize";
    case DropReason::bad_tag:
      return "bad_tag";
    case DropReason::replay:
      return "replay";
    case DropReason::bad_chunk_index:
      return "bad_chunk_index";
    case DropReason::duplicate_chunk:
      return "duplicate_chunk";
    case DropReason::inconsistent_chunk_count:
      return "inconsistent_chunk_count";
    case DropReason::evicted:
      return "evicted";
    case DropReason::memory_bound:
      return "memory_bound";
    case DropReason::malformed_message:
      return "malformed_message";
    case DropReason::unexpected_type:
      return "unexpected_type";
    case DropReason::bad_header:
      return "bad_header";
    case DropReason::unknown_key:
      return "unknown_key";
    case DropReason::stale:
      return "stale";
    case DropReason::session_limit:
      return "session_limit";
    case DropReason::foreign_sender:
      return "foreign_sender";
    case DropReason::send_budget:
      return "send_budget";
    case DropReason::old_version:
      return "old_version";
    case DropReason::request_too_large:
      return "request_too_large";
    case DropReason::key_memory_bound:
      return "key_memory_bound";
  }
  return "unknown";
}

std::uint64_t DropCounters::total() const {
  std::uint64_t n = 0;
  for (const auto& c : counts_) n += c.load();
  return n;
}

void DropCounters::add(const DropCounters& other) {
  for (std::size_t i = 0; i < kDropReasons; ++i) counts_[i].fetch_add(other.counts_[i].load());
}

void DropCounters::reset() {
  for (auto& c : counts_) c.store(0);
}

}  // namespace dlc::protocol
