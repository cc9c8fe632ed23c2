#pragma once
// Sealing (header + encrypted payload + tag) and opening (checks, decryption, freshness) of single
// datagrams of protocol dlc.v2 (proto/README.md). The payload is encrypted with
// XChaCha20-Poly1305 (libsodium crypto_aead_xchacha20poly1305_ietf) under the robot key's key for
// the message's direction; the header is the associated data and its bytes [12, 36) the nonce.
#include <atomic>
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dlc_protocol/auth.hpp"
#include "dlc_protocol/drop_counters.hpp"
#include "dlc_protocol/freshness.hpp"
#include "dlc_protocol/header.hpp"
#include "dlc_protocol/robot_key.hpp"

namespace dlc::protocol {

using Bytes = std::vector<std::uint8_t>;

// Builds datagrams under one robot key for one session; sequences count up from first_sequence,
// timestamps are the wall clock plus clock_offset_us. Thread-safe.
class Sealer {
 public:
  explicit Sealer(const RobotKey& key, std::uint64_t session = 0, std::uint64_t first_sequence = 1);
  explicit Sealer(const Key& key, std::uint64_t session = 0, std::uint64_t first_sequence = 1)
      : Sealer(RobotKey(key, ""), session, first_sequence) {}
  Sealer(const Sealer& other);
  Bytes seal(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
             std::uint16_t chunk_count, const std::uint8_t* payload, std::size_t size);
  Bytes seal(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
             std::uint16_t chunk_count, const std::string& payload) {
    return seal(type, request_id, chunk_index, chunk_count,
                reinterpret_cast<const std::uint8_t*>(payload.data()), payload.size());
  }
  // Seals into out, which must hold kOverhead + size bytes; returns the datagram's length. For
  // senders that keep their datagrams in a buffer of their own (no allocation per datagram).
  std::size_t seal_into(MessageType type, std::uint64_t request_id, std::uint16_t chunk_index,
                        std::uint16_t chunk_count, const std::uint8_t* payload, std::size_t size,
                        std::uint8_t* out);
  std::uint64_t session() const { return session_; }
  std::uint32_t key_id() const { return key_.id(); }
  // Added to the wall clock for the timestamps (a robot sets it from the server's timestamps).
  void set_clock_offset_us(std::int64_t offset) { clock_offset_us_.store(offset); }
  std::int64_t clock_offset_us() const { return clock_offset_us_.load(); }

 private:
  RobotKey key_;
  std::uint64_t session_;
  std::mutex mutex_;
  std::uint64_t next_sequence_;
  std::atomic<std::int64_t> clock_offset_us_{0};
};

// Seals one datagram with the given header (its payload_length set from size; nothing else
// checked): encodes the header, encrypts payload under key's key for the header type's direction
// into out (kOverhead + size bytes). What Sealer does with its own session, sequence and clock;
// for worked examples with fixed values.
std::size_t seal_datagram(const RobotKey& key, Header header, const std::uint8_t* payload,
                          std::size_t size, std::uint8_t* out);

struct Datagram {
  Header header;
  std::string payload;    // decrypted
  std::uint32_t key = 0;  // index of the key on the opener's ring
};

struct OpenerOptions {
  std::size_t max_datagram = kDefaultMaxDatagram;
  FreshnessOptions freshness;
};

// Checks an incoming datagram in this order: size, magic, version, type, flags and reserved,
// length, request id, key id, tag (decryption), freshness (time, replay, sessions), chunk index.
// Returns the datagram or counts the reason and returns nothing. Not thread-safe.
class Opener {
 public:
  explicit Opener(const KeyRing& ring, OpenerOptions options = {});
  explicit Opener(const Key& key, OpenerOptions options = {})
      : Opener(KeyRing(RobotKey(key, "")), options) {}
  std::optional<Datagram> open(const std::uint8_t* data, std::size_t size, DropCounters& drops);
  // When the last open() refused an authentic datagram (stale, replay, session limit, chunk
  // index): the index of its key; otherwise -1. For counting refusals per robot.
  int last_refused_key() const { return last_refused_key_; }
  DropReason last_refused_reason() const { return last_refused_reason_; }
  const OpenerOptions& options() const { return options_; }
  const KeyRing& ring() const { return ring_; }

 private:
  KeyRing ring_;
  OpenerOptions options_;
  FreshnessGuard freshness_;
  int last_refused_key_ = -1;
  DropReason last_refused_reason_ = DropReason::stale;
};

// A random non-zero 64-bit session.
std::uint64_t random_session();
// A random non-zero 64-bit request id.
std::uint64_t random_request_id();

}  // namespace dlc::protocol
