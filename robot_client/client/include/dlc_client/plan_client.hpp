#pragma once
// The robot side of the dlc.v2 protocol: sends a request sealed with the robot's key,
// reassembles the chunked response, re-requests missing chunks and retries with backoff
// (proto/README.md, "Retransmission"). Its timestamps follow the server's clock: every answer
// sets the clock offset the next datagrams are stamped with.
// One request at a time per PlanClient; use one client per thread.
#include <boost/asio.hpp>
#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dlc.pb.h"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/reassembler.hpp"

namespace dlc::client {

// Datagrams taken from the socket per system call.
constexpr std::size_t kReceiveBatch = 64;
// Asked for the socket's receive buffer: room for several whole plans (~100-160 datagrams each).
constexpr int kReceiveBufferBytes = 4 << 20;

struct ClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 7600;
  dlc::protocol::Key key{};
  std::size_t max_datagram = dlc::protocol::kDefaultMaxDatagram;
  std::chrono::milliseconds first_retry{250};  // resend the request when nothing came back
  // Backoff cap. 1 s: the retries during a solve within the default 2 s deadline are those of
  // any longer cap (250, 750, 1750 ms), and after it a lost request is sent again every second,
  // so a run of lost request datagrams does not use up the overall timeout.
  std::chrono::milliseconds max_retry{1000};
  std::chrono::milliseconds chunk_gap{50};   // silence that triggers a ChunkAck for missing ones
  std::chrono::milliseconds timeout{10000};  // overall, per request
  // SCHED_FIFO priority (1..99) of the calling thread while it waits for and receives an answer
  // (restored after each exchange); 0 = normal scheduling. Refused without CAP_SYS_NICE or an
  // rtprio limit: the exchange then runs at normal scheduling and realtime_error() says why.
  int realtime_priority = 0;
};

struct Exchange {
  bool complete = false;  // an authentic, complete response arrived
  bool timed_out = false;
  std::string error;          // why not complete
  double latency_ms = 0;      // first send -> response complete
  double first_chunk_ms = 0;  // first send -> first chunk of the answer received and verified
  int attempts = 0;           // request datagrams sent (1 + retries)
  int busy_answers = 0;       // STATUS_BUSY answers retried
  int ack_requests = 0;       // ChunkAcks sent for missing chunks
  std::size_t chunks_requested = 0;
  std::size_t chunks = 0;  // chunk count of the response
  std::size_t bytes = 0;   // size of the reassembled response message
};

struct PlanExchange : Exchange {
  // The trajectory as samples: a compact one (TRAJECTORY_ENCODING_COMPACT_V1) is expanded on
  // arrival; one that does not decode is left compact, for verify_response to refuse.
  dlc::v1::PlanResponse response;
  bool compact = false;  // the trajectory arrived compact
};

struct StatusExchange : Exchange {
  dlc::v1::StatusResponse response;
};

class PlanClient {
 public:
  // Resolves host (throws std::runtime_error when it cannot) and opens a socket.
  explicit PlanClient(const ClientOptions& options);
  // Sends request (a zero request_id is replaced by a random one) and waits for its response.
  // STATUS_BUSY answers are retried until the timeout; every other status is returned.
  PlanExchange plan(dlc::v1::PlanRequest request);
  StatusExchange status();
  const dlc::protocol::DropCounters& drops() const { return drops_; }
  // The socket receive buffer the kernel granted (bytes, as getsockopt reports it) for the
  // kReceiveBufferBytes asked; capped by net.core.rmem_max. A whole plan arrives as one burst.
  std::size_t receive_buffer_bytes() const;
  std::uint64_t session() const { return sealer_.session(); }
  std::uint32_t key_id() const { return sealer_.key_id(); }
  // Server clock minus this machine's, as learnt from the last answer (0 before the first).
  std::int64_t clock_offset_us() const { return sealer_.clock_offset_us(); }
  // Why options.realtime_priority could not be had (empty when it could, or when it is 0).
  const std::string& realtime_error() const { return realtime_error_; }

 private:
  using Clock = std::chrono::steady_clock;
  using udp = boost::asio::ip::udp;
  // Request/response loop shared by plan() and status(); returns the reassembled bytes.
  std::optional<std::string> exchange(dlc::protocol::MessageType type, std::uint64_t id,
                                      const std::string& request,
                                      dlc::protocol::MessageType reply_type, Exchange* stats,
                                      bool retry_busy);
  void send(dlc::protocol::MessageType type, std::uint64_t id, const std::string& message);
  // The next datagram (pointer into the batch buffer, valid until the next call) or nothing when
  // none arrived before until. Drains the socket kReceiveBatch datagrams per system call
  // (recvmmsg on Linux) and sleeps in poll() only when it is empty.
  std::optional<std::pair<const std::uint8_t*, std::size_t>> next_datagram(Clock::time_point until);
  // Moves what the socket holds into the batch buffer without waiting; false when it was empty.
  bool drain_socket();

  ClientOptions options_;
  boost::asio::io_context io_;
  udp::socket socket_;
  udp::endpoint server_;
  dlc::protocol::Sealer sealer_;
  dlc::protocol::Opener opener_;
  dlc::protocol::DropCounters drops_;
  std::size_t slot_;                 // bytes per datagram in batch_
  std::vector<std::uint8_t> batch_;  // kReceiveBatch datagrams received in one call
  std::vector<std::size_t> batch_lengths_;
  std::size_t batch_count_ = 0, batch_next_ = 0;
  std::string realtime_error_;
};

}  // namespace dlc::client
