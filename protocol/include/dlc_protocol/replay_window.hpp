#pragma once
// Anti-replay: a sliding window over each sender's sequence numbers (as IPsec/DTLS). A sequence
// is accepted once: newer than the highest seen (the window slides), or inside the window and not
// yet seen. Anything older than the window is refused.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

namespace dlc::protocol {

class ReplayWindow {
 public:
  explicit ReplayWindow(std::size_t size = 1024);  // bits, rounded up to a multiple of 64
  // True when sequence is new (and records it); false for a replay or a too-old sequence.
  bool accept(std::uint64_t sequence);
  // True when accept() would succeed, without recording.
  bool would_accept(std::uint64_t sequence) const;
  std::uint64_t highest() const { return highest_; }
  std::size_t size() const { return bits_.size() * 64; }

 private:
  bool test(std::uint64_t seq) const;
  void set(std::uint64_t seq);
  void clear(std::uint64_t seq);
  std::vector<std::uint64_t> bits_;  // bit (seq mod size) for seq in (highest - size, highest]
  std::uint64_t highest_ = 0;        // 0 = nothing seen yet; sequences start at 1
};

// One window per sender id, at most max_senders of them (the least recently active is forgotten).
class ReplayGuard {
 public:
  explicit ReplayGuard(std::size_t window = 1024, std::size_t max_senders = 4096);
  bool would_accept(std::uint32_t sender, std::uint64_t sequence) const;
  bool accept(std::uint32_t sender, std::uint64_t sequence);
  std::size_t senders() const { return windows_.size(); }

 private:
  struct Entry {
    ReplayWindow window;
    std::uint64_t last_use;
  };
  std::size_t window_size_, max_senders_;
  std::uint64_t clock_ = 0;
  std::unordered_map<std::uint32_t, Entry> windows_;
};

}  // namespace dlc::protocol
