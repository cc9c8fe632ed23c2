#pragma once
// Splits a serialized message into chunk payloads that fit one datagram each.
#include <cstddef>
#include <string>
#include <vector>

#include "dlc_protocol/framing.hpp"

namespace dlc::protocol {

// Largest payload of a datagram of at most max_datagram bytes (max_datagram - header - tag).
std::size_t max_chunk_payload(std::size_t max_datagram);

// Chunk payloads of message, in order; at least one (an empty message is one empty chunk).
// Throws std::invalid_argument when max_datagram < kMinDatagram or more than 65535 chunks result.
std::vector<std::string> split_message(const std::string& message,
                                       std::size_t max_datagram = kDefaultMaxDatagram);

// split_message, then seal every chunk.
std::vector<Bytes> chunk_message(Sealer& sealer, MessageType type, std::uint64_t request_id,
                                 const std::string& message,
                                 std::size_t max_datagram = kDefaultMaxDatagram);

}  // namespace dlc::protocol
