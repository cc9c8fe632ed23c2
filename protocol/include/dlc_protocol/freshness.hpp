#pragma once
// Freshness of authentic datagrams (proto/README.md, "Freshness"): every datagram carries its
// sender's wall-clock time, and a receiver that checks time accepts it only within window of its
// own clock and not before not_before (the server's start: nothing captured before a restart is
// fresh after it). Inside that window each (key, session) has a replay window over its sequences,
// kept until every timestamp it accepted has left the time window, so a replay is refused either
// as a replay or as stale, whatever the delay. Sessions per key are bounded: a key that opens more
// than max_sessions_per_key sessions within the window is refused new ones (only its holder can
// open them, so it cannot crowd out another key). A receiver that does not check time (the robot:
// its answers are bound to a fresh random request id) forgets its least recently used session
// when full. Not thread-safe.
#include <cstddef>
#include <cstdint>
#include <unordered_map>
#include <vector>

#include "dlc_protocol/replay_window.hpp"

namespace dlc::protocol {

// Microseconds since the Unix epoch, from the system clock.
std::int64_t wall_clock_us();

struct FreshnessOptions {
  bool check_time = true;
  std::int64_t window_us = 10'000'000;  // accepted clock difference, either way
  std::int64_t not_before_us = 0;       // older timestamps are stale (0: no floor)
  std::size_t replay_window = 1024;     // sequences per session
  std::size_t max_sessions_per_key = 1024;
};

class FreshnessGuard {
 public:
  enum class Verdict { fresh, stale, replay, session_limit };
  FreshnessGuard(std::size_t keys, FreshnessOptions options);
  // Decides on one authentic datagram and, when fresh, records it.
  Verdict accept(std::size_t key, std::uint64_t session, std::uint64_t sequence,
                 std::int64_t timestamp_us, std::int64_t now_us);
  std::size_t sessions(std::size_t key) const { return keys_.at(key).size(); }
  const FreshnessOptions& options() const { return options_; }

 private:
  struct Session {
    ReplayWindow window;
    std::int64_t newest_timestamp_us;
    std::uint64_t last_use;
  };
  using Sessions = std::unordered_map<std::uint64_t, Session>;
  // Forgets the sessions of a key whose every accepted datagram is now stale.
  void forget_stale(Sessions& s, std::int64_t now_us);

  FreshnessOptions options_;
  std::vector<Sessions> keys_;
  std::uint64_t clock_ = 0;
};

}  // namespace dlc::protocol
