#pragma once
// What the fault proxy did to the datagrams of one direction.
#include <atomic>
#include <cstdint>
#include <string>

namespace dlc::fault {

struct DirectionCounts {
  std::uint64_t received = 0;    // datagrams that reached the proxy
  std::uint64_t forwarded = 0;   // datagrams sent on (copies included)
  std::uint64_t dropped = 0;     // lost on purpose
  std::uint64_t duplicated = 0;  // extra copies sent
  std::uint64_t reordered = 0;   // held back so that later ones overtake them
  std::uint64_t corrupted = 0;   // one bit flipped
  std::uint64_t delayed = 0;     // sent after a delay (reordered ones included)
  std::uint64_t bytes_received = 0;
  std::uint64_t bytes_forwarded = 0;
  std::uint64_t send_errors = 0;  // the socket refused a send
};

struct ProxyCounts {
  DirectionCounts to_server, to_client;
  std::uint64_t clients = 0;          // client endpoints seen
  std::uint64_t refused_clients = 0;  // datagrams from a client beyond the client limit
};

// "received 120, forwarded 118, dropped 24, duplicated 12, ..." on one line.
std::string describe(const DirectionCounts& c);

// Atomic counters updated by the proxy's I/O thread and read from any thread.
class DirectionCounters {
 public:
  std::atomic<std::uint64_t> received{0}, forwarded{0}, dropped{0}, duplicated{0}, reordered{0},
      corrupted{0}, delayed{0}, bytes_received{0}, bytes_forwarded{0}, send_errors{0};
  DirectionCounts snapshot() const;
};

}  // namespace dlc::fault
