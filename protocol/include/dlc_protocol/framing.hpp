#pragma once
// Sealing (header + payload + tag) and opening (checks, tag, replay) of single datagrams.
#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "dlc_protocol/auth.hpp"
#include "dlc_protocol/drop_counters.hpp"
#include "dlc_protocol/header.hpp"
#include "dlc_protocol/replay_window.hpp"

namespace dlc::protocol {

using Bytes = std::vector<std::uint8_t>;

// Builds authenticated datagrams for one sender id; sequences count up from first_sequence.
// Thread-safe.
class Sealer {
 public:
  Sealer(const Key& key, std::uint32_t sender_id, std::uint64_t first_sequence = 1);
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
  std::uint32_t sender_id() const { return sender_id_; }

 private:
  TagKey key_;
  std::uint32_t sender_id_;
  std::mutex mutex_;
  std::uint64_t next_sequence_;
};

struct Datagram {
  Header header;
  std::string payload;
};

struct OpenerOptions {
  std::size_t max_datagram = kDefaultMaxDatagram;
  std::size_t replay_window = 1024;
  std::size_t max_senders = 4096;
};

// Checks an incoming datagram in this order: size, magic, version, type, length, tag, replay,
// chunk index. Returns the datagram or counts the reason and returns nothing. Not thread-safe.
class Opener {
 public:
  explicit Opener(const Key& key, OpenerOptions options = {});
  std::optional<Datagram> open(const std::uint8_t* data, std::size_t size, DropCounters& drops);
  const OpenerOptions& options() const { return options_; }

 private:
  TagKey key_;
  OpenerOptions options_;
  ReplayGuard replay_;
};

// A random non-zero 32-bit sender id.
std::uint32_t random_sender_id();
// A random non-zero 64-bit request id.
std::uint64_t random_request_id();

}  // namespace dlc::protocol
