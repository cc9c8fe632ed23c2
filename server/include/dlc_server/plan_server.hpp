#pragma once
// The UDP plan server: one I/O thread (Asio) receives, authenticates, reassembles and answers;
// plan requests go to a SolverPool; responses are cached by request id and chunks re-sent on
// request. Nothing is ever sent to a datagram that failed authentication.
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <string>
#include <thread>
#include <unordered_map>

#include "dlc.pb.h"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "dlc_server/datagram_sender.hpp"
#include "dlc_server/metrics.hpp"
#include "dlc_server/planner_solver.hpp"
#include "dlc_server/response_cache.hpp"
#include "dlc_server/server_config.hpp"
#include "dlc_server/solver_pool.hpp"

namespace dlc::server {

constexpr const char* kServerVersion = "dlc_server 0.1.0 (protocol dlc.v1)";
// Asked for the socket's send and receive buffers: room for a burst of several whole plans
// (a plan is ~100-160 datagrams of 1400 bytes).
constexpr int kSocketBufferBytes = 4 << 20;

class PlanServer {
 public:
  // Binds the socket (throws std::runtime_error naming the address on failure) and starts the
  // solver threads. Call run() or start() to serve. check (optional) refuses bad requests before
  // they are queued.
  PlanServer(const ServerConfig& config, const dlc::protocol::Key& key, SolveFn solve,
             CheckFn check = {});
  ~PlanServer();
  PlanServer(const PlanServer&) = delete;
  PlanServer& operator=(const PlanServer&) = delete;

  std::uint16_t port() const;
  // The socket buffer sizes the kernel granted (bytes, as getsockopt reports them: on Linux twice
  // the usable payload room) for the kSocketBufferBytes asked for; the kernel caps them at
  // net.core.rmem_max / net.core.wmem_max.
  struct SocketBuffers {
    std::size_t receive = 0, send = 0;
  };
  SocketBuffers socket_buffers() const;
  // Serves on the calling thread until stop() or SIGINT/SIGTERM (when handle_signals).
  void run(bool handle_signals);
  // Serves on a background I/O thread.
  void start();
  // Stops serving, drops queued requests, waits for running solves; idempotent.
  void stop();
  dlc::v1::StatusResponse status() const;
  const Metrics& metrics() const { return metrics_; }

 private:
  using udp = boost::asio::ip::udp;
  using Clock = std::chrono::steady_clock;
  struct InFlight {
    udp::endpoint client;
    std::uint64_t request_hash;
    Clock::time_point arrival;
  };

  void receive();
  void on_datagram(std::size_t n);
  void on_message(const dlc::protocol::Message& m, const udp::endpoint& from);
  void on_plan_request(const dlc::protocol::Message& m, const udp::endpoint& from);
  void on_chunk_ack(const dlc::protocol::Message& m, const udp::endpoint& from);
  void on_status_request(const dlc::protocol::Message& m, const udp::endpoint& from);
  void finish(std::uint64_t request_id, dlc::v1::PlanResponse response);
  void reply(const udp::endpoint& to, std::uint64_t request_id, dlc::v1::PlanResponse response,
             Clock::time_point arrival, bool cache, std::uint64_t request_hash);
  // Seals and sends chunks (those of indices, or all), counting the datagrams sent.
  void send_chunks(const udp::endpoint& to, dlc::protocol::MessageType type,
                   std::uint64_t request_id, const std::vector<std::string>& chunks,
                   const std::vector<std::uint16_t>* indices = nullptr);
  void tick();

  ServerConfig config_;
  SolveFn solve_;
  CheckFn check_;
  boost::asio::io_context io_;
  udp::socket socket_;
  boost::asio::steady_timer timer_;
  std::unique_ptr<boost::asio::signal_set> signals_;
  dlc::protocol::Sealer sealer_;
  dlc::protocol::Opener opener_;
  dlc::protocol::Reassembler reassembler_;
  ResponseCache cache_;
  std::unordered_map<std::uint64_t, InFlight> in_flight_;
  Metrics metrics_;
  // Recent solve time (ms, exponentially weighted over the last ~8 solves; 0 before the first):
  // a request whose deadline would pass in the queue ahead of it is answered busy at once.
  std::atomic<double> recent_solve_ms_{0.0};
  SolverPool pool_;
  DatagramSender sender_;
  std::vector<std::uint8_t> buffer_;
  udp::endpoint from_;
  std::thread io_thread_;
  Clock::time_point started_;
  bool stopped_ = false;
};

}  // namespace dlc::server
