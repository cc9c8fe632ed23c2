#include "dlc_protocol/replay_window.hpp"

#include <algorithm>

namespace dlc::protocol {

ReplayWindow::ReplayWindow(std::size_t size) : bits_(std::max<std::size_t>(1, (size + 63) / 64)) {}

bool ReplayWindow::test(std::uint64_t seq) const {
  const std::uint64_t b = seq % size();
  return (bits_[b / 64] >> (b % 64)) & 1u;
}
void ReplayWindow::set(std::uint64_t seq) {
  const std::uint64_t b = seq % size();
  bits_[b / 64] |= std::uint64_t{1} << (b % 64);
}
void ReplayWindow::clear(std::uint64_t seq) {
  const std::uint64_t b = seq % size();
  bits_[b / 64] &= ~(std::uint64_t{1} << (b % 64));
}

bool ReplayWindow::would_accept(std::uint64_t seq) const {
  if (seq == 0) return false;  // sequences start at 1
  if (seq > highest_) return true;
  if (highest_ - seq >= size()) return false;  // older than the window
  return !test(seq);
}

bool ReplayWindow::accept(std::uint64_t seq) {
  if (!would_accept(seq)) return false;
  if (seq > highest_) {
    const std::uint64_t shift = seq - highest_;
    if (shift >= size()) {
      std::fill(bits_.begin(), bits_.end(), 0);
    } else {
      // Counted by the shift: "s <= seq" never ends when seq is the largest sequence.
      for (std::uint64_t k = 1; k <= shift; ++k) clear(highest_ + k);
    }
    highest_ = seq;
  }
  set(seq);
  return true;
}

ReplayGuard::ReplayGuard(std::size_t window, std::size_t max_senders)
    : window_size_(window), max_senders_(std::max<std::size_t>(1, max_senders)) {}

bool ReplayGuard::would_accept(std::uint32_t sender, std::uint64_t sequence) const {
  const auto it = windows_.find(sender);
  if (it == windows_.end()) return sequence != 0;
  return it->second.window.would_accept(sequence);
}

bool ReplayGuard::accept(std::uint32_t sender, std::uint64_t sequence) {
  auto it = windows_.find(sender);
  if (it == windows_.end()) {
    if (sequence == 0) return false;
    if (windows_.size() >= max_senders_) {
      auto oldest = std::min_element(
          windows_.begin(), windows_.end(),
          [](const auto& a, const auto& b) { return a.second.last_use < b.second.last_use; });
      windows_.erase(oldest);
    }
    it = windows_.emplace(sender, Entry{ReplayWindow(window_size_), 0}).first;
  }
  it->second.last_use = ++clock_;
  return it->second.window.accept(sequence);
}

}  // namespace dlc::protocol
