#include "dlc_fault/fault_counters.hpp"

#include <cstdio>

namespace dlc::fault {

DirectionCounts DirectionCounters::snapshot() const {
  DirectionCounts c;
  c.received = received;
  c.forwarded = forwarded;
  c.dropped = dropped;
  c.duplicated = duplicated;
  c.reordered = reordered;
  c.corrupted = corrupted;
  c.delayed = delayed;
  c.bytes_received = bytes_received;
  c.bytes_forwarded = bytes_forwarded;
  c.send_errors = send_errors;
  return c;
}

std::string describe(const DirectionCounts& c) {
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "received %llu (%llu B), forwarded %llu (%llu B), dropped %llu, duplicated %llu, "
                "reordered %llu, corrupted %llu, delayed %llu, send errors %llu",
                (unsigned long long)c.received, (unsigned long long)c.bytes_received,
                (unsigned long long)c.forwarded, (unsigned long long)c.bytes_forwarded,
                (unsigned long long)c.dropped, (unsigned long long)c.duplicated,
                (unsigned long long)c.reordered, (unsigned long long)c.corrupted,
                (unsigned long long)c.delayed, (unsigned long long)c.send_errors);
  return buf;
}

}  // namespace dlc::fault
