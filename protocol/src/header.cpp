#include "dlc_protocol/header.hpp"

namespace dlc::protocol {
namespace {

template <typename T>
void put(std::uint8_t*& p, T v) {
  for (int i = static_cast<int>(sizeof(T)) - 1; i >= 0; --i)
    *p++ = static_cast<std::uint8_t>(v >> (8 * i));
}

template <typename T>
T get(const std::uint8_t*& p) {
  T v = 0;
  for (std::size_t i = 0; i < sizeof(T); ++i) v = static_cast<T>((v << 8) | *p++);
  return v;
}

}  // namespace

bool is_known_type(std::uint8_t t) {
  return t >= 1 && t <= 5;
}

bool is_to_server(MessageType t) {
  return t == MessageType::plan_request || t == MessageType::chunk_ack ||
         t == MessageType::status_request;
}

const char* to_string(MessageType t) {
  switch (t) {
    case MessageType::plan_request:
      return "plan_request";
    case MessageType::plan_response:
      return "plan_response";
    case MessageType::chunk_ack:
      return "chunk_ack";
    case MessageType::status_request:
      return "status_request";
    case MessageType::status_response:
      return "status_response";
  }
  return "unknown";
}

void encode_header(const Header& h, std::uint8_t* out) {
  std::uint8_t* p = out;
  put<std::uint32_t>(p, h.magic);
  put<std::uint8_t>(p, h.version);
  put<std::uint8_t>(p, static_cast<std::uint8_t>(h.type));
  put<std::uint16_t>(p, h.flags);
  put<std::uint32_t>(p, h.key_id);
  put<std::uint64_t>(p, h.session);
  put<std::uint64_t>(p, h.sequence);
  put<std::uint64_t>(p, h.timestamp_us);
  put<std::uint64_t>(p, h.request_id);
  put<std::uint16_t>(p, h.chunk_index);
  put<std::uint16_t>(p, h.chunk_count);
  put<std::uint16_t>(p, h.payload_length);
  put<std::uint16_t>(p, h.reserved);
}

Header decode_header(const std::uint8_t* in) {
  const std::uint8_t* p = in;
  Header h;
  h.magic = get<std::uint32_t>(p);
  h.version = get<std::uint8_t>(p);
  h.type = static_cast<MessageType>(get<std::uint8_t>(p));
  h.flags = get<std::uint16_t>(p);
  h.key_id = get<std::uint32_t>(p);
  h.session = get<std::uint64_t>(p);
  h.sequence = get<std::uint64_t>(p);
  h.timestamp_us = get<std::uint64_t>(p);
  h.request_id = get<std::uint64_t>(p);
  h.chunk_index = get<std::uint16_t>(p);
  h.chunk_count = get<std::uint16_t>(p);
  h.payload_length = get<std::uint16_t>(p);
  h.reserved = get<std::uint16_t>(p);
  return h;
}

}  // namespace dlc::protocol
