#pragma once
// The attacker's UDP socket: sends attack datagrams to the server and records everything that
// comes back to it (which must be nothing).
#include <boost/asio.hpp>
#include <chrono>
#include <cstdint>
#include <string>

#include "dlc_security/attack_datagrams.hpp"

namespace dlc::security {

struct SniffCounts {
  std::uint64_t datagrams_sent = 0, bytes_sent = 0;
  std::uint64_t responses = 0, response_bytes = 0;  // datagrams that reached the attacker
};

class AttackSocket {
 public:
  // Binds an ephemeral port on the loopback (or any) address of the server's family; throws
  // std::runtime_error when host does not resolve.
  AttackSocket(const std::string& host, std::uint16_t port);
  // Sends every datagram of the attack, pausing 1 ms every pace_every datagrams so that a flood
  // does not overflow the server's socket buffer (then the kernel, not the server, drops).
  void send(const Attack& attack, std::size_t pace_every = 256);
  void send(const Bytes& datagram);
  // Receives for the given time, counting every datagram that arrives.
  void sniff(std::chrono::milliseconds duration);
  const SniffCounts& counts() const { return counts_; }
  std::uint16_t local_port() const { return socket_.local_endpoint().port(); }

 private:
  boost::asio::io_context io_;
  boost::asio::ip::udp::socket socket_;
  boost::asio::ip::udp::endpoint server_;
  SniffCounts counts_;
};

}  // namespace dlc::security
