#include "dlc_security/attack_datagrams.hpp"

#include <algorithm>
#include <random>

#include "dlc_protocol/header.hpp"

namespace dlc::security {

using dlc::protocol::Header;
using dlc::protocol::MessageType;

namespace {

Bytes random_bytes(std::mt19937_64& rng, std::size_t n) {
  Bytes b(n);
  for (auto& x : b) x = static_cast<std::uint8_t>(rng());
  return b;
}

dlc::protocol::Key random_key(std::mt19937_64& rng) {
  dlc::protocol::Key k;
  for (auto& x : k) x = static_cast<std::uint8_t>(rng());
  return k;
}

}  // namespace

Attack wrong_key(const Bytes& plan_request_payload, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Attack a{"wrong key", "plan and status requests sealed with a guessed key", {}};
  for (int k = 0; k < 4; ++k) {
    dlc::protocol::Sealer sealer(random_key(rng), rng() | 1);
    a.datagrams.push_back(sealer.seal(MessageType::plan_request, rng() | 1, 0, 1,
                                      plan_request_payload.data(), plan_request_payload.size()));
    a.datagrams.push_back(sealer.seal(MessageType::status_request, rng() | 1, 0, 1, nullptr, 0));
  }
  return a;
}

Attack flipped_bits(const std::vector<Bytes>& captured) {
  Attack a{"one flipped bit", "every single-bit flip of captured requests (any position)", {}};
  for (const Bytes& d : captured)
    for (std::size_t bit = 0; bit < 8 * d.size(); ++bit) {
      Bytes x = d;
      x[bit / 8] ^= static_cast<std::uint8_t>(1u << (bit % 8));
      a.datagrams.push_back(std::move(x));
    }
  return a;
}

Attack replayed(const std::vector<Bytes>& captured, std::size_t times) {
  Attack a{"replayed datagram", "captured, already accepted requests sent again verbatim", {}};
  for (std::size_t t = 0; t < times; ++t)
    for (const Bytes& d : captured) a.datagrams.push_back(d);
  return a;
}

Attack spoofed_sender(const std::vector<Bytes>& captured, std::uint64_t victim_session,
                      std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Attack a{"spoofed sender",
           "captured requests under another session, another key id, a newer timestamp; forged "
           "ones under the victim's key id and session far ahead in sequence",
           {}};
  for (const Bytes& d : captured) {
    for (int variant = 0; variant < 3; ++variant) {
      Header h = dlc::protocol::decode_header(d.data());
      Bytes x = d;
      if (variant == 0) h.session ^= 0x5A5A5A5A5A5A5A5Aull;
      if (variant == 1) h.key_id ^= 0x5A5A5A5Au;
      if (variant == 2) h.timestamp_us += 1000000;
      dlc::protocol::encode_header(h, x.data());
      a.datagrams.push_back(std::move(x));
    }
  }
  const std::uint32_t victim_key_id =
      captured.empty() ? 0 : dlc::protocol::decode_header(captured.front().data()).key_id;
  dlc::protocol::Sealer forger(random_key(rng), victim_session, 1u << 20);
  for (int k = 0; k < 8; ++k) {
    Bytes x = forger.seal(MessageType::status_request, rng() | 1, 0, 1, nullptr, 0);
    Header h = dlc::protocol::decode_header(x.data());
    h.key_id = victim_key_id;
    dlc::protocol::encode_header(h, x.data());
    a.datagrams.push_back(std::move(x));
  }
  return a;
}

Attack truncated(const std::vector<Bytes>& captured) {
  Attack a{"truncated", "every proper prefix of captured requests, 0 bytes up", {}};
  for (const Bytes& d : captured)
    for (std::size_t n = 0; n < d.size(); ++n) a.datagrams.emplace_back(d.begin(), d.begin() + n);
  return a;
}

Attack oversized(const std::vector<Bytes>& captured, std::size_t max_datagram, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Attack a{"oversized",
           "captured requests with bytes appended; headers claiming more payload; datagrams "
           "over the size limit",
           {}};
  for (const Bytes& d : captured) {
    for (std::size_t extra : {std::size_t{1}, std::size_t{32}, std::size_t{500}}) {
      Bytes x = d;
      const Bytes tail = random_bytes(rng, extra);
      x.insert(x.end(), tail.begin(), tail.end());
      a.datagrams.push_back(std::move(x));
    }
    // A header whose payload_length reaches past max_datagram, padded to match.
    Header h = dlc::protocol::decode_header(d.data());
    h.payload_length = static_cast<std::uint16_t>(max_datagram);
    Bytes x = random_bytes(rng, dlc::protocol::kOverhead + max_datagram);
    dlc::protocol::encode_header(h, x.data());
    a.datagrams.push_back(std::move(x));
  }
  for (std::size_t n : {max_datagram + 1, std::size_t{9000}, std::size_t{65507}}) {
    Bytes x = random_bytes(rng, n);
    if (!captured.empty())
      std::copy_n(captured.front().begin(), dlc::protocol::kHeaderSize, x.begin());
    a.datagrams.push_back(std::move(x));
  }
  return a;
}

Attack garbage(std::size_t count, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  Attack a{"random garbage",
           "random datagrams, a third behind a valid magic and version, a third "
           "with a self-consistent header and a random tag",
           {}};
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t kind = i % 3;
    std::size_t n = static_cast<std::size_t>(rng() % 1501);
    if (kind == 2) n = std::max<std::size_t>(n, dlc::protocol::kOverhead);
    Bytes x = random_bytes(rng, n);
    if (kind >= 1 && n >= 5) {
      x[0] = 'D';
      x[1] = 'L';
      x[2] = 'C';
      x[3] = 'P';
      x[4] = dlc::protocol::kProtocolVersion;
    }
    if (kind == 2) {
      Header h;
      h.type = static_cast<MessageType>(1 + rng() % 5);
      h.key_id = static_cast<std::uint32_t>(rng());
      h.session = rng() | 1;
      h.sequence = rng();
      h.timestamp_us = static_cast<std::uint64_t>(dlc::protocol::wall_clock_us());
      h.request_id = rng();
      h.chunk_count = static_cast<std::uint16_t>(1 + rng() % 4);
      h.chunk_index = static_cast<std::uint16_t>(rng() % h.chunk_count);
      h.payload_length = static_cast<std::uint16_t>(n - dlc::protocol::kOverhead);
      dlc::protocol::encode_header(h, x.data());
    }
    a.datagrams.push_back(std::move(x));
  }
  return a;
}

}  // namespace dlc::security
