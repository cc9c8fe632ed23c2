#include "dlc_protocol/reassembler.hpp"

namespace dlc::protocol {

std::size_t Reassembler::slot_bytes(std::size_t chunk_count) {
  return chunk_count * sizeof(std::string) + (chunk_count + 7) / 8;
}

Reassembler::Reassembler(ReassemblerOptions options) : options_(options) {}

void Reassembler::erase(std::map<Key, Partial>::iterator it) {
  const std::size_t held = it->second.bytes + slot_bytes(it->second.chunk_count);
  bytes_ -= it->second.bytes;
  held_ -= held;
  const auto owner = per_key_.find(std::get<0>(it->first));
  owner->second.held -= held;
  if (--owner->second.messages == 0) per_key_.erase(owner);
  partials_.erase(it);
}

void Reassembler::expire(Clock::time_point now, DropCounters& drops) {
  for (auto it = partials_.begin(); it != partials_.end();) {
    if (now - it->second.last > options_.timeout) {
      auto dead = it++;
      erase(dead);
      drops.count(DropReason::evicted);
    } else {
      ++it;
    }
  }
}

std::size_t Reassembler::partial_messages(std::uint32_t key) const {
  const auto it = per_key_.find(key);
  return it == per_key_.end() ? 0 : it->second.messages;
}

std::size_t Reassembler::held_bytes(std::uint32_t key) const {
  const auto it = per_key_.find(key);
  return it == per_key_.end() ? 0 : it->second.held;
}

std::optional<Message> Reassembler::add(const Datagram& d, Clock::time_point now,
                                        DropCounters& drops) {
  const Header& h = d.header;
  if (h.chunk_count == 0 || h.chunk_index >= h.chunk_count) {
    drops.count(DropReason::bad_chunk_index);
    return std::nullopt;
  }
  if (d.payload.size() > options_.max_chunk_payload) {
    drops.count(DropReason::oversize);
    return std::nullopt;
  }
  if (std::size_t{h.chunk_count} * options_.max_chunk_payload >
          options_.max_message_bytes + options_.max_chunk_payload ||
      (h.chunk_count == 1 && d.payload.size() > options_.max_message_bytes)) {
    drops.count(DropReason::request_too_large);
    return std::nullopt;
  }
  if (h.chunk_count == 1) {  // the common small message: no partial state at all
    return Message{h.type, d.key, h.session, h.request_id, d.payload, d.payload.size() + kOverhead};
  }
  const Key key{d.key, h.session, static_cast<std::uint8_t>(h.type), h.request_id};
  auto it = partials_.find(key);
  if (it == partials_.end()) {
    // A new partial message holds a slot per chunk at once, whatever its chunks' payload.
    const std::size_t cost = slot_bytes(h.chunk_count) + d.payload.size();
    auto over_key = [&] {
      return partial_messages(d.key) >= options_.max_partial_messages_per_key ||
             held_bytes(d.key) + cost > options_.max_partial_bytes_per_key;
    };
    auto over_all = [&] {
      return partials_.size() >= options_.max_partial_messages ||
             held_ + cost > options_.max_partial_bytes;
    };
    if (over_key() || over_all()) expire(now, drops);
    if (over_all()) {
      drops.count(DropReason::memory_bound);
      return std::nullopt;
    }
    if (over_key()) {
      drops.count(DropReason::key_memory_bound);
      return std::nullopt;
    }
    held_ += slot_bytes(h.chunk_count);
    PerKey& owner = per_key_[d.key];
    ++owner.messages;
    owner.held += slot_bytes(h.chunk_count);
    Partial p;
    p.chunk_count = h.chunk_count;
    p.chunks.resize(h.chunk_count);
    p.have.assign(h.chunk_count, false);
    it = partials_.emplace(key, std::move(p)).first;
  } else {
    if (it->second.chunk_count != h.chunk_count) {
      drops.count(DropReason::inconsistent_chunk_count);
      return std::nullopt;
    }
    if (it->second.have[h.chunk_index]) {
      drops.count(DropReason::duplicate_chunk);
      return std::nullopt;
    }
    if (held_ + d.payload.size() > options_.max_partial_bytes) {
      drops.count(DropReason::memory_bound);
      return std::nullopt;
    }
    if (held_bytes(d.key) + d.payload.size() > options_.max_partial_bytes_per_key) {
      drops.count(DropReason::key_memory_bound);
      return std::nullopt;
    }
  }
  Partial& p = it->second;
  p.chunks[h.chunk_index] = d.payload;
  p.have[h.chunk_index] = true;
  p.bytes += d.payload.size();
  p.datagram_bytes += d.payload.size() + kOverhead;
  bytes_ += d.payload.size();
  held_ += d.payload.size();
  per_key_[d.key].held += d.payload.size();
  p.last = now;
  if (++p.received < p.chunk_count) return std::nullopt;

  Message m{h.type, d.key, h.session, h.request_id, {}, p.datagram_bytes};
  m.bytes.reserve(p.bytes);
  for (const std::string& c : p.chunks) m.bytes += c;
  erase(it);
  return m;
}

std::vector<std::uint16_t> Reassembler::missing(std::uint32_t key, std::uint64_t session,
                                                MessageType type, std::uint64_t request_id) const {
  std::vector<std::uint16_t> out;
  const auto it = partials_.find(Key{key, session, static_cast<std::uint8_t>(type), request_id});
  if (it == partials_.end()) return out;
  for (std::uint16_t i = 0; i < it->second.chunk_count; ++i)
    if (!it->second.have[i]) out.push_back(i);
  return out;
}

std::size_t Reassembler::received(std::uint32_t key, std::uint64_t session, MessageType type,
                                  std::uint64_t request_id) const {
  const auto it = partials_.find(Key{key, session, static_cast<std::uint8_t>(type), request_id});
  return it == partials_.end() ? 0 : it->second.received;
}

}  // namespace dlc::protocol
