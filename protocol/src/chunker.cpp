#include "dlc_protocol/chunker.hpp"

#include <stdexcept>

namespace dlc::protocol {

std::size_t max_chunk_payload(std::size_t max_datagram) {
  if (max_datagram < kMinDatagram)
    throw std::invalid_argument("max datagram size " + std::to_string(max_datagram) +
                                " is below the minimum " + std::to_string(kMinDatagram));
  const std::size_t p = max_datagram - kOverhead;
  return p > 0xFFFF ? 0xFFFF : p;
}

std::vector<std::string> split_message(const std::string& message, std::size_t max_datagram) {
  const std::size_t per = max_chunk_payload(max_datagram);
  const std::size_t count = message.empty() ? 1 : (message.size() + per - 1) / per;
  if (count > 0xFFFF)
    throw std::invalid_argument("message of " + std::to_string(message.size()) +
                                " bytes needs more than 65535 chunks");
  std::vector<std::string> chunks;
  chunks.reserve(count);
  for (std::size_t i = 0; i < count; ++i) chunks.push_back(message.substr(i * per, per));
  return chunks;
}

std::vector<Bytes> chunk_message(Sealer& sealer, MessageType type, std::uint64_t request_id,
                                 const std::string& message, std::size_t max_datagram) {
  const std::vector<std::string> parts = split_message(message, max_datagram);
  std::vector<Bytes> out;
  out.reserve(parts.size());
  const auto count = static_cast<std::uint16_t>(parts.size());
  for (std::size_t i = 0; i < parts.size(); ++i)
    out.push_back(sealer.seal(type, request_id, static_cast<std::uint16_t>(i), count, parts[i]));
  return out;
}

}  // namespace dlc::protocol
