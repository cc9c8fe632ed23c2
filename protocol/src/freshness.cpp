#include "dlc_protocol/freshness.hpp"

#include <algorithm>
#include <chrono>

namespace dlc::protocol {

std::int64_t wall_clock_us() {
  return std::chrono::duration_cast<std::chrono::microseconds>(
             std::chrono::system_clock::now().time_since_epoch())
      .count();
}

FreshnessGuard::FreshnessGuard(std::size_t keys, FreshnessOptions options)
    : options_(options), keys_(keys) {
  options_.max_sessions_per_key = std::max<std::size_t>(1, options_.max_sessions_per_key);
}

void FreshnessGuard::forget_stale(Sessions& s, std::int64_t now_us) {
  for (auto it = s.begin(); it != s.end();)
    it = it->second.newest_timestamp_us < now_us - options_.window_us ? s.erase(it) : ++it;
}

FreshnessGuard::Verdict FreshnessGuard::accept(std::size_t key, std::uint64_t session,
                                               std::uint64_t sequence, std::int64_t timestamp_us,
                                               std::int64_t now_us) {
  if (options_.check_time) {
    if (timestamp_us < now_us - options_.window_us || timestamp_us > now_us + options_.window_us ||
        timestamp_us < options_.not_before_us)
      return Verdict::stale;
  }
  if (sequence == 0) return Verdict::replay;
  Sessions& sessions = keys_.at(key);
  auto it = sessions.find(session);
  if (it == sessions.end()) {
    if (sessions.size() >= options_.max_sessions_per_key) {
      if (options_.check_time) {
        forget_stale(sessions, now_us);
        if (sessions.size() >= options_.max_sessions_per_key) return Verdict::session_limit;
      } else {
        sessions.erase(std::min_element(
            sessions.begin(), sessions.end(),
            [](const auto& a, const auto& b) { return a.second.last_use < b.second.last_use; }));
      }
    }
    it = sessions.emplace(session, Session{ReplayWindow(options_.replay_window), timestamp_us, 0})
             .first;
  }
  Session& s = it->second;
  if (!s.window.accept(sequence)) return Verdict::replay;
  s.newest_timestamp_us = std::max(s.newest_timestamp_us, timestamp_us);
  s.last_use = ++clock_;
  return Verdict::fresh;
}

}  // namespace dlc::protocol
