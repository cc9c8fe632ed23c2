// Fuzz target: the datagram opener (header decode, size checks, tag verification, replay window).
// Every datagram, raw bytes or sealed with the key and then damaged, is checked against an
// independent model of proto/README.md ("Authentication tag", "Replay rule"): the drop reason must
// be the first check that fails in the documented order, an accepted datagram must carry exactly
// the header fields and payload that were sent, and the replay decisions must match a set-based
// sliding window with the least recently active sender forgotten.
#include <sodium.h>

#include <cstring>
#include <map>
#include <optional>
#include <set>

#include "dlc_protocol/framing.hpp"
#include "fuzz_formats.hpp"
#include "fuzz_input.hpp"

namespace {

using dlc::protocol::DropCounters;
using dlc::protocol::DropReason;
using dlc::protocol::kDropReasons;

std::uint64_t read_be(const std::uint8_t* p, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v = (v << 8) | p[i];
  return v;
}

// The replay rule as specified: per sender the accepted sequences of the window and the highest;
// at most max_senders senders, the least recently active one forgotten.
class ReplayModel {
 public:
  ReplayModel(std::uint64_t window, std::size_t max_senders)
      : window_(window), max_senders_(max_senders) {}

  bool accept(std::uint32_t sender, std::uint64_t sequence) {
    auto it = senders_.find(sender);
    if (it == senders_.end()) {
      if (sequence == 0) return false;
      if (senders_.size() >= max_senders_) {
        auto oldest = senders_.begin();
        for (auto s = senders_.begin(); s != senders_.end(); ++s)
          if (s->second.last_use < oldest->second.last_use) oldest = s;
        senders_.erase(oldest);
      }
      it = senders_.emplace(sender, Sender{}).first;
    }
    Sender& s = it->second;
    s.last_use = ++clock_;
    if (sequence == 0) return false;
    if (sequence <= s.highest && (s.highest - sequence >= window_ || s.seen.count(sequence)))
      return false;
    if (sequence > s.highest) {
      s.highest = sequence;
      while (!s.seen.empty() && s.highest - *s.seen.begin() >= window_)
        s.seen.erase(s.seen.begin());
    }
    s.seen.insert(sequence);
    s.last_accepted = sequence;
    return true;
  }
  std::uint64_t highest(std::uint32_t sender) const {
    const auto it = senders_.find(sender);
    return it == senders_.end() ? 0 : it->second.highest;
  }
  std::uint64_t last_accepted(std::uint32_t sender) const {
    const auto it = senders_.find(sender);
    return it == senders_.end() ? 1 : it->second.last_accepted;
  }

 private:
  struct Sender {
    std::uint64_t highest = 0;
    std::set<std::uint64_t> seen;
    std::uint64_t last_use = 0;
    std::uint64_t last_accepted = 1;
  };
  std::uint64_t window_;
  std::size_t max_senders_;
  std::uint64_t clock_ = 0;
  std::map<std::uint32_t, Sender> senders_;
};

// The documented checks, in their documented order; nullopt = the datagram is accepted.
std::optional<DropReason> expected_outcome(const std::string& d, std::size_t max_datagram,
                                           const dlc::protocol::Key& key, ReplayModel& replay) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(d.data());
  if (d.size() > max_datagram) return DropReason::oversize;
  if (d.size() < 4) return DropReason::truncated;
  if (std::memcmp(b, "DLCP", 4) != 0) return DropReason::bad_magic;
  if (d.size() < 68) return DropReason::truncated;
  if (b[4] != 1) return DropReason::bad_version;
  if (b[5] < 1 || b[5] > 5) return DropReason::bad_type;
  const std::size_t payload_length = read_be(b + 32, 2);
  if (d.size() < 68 + payload_length) return DropReason::truncated;
  if (d.size() > 68 + payload_length) return DropReason::oversize;
  if (crypto_auth_verify(b + 36 + payload_length, b, 36 + payload_length, key.data()) != 0)
    return DropReason::bad_tag;
  if (!replay.accept(static_cast<std::uint32_t>(read_be(b + 8, 4)), read_be(b + 12, 8)))
    return DropReason::replay;
  const std::uint64_t index = read_be(b + 28, 2), count = read_be(b + 30, 2);
  if (count == 0 || index >= count) return DropReason::bad_chunk_index;
  return std::nullopt;
}

