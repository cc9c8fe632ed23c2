#pragma once
// Real-time scheduling for the threads that move datagrams (the server's I/O thread, the robot
// client's receiving thread): on a loaded machine a thread woken by a datagram otherwise waits for
// a time slice, milliseconds, before it runs.
#include <string>

namespace dlc::protocol {

// Puts the calling thread under SCHED_FIFO at priority (1 .. 99). Empty on success, otherwise why
// not (the caller keeps its normal scheduling); it needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at
// least priority (e.g. "@dlc - rtprio 20" in /etc/security/limits.conf).
std::string set_realtime_priority(int priority);

// set_realtime_priority for the scope's lifetime: the thread's former scheduling is restored at
// its end. priority 0 does nothing.
class RealtimeScope {
 public:
  explicit RealtimeScope(int priority);
  ~RealtimeScope();
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;
  // Why the priority could not be set (empty when it was, or when none was asked for).
  const std::string& error() const { return error_; }

 private:
  bool changed_ = false;
  int policy_ = 0;
  int former_priority_ = 0;
  std::string error_;
};

}  // namespace dlc::protocol
