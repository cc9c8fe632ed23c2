#pragma once
// Responses by request id, so retries are answered without solving again and lost chunks can be
// re-sent. Bounded by entries, bytes and age (least recently used goes first). Not thread-safe.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <list>
#include <string>
#include <unordered_map>
#include <vector>

namespace dlc::server {

struct CachedResponse {
  std::uint64_t request_hash = 0;   // of the request bytes, to catch reused request ids
  std::vector<std::string> chunks;  // chunk payloads of the serialized PlanResponse
  std::size_t bytes = 0;
  std::chrono::steady_clock::time_point stored;
};

class ResponseCache {
 public:
  using Clock = std::chrono::steady_clock;
  ResponseCache(std::size_t max_entries, std::size_t max_bytes, std::chrono::seconds ttl);
  // nullptr when absent or expired; a hit becomes the most recently used.
  const CachedResponse* find(std::uint64_t request_id, Clock::time_point now);
  void put(std::uint64_t request_id, CachedResponse response, Clock::time_point now);
  void expire(Clock::time_point now);
  std::size_t size() const { return map_.size(); }
  std::size_t bytes() const { return bytes_; }

 private:
  struct Slot {
    CachedResponse response;
    std::list<std::uint64_t>::iterator lru;
  };
  void erase(std::unordered_map<std::uint64_t, Slot>::iterator it);
  std::size_t max_entries_, max_bytes_;
  std::chrono::seconds ttl_;
  std::size_t bytes_ = 0;
  std::list<std::uint64_t> lru_;  // front = most recent
  std::unordered_map<std::uint64_t, Slot> map_;
};

}  // namespace dlc::server