std::string seal(const dlc::protocol::Key& key, const dlc::protocol::Header& h,
                 const std::string& payload) {
  std::string d(dlc::protocol::kHeaderSize + payload.size() + dlc::protocol::kTagSize, '\0');
  auto* b = reinterpret_cast<std::uint8_t*>(d.data());
  dlc::protocol::encode_header(h, b);
  std::memcpy(b + dlc::protocol::kHeaderSize, payload.data(), payload.size());
  crypto_auth(b + dlc::protocol::kHeaderSize + payload.size(), b,
              dlc::protocol::kHeaderSize + payload.size(), key.data());
  return d;
}

void open_and_compare(dlc::protocol::Opener& opener, const std::string& d, std::size_t max_datagram,
                      const dlc::protocol::Key& key, ReplayModel& replay) {
  DropCounters drops;
  const auto expected = expected_outcome(d, max_datagram, key, replay);
  const auto opened = opener.open(reinterpret_cast<const std::uint8_t*>(d.data()), d.size(), drops);
  if (!expected) {
    DLC_FUZZ_CHECK(opened.has_value(), "a datagram the specification accepts was dropped");
    DLC_FUZZ_CHECK(drops.total() == 0, "an accepted datagram was also counted as dropped");
    const auto* b = reinterpret_cast<const std::uint8_t*>(d.data());
    const dlc::protocol::Header& h = opened->header;
    DLC_FUZZ_CHECK(h.sender_id == read_be(b + 8, 4) && h.sequence == read_be(b + 12, 8) &&
                       h.request_id == read_be(b + 20, 8) && h.chunk_index == read_be(b + 28, 2) &&
                       h.chunk_count == read_be(b + 30, 2) &&
                       static_cast<std::uint8_t>(h.type) == b[5],
                   "the opened header differs from the bytes sent");
    DLC_FUZZ_CHECK(opened->payload == d.substr(dlc::protocol::kHeaderSize, h.payload_length),
                   "the opened payload differs from the bytes sent");
    return;
  }
  DLC_FUZZ_CHECK(!opened.has_value(), std::string("a datagram the specification drops (") +
                                          dlc::protocol::to_string(*expected) + ") was accepted");
  DLC_FUZZ_CHECK(
      drops.total() == 1 && drops.get(*expected) == 1,
      std::string("expected exactly one drop counted as ") + dlc::protocol::to_string(*expected));
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (sodium_init() < 0) return 0;
  dlc_fuzz::FuzzInput in(data, size);
  const dlc::protocol::Key key = dlc_fuzz::fuzz_key();
  dlc::protocol::OpenerOptions options;
  options.max_datagram = in.in_range(dlc::protocol::kMinDatagram, 2048);
  options.replay_window = 64 * (1 + in.u8() % 16);
  options.max_senders = 1 + in.u8() % 4;
  dlc::protocol::Opener opener(key, options);
  ReplayModel replay(options.replay_window, options.max_senders);

  while (!in.empty()) {
    if (in.u8() % 2 == dlc_fuzz::kRawDatagram) {
      open_and_compare(opener, in.blob(), options.max_datagram, key, replay);
      continue;
    }
    dlc::protocol::Header h;
    h.sender_id = 1 + in.u8() % 5;
    switch (in.u8() % 4) {
      case dlc_fuzz::kSequenceRaw:
        h.sequence = in.u64();
        break;
      case dlc_fuzz::kSequenceNext:
        h.sequence = replay.highest(h.sender_id) + static_cast<std::int8_t>(in.u8());
        break;
      case dlc_fuzz::kSequenceAgain:
        h.sequence = replay.last_accepted(h.sender_id);
        break;
      default:
        h.sequence = 0;
    }
    h.type = static_cast<dlc::protocol::MessageType>(in.u8());
    h.request_id = in.u64();
    h.chunk_index = in.u16();
    h.chunk_count = in.u16();
    const std::string payload = in.blob();
    h.payload_length = static_cast<std::uint16_t>(payload.size());
    std::string d = seal(key, h, payload);
    switch (in.u8() % 8) {
      case dlc_fuzz::kDamageFlip: {
        const std::size_t at = in.u16() % d.size();
        d[at] = static_cast<char>(d[at] ^ (in.u8() | 1));
        break;
      }
      case dlc_fuzz::kDamageTruncate:
        d.resize(in.u16() % d.size());
        break;
      case dlc_fuzz::kDamageAppend:
        d += in.blob();
        break;
      case dlc_fuzz::kDamageVersion:
        d[4] = static_cast<char>(in.u8());
        break;
      default:
        break;
    }
    open_and_compare(opener, d, options.max_datagram, key, replay);
  }
  return 0;
}
