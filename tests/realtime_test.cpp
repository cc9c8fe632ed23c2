// dlc::protocol::set_realtime_priority and RealtimeScope: out-of-range priorities refused with a
// reason, the former scheduling restored when the scope ends, and a refusal (no CAP_SYS_NICE)
// reported rather than thrown.
#include "dlc_protocol/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <catch2/catch.hpp>

namespace {

int current_policy() {
  int policy = -1;
  sched_param p{};
  pthread_getschedparam(pthread_self(), &policy, &p);
  return policy;
}

}  // namespace

TEST_CASE("realtime: priorities outside 1..99 are refused, a scope restores the scheduling",
          "[protocol][realtime]") {
  CHECK(dlc::protocol::set_realtime_priority(0) == "SCHED_FIFO priority 0: must be within [1, 99]");
  CHECK_THAT(dlc::protocol::set_realtime_priority(100), Catch::Contains("must be within"));
  const int before = current_policy();
  {
    const dlc::protocol::RealtimeScope none(0);
    CHECK(none.error().empty());
    CHECK(current_policy() == before);
  }
  {
    const dlc::protocol::RealtimeScope scope(5);
    if (scope.error().empty()) {
      CHECK(current_policy() == SCHED_FIFO);
    } else {  // not permitted here: reported, and nothing changed
      CHECK_THAT(scope.error(), Catch::Contains("SCHED_FIFO priority 5: "));
      CHECK(current_policy() == before);
    }
  }
  CHECK(current_policy() == before);
}
