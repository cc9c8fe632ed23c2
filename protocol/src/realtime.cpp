#include "dlc_protocol/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <cstring>

namespace dlc::protocol {

std::string set_realtime_priority(int priority) {
  const std::string what = "SCHED_FIFO priority " + std::to_string(priority);
  if (priority < 1 || priority > 99) return what + ": must be within [1, 99]";
#ifdef __linux__
  sched_param p{};
  p.sched_priority = priority;
  if (const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &p); rc != 0)
    return what + ": " + std::strerror(rc) +
           " (needs CAP_SYS_NICE or an RLIMIT_RTPRIO of at least " + std::to_string(priority) + ")";
  return "";
#else
  return what + ": not supported on this system";
#endif
}

RealtimeScope::RealtimeScope(int priority) {
  if (priority == 0) return;
#ifdef __linux__
  sched_param former{};
  if (pthread_getschedparam(pthread_self(), &policy_, &former) != 0) {
    error_ = "cannot read the thread's scheduling";
    return;
  }
  former_priority_ = former.sched_priority;
#endif
  error_ = set_realtime_priority(priority);
  changed_ = error_.empty();
}

RealtimeScope::~RealtimeScope() {
#ifdef __linux__
  if (!changed_) return;
  sched_param p{};
  p.sched_priority = former_priority_;
  pthread_setschedparam(pthread_self(), policy_, &p);
#endif
}

}  // namespace dlc::protocol
