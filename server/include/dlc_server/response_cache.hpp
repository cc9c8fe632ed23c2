#pragma once
// Responses by robot key and request id, so retries are answered without solving again and lost
// chunks can be re-sent, to the robot that asked only (its address, its key) and within the
// request's send budget. Bounded by entries, bytes and age (least recently used goes first). Not
// thread-safe.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <functional>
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
  std::string requester;         // address of the request ("address:port")
  std::size_t budget_bytes = 0;  // datagram bytes the server may still send for the request
  bool complete = false;         // the robot acknowledged the whole response
};

struct CacheKey {
  std::uint32_t key = 0;  // robot key index
  std::uint64_t request_id = 0;
  bool operator==(const CacheKey& o) const { return key == o.key && request_id == o.request_id; }
};
struct CacheKeyHash {
  std::size_t operator()(const CacheKey& k) const {
    return std::hash<std::uint64_t>{}(k.request_id ^
                                      (std::uint64_t{k.key} * 0x9E3779B97F4A7C15ull));
  }
};

class ResponseCache {
 public:
  using Clock = std::chrono::steady_clock;
  ResponseCache(std::size_t max_entries, std::size_t max_bytes, std::chrono::seconds ttl);
  // nullptr when absent or expired; a hit becomes the most recently used.
  CachedResponse* find(const CacheKey& key, Clock::time_point now);
  void put(const CacheKey& key, CachedResponse response, Clock::time_point now);
  void expire(Clock::time_point now);
  std::size_t size() const { return map_.size(); }
  std::size_t bytes() const { return bytes_; }

 private:
  struct Slot {
    CachedResponse response;
    std::list<CacheKey>::iterator lru;
  };
  void erase(std::unordered_map<CacheKey, Slot, CacheKeyHash>::iterator it);
  std::size_t max_entries_, max_bytes_;
  std::chrono::seconds ttl_;
  std::size_t bytes_ = 0;
  std::list<CacheKey> lru_;  // front = most recent
  std::unordered_map<CacheKey, Slot, CacheKeyHash> map_;
};

}  // namespace dlc::server
