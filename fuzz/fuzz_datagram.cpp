// Fuzz target: the datagram opener (header decode, size checks, decryption, replay window).
// Every datagram, raw bytes or sealed with the key and then damaged, is checked against an
// independent model of proto/README.md ("Receiver checks", "Freshness"): the drop reason must be
// the first check that fails in the documented order, an accepted datagram must carry exactly the
// header fields and the plaintext that were sent, and the replay decisions must match a set-based
// sliding window per session with the least recently accepted session forgotten (the robot's
// rule; the opener here does not judge time, as the robot's does not).
#include <sodium.h>

#include <array>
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

  bool accept(std::uint64_t sender, std::uint64_t sequence) {
    if (sequence == 0) return false;
    auto it = senders_.find(sender);
    if (it == senders_.end()) {
      if (senders_.size() >= max_senders_) {
        auto oldest = senders_.begin();
        for (auto s = senders_.begin(); s != senders_.end(); ++s)
          if (s->second.last_use < oldest->second.last_use) oldest = s;
        senders_.erase(oldest);
      }
      it = senders_.emplace(sender, Sender{}).first;
    }
    Sender& s = it->second;
    if (sequence <= s.highest && (s.highest - sequence >= window_ || s.seen.count(sequence)))
      return false;
    if (sequence > s.highest) {
      s.highest = sequence;
      while (!s.seen.empty() && s.highest - *s.seen.begin() >= window_)
        s.seen.erase(s.seen.begin());
    }
    s.seen.insert(sequence);
    s.last_accepted = sequence;
    s.last_use = ++clock_;
    return true;
  }
  std::uint64_t highest(std::uint64_t sender) const {
    const auto it = senders_.find(sender);
    return it == senders_.end() ? 0 : it->second.highest;
  }
  std::uint64_t last_accepted(std::uint64_t sender) const {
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
  std::map<std::uint64_t, Sender> senders_;
};

// The direction key of the specification: crypto_kdf subkey 1 (robot to server: types 1, 3, 4) or
// 2 (server to robot), context "dlc.v2k1".
std::array<std::uint8_t, 32> direction_key(const dlc::protocol::Key& key, std::uint8_t type) {
  std::array<std::uint8_t, 32> k{};
  crypto_kdf_derive_from_key(k.data(), k.size(), (type == 1 || type == 3 || type == 4) ? 1 : 2,
                             "dlc.v2k1", key.data());
  return k;
}

// The documented checks, in their documented order; nullopt = the datagram is accepted.
std::optional<DropReason> expected_outcome(const std::string& d, std::size_t max_datagram,
                                           const dlc::protocol::Key& key, ReplayModel& replay,
                                           std::string* plaintext) {
  const auto* b = reinterpret_cast<const std::uint8_t*>(d.data());
  if (d.size() > max_datagram) return DropReason::oversize;
  if (d.size() < 4) return DropReason::truncated;
  if (std::memcmp(b, "DLCP", 4) != 0) return DropReason::bad_magic;
  if (d.size() < 5) return DropReason::truncated;
  if (b[4] != 2) return DropReason::bad_version;
  if (d.size() < 68) return DropReason::truncated;
  if (b[5] < 1 || b[5] > 5) return DropReason::bad_type;
  if (read_be(b + 6, 2) != 0 || read_be(b + 50, 2) != 0) return DropReason::bad_header;
  const std::size_t payload_length = read_be(b + 48, 2);
  if (d.size() < 68 + payload_length) return DropReason::truncated;
  if (d.size() > 68 + payload_length) return DropReason::oversize;
  if (read_be(b + 36, 8) == 0 || read_be(b + 12, 8) == 0) return DropReason::bad_header;
  if (read_be(b + 8, 4) != dlc::protocol::key_id(key)) return DropReason::unknown_key;
  const auto k = direction_key(key, b[5]);
  std::string plain(payload_length, '\0');
  if (crypto_aead_xchacha20poly1305_ietf_decrypt_detached(
          reinterpret_cast<unsigned char*>(plain.data()), nullptr, b + 52, payload_length,
          b + 52 + payload_length, b, 52, b + 12, k.data()) != 0)
    return DropReason::bad_tag;
  *plaintext = plain;
  if (!replay.accept(read_be(b + 12, 8), read_be(b + 20, 8))) return DropReason::replay;
  const std::uint64_t index = read_be(b + 44, 2), count = read_be(b + 46, 2);
  if (count == 0 || index >= count) return DropReason::bad_chunk_index;
  return std::nullopt;
}

