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
  }
  return "unknown";
}

std::uint64_t DropCounters::total() const {
  std::uint64_t n = 0;
  for (const auto& c : counts_) n += c.load();
  return n;
}

}  // namespace dlc::protocol
