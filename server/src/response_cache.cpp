#include "dlc_server/response_cache.hpp"

namespace dlc::server {

ResponseCache::ResponseCache(std::size_t max_entries, std::size_t max_bytes,
                             std::chrono::seconds ttl)
    : max_entries_(max_entries), max_bytes_(max_bytes), ttl_(ttl) {}

void ResponseCache::erase(std::unordered_map<CacheKey, Slot, CacheKeyHash>::iterator it) {
  bytes_ -= it->second.response.bytes;
  lru_.erase(it->second.lru);
  map_.erase(it);
}

CachedResponse* ResponseCache::find(const CacheKey& key, Clock::time_point now) {
  const auto it = map_.find(key);
  if (it == map_.end()) return nullptr;
  if (now - it->second.response.stored > ttl_) {
    erase(it);
    return nullptr;
  }
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return &it->second.response;
}

void ResponseCache::put(const CacheKey& key, CachedResponse response, Clock::time_point now) {
  if (const auto old = map_.find(key); old != map_.end()) erase(old);
  response.bytes = 0;
  for (const auto& c : response.chunks) response.bytes += c.size();
  response.stored = now;
  if (max_entries_ == 0 || response.bytes > max_bytes_) return;
  while (!map_.empty() && (map_.size() >= max_entries_ || bytes_ + response.bytes > max_bytes_))
    erase(map_.find(lru_.back()));
  lru_.push_front(key);
  bytes_ += response.bytes;
  map_.emplace(key, Slot{std::move(response), lru_.begin()});
}

void ResponseCache::expire(Clock::time_point now) {
  while (!lru_.empty()) {
    // Oldest use is at the back, but age counts from storing: scan the whole map (it is small).
    bool erased = false;
    for (auto it = map_.begin(); it != map_.end(); ++it)
      if (now - it->second.response.stored > ttl_) {
        erase(it);
        erased = true;
        break;
      }
    if (!erased) break;
  }
}

}  // namespace dlc::server
