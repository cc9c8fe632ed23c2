#pragma once
// Sends the chunks of one message on a UDP socket: seals them into one buffer that is reused from
// message to message (no allocation per datagram), kSendBatch at a time, and hands each batch to
// the kernel in one system call (sendmmsg on Linux; one sendto per datagram elsewhere). Sealing
// and sending alternate batch by batch, so the receiver verifies the first chunks while the later
// ones are still being sealed. A full socket send buffer is waited for (poll, bounded); what still
// cannot be sent is counted as failed, and the client re-requests it (ChunkAck).
#include <sys/socket.h>

#include <chrono>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dlc_protocol/framing.hpp"

namespace dlc::server {

constexpr std::size_t kSendBatch = 16;

struct SendResult {
  std::size_t sent = 0;    // datagrams the kernel accepted
  std::size_t bytes = 0;   // their bytes (header, payload and tag)
  std::size_t failed = 0;  // datagrams given up (socket error, or still no room after the wait)
};

class DatagramSender {
 public:
  // max_datagram: the largest datagram (header + payload + tag) that will be sealed.
  explicit DatagramSender(std::size_t max_datagram, std::chrono::milliseconds full_buffer_wait =
                                                        std::chrono::milliseconds(50));
  // Seals and sends chunks[i] for i in indices (every chunk when indices is null), as chunk i of
  // chunks.size(), to the socket address to. fd: a UDP socket, blocking or not.
  SendResult send(int fd, const sockaddr* to, socklen_t to_length, dlc::protocol::Sealer& sealer,
                  dlc::protocol::MessageType type, std::uint64_t request_id,
                  const std::vector<std::string>& chunks,
                  const std::vector<std::uint16_t>* indices = nullptr);

 private:
  // Sends datagrams [0, n) of the batch buffer, counting them in result.
  void flush(int fd, const sockaddr* to, socklen_t to_length, std::size_t n, SendResult* result);

  std::size_t slot_;  // bytes reserved per datagram in buffer_
  std::chrono::milliseconds full_buffer_wait_;
  std::vector<std::uint8_t> buffer_;  // kSendBatch slots
  std::vector<std::size_t> lengths_;
  bool stalled_ = false;  // the send buffer stayed full: the rest of the message is given up
};

}  // namespace dlc::server