// Seals as the specification says, independently of dlc::protocol::Sealer.
std::string seal(const dlc::protocol::Key& key, const dlc::protocol::Header& h,
                 const std::string& payload) {
  std::string d(dlc::protocol::kHeaderSize + payload.size() + dlc::protocol::kTagSize, '\0');
  auto* b = reinterpret_cast<std::uint8_t*>(d.data());
  dlc::protocol::encode_header(h, b);
  const auto k = direction_key(key, static_cast<std::uint8_t>(h.type));
  crypto_aead_xchacha20poly1305_ietf_encrypt_detached(
      b + 52, b + 52 + payload.size(), nullptr,
      reinterpret_cast<const unsigned char*>(payload.data()), payload.size(), b, 52, nullptr,
      b + 12, k.data());
  return d;
}

void open_and_compare(dlc::protocol::Opener& opener, const std::string& d, std::size_t max_datagram,
                      const dlc::protocol::Key& key, ReplayModel& replay) {
  DropCounters drops;
  std::string plaintext;
  const auto expected = expected_outcome(d, max_datagram, key, replay, &plaintext);
  const auto opened = opener.open(reinterpret_cast<const std::uint8_t*>(d.data()), d.size(), drops);
  if (!expected) {
    DLC_FUZZ_CHECK(opened.has_value(), "a datagram the specification accepts was dropped");
    DLC_FUZZ_CHECK(drops.total() == 0, "an accepted datagram was also counted as dropped");
    const auto* b = reinterpret_cast<const std::uint8_t*>(d.data());
    const dlc::protocol::Header& h = opened->header;
    DLC_FUZZ_CHECK(h.key_id == read_be(b + 8, 4) && h.session == read_be(b + 12, 8) &&
                       h.sequence == read_be(b + 20, 8) && h.timestamp_us == read_be(b + 28, 8) &&
                       h.request_id == read_be(b + 36, 8) && h.chunk_index == read_be(b + 44, 2) &&
                       h.chunk_count == read_be(b + 46, 2) &&
                       static_cast<std::uint8_t>(h.type) == b[5],
                   "the opened header differs from the bytes sent");
    DLC_FUZZ_CHECK(opened->payload == plaintext,
                   "the opened payload differs from the plaintext sent");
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
  options.freshness.check_time = false;
  options.freshness.replay_window = 64 * (1 + in.u8() % 16);
  options.freshness.max_sessions_per_key = 1 + in.u8() % 4;
  dlc::protocol::Opener opener(key, options);
  ReplayModel replay(options.freshness.replay_window, options.freshness.max_sessions_per_key);
  const std::uint32_t key_id = dlc::protocol::key_id(key);

  while (!in.empty()) {
    if (in.u8() % 2 == dlc_fuzz::kRawDatagram) {
      open_and_compare(opener, in.blob(), options.max_datagram, key, replay);
      continue;
    }
    dlc::protocol::Header h;
    const std::uint8_t choice = in.u8();
    h.session = choice < 250 ? 1 + choice % 5 : 0;  // 0 is refused (bad_header)
    h.key_id = choice >= 240 && choice < 245 ? in.u32() : key_id;
    h.flags = choice >= 245 && choice < 250 ? in.u16() : 0;
    h.timestamp_us = in.u64();
    switch (in.u8() % 4) {
      case dlc_fuzz::kSequenceRaw:
        h.sequence = in.u64();
        break;
      case dlc_fuzz::kSequenceNext:
        h.sequence = replay.highest(h.session) + static_cast<std::int8_t>(in.u8());
        break;
      case dlc_fuzz::kSequenceAgain:
        h.sequence = replay.last_accepted(h.session);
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
