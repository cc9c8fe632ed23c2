#pragma once
// The UDP plan server (protocol dlc.v2): one I/O thread (Asio) receives, decrypts, checks
// freshness, reassembles and answers; plan requests go to a SolverPool; responses are cached by
// robot key and request id, and chunks re-sent to the robot that asked, within a send budget of
// kSendBudgetFactor times the response. Nothing is ever sent to a datagram that failed
// authentication or freshness. Every robot key has its own sealer (answers are sealed with the
// asking robot's key), counters and bounds (partial messages, bytes held, solves in progress).
#include <atomic>
#include <boost/asio.hpp>
#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "dlc.pb.h"
#include "dlc_protocol/framing.hpp"
#include "dlc_protocol/reassembler.hpp"
#include "dlc_protocol/robot_key.hpp"
#include "dlc_server/datagram_sender.hpp"
#include "dlc_server/metrics.hpp"
#include "dlc_server/planner_solver.hpp"
#include "dlc_server/response_cache.hpp"
#include "dlc_server/server_config.hpp"
#include "dlc_server/solver_pool.hpp"

namespace dlc::server {

constexpr const char* kServerVersion = "dlc_server 0.2.0 (protocol dlc.v2)";
// The server sends for one plan request at most this many times the bytes of its response's
// datagrams (the first answer, answers to retries and re-sent chunks together).
constexpr std::size_t kSendBudgetFactor = 6;
// A status answer is at most this many times the bytes of the status request's datagrams.
constexpr std::size_t kStatusAnswerFactor = 4;
// Chunk indices a ChunkAck may name (more are ignored, after removing duplicates).
constexpr std::size_t kMaxMissingPerAck = 400;
// dlc.v1 senders (sender ids) answered with the migration error, at most, per server run.
constexpr std::size_t kMaxLegacyAnswers = 4096;
// Asked for the socket's send and receive buffers: room for a burst of several whole plans
// (a plan is ~100-160 datagrams of 1400 bytes).
constexpr int kSocketBufferBytes = 4 << 20;

class PlanServer {
 public:
  // Binds the socket (throws std::runtime_error naming the address on failure) and starts the
  // solver threads. Call run() or start() to serve. prepare (optional) parses and validates each
  // request once, before it is queued: a bad one is refused at once, a good one goes to the solver
  // prepared.
  PlanServer(const ServerConfig& config, const dlc::protocol::KeyRing& keys, SolveFn solve,
             PrepareFn prepare = {});
  // One robot's key (named "robot").
  PlanServer(const ServerConfig& config, const dlc::protocol::Key& key, SolveFn solve,
             PrepareFn prepare = {});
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
  // The robot description every status answer carries (StatusResponse.robot); none by default.
  // Call before run() / start().
  void set_robot(const dlc::v1::RobotLimits& robot) { robot_ = robot; }
  const Metrics& metrics() const { return metrics_; }

 private:
  using udp = boost::asio::ip::udp;
  using Clock = std::chrono::steady_clock;
  struct InFlight {
    udp::endpoint client;
    std::uint64_t request_hash;
    Clock::time_point arrival;
  };
  struct Robot {
    dlc::protocol::Sealer sealer;  // the server's session, under this robot's key
    std::size_t solves = 0;        // requests queued or solving
  };

  void receive();
  void on_datagram(std::size_t n);
  void on_legacy_datagram(std::size_t n);
  void on_message(const dlc::protocol::Message& m, const udp::endpoint& from);
  void on_plan_request(const dlc::protocol::Message& m, const udp::endpoint& from);
  void on_chunk_ack(const dlc::protocol::Message& m, const udp::endpoint& from);
  void on_status_request(const dlc::protocol::Message& m, const udp::endpoint& from);
  void finish(CacheKey key, dlc::v1::PlanResponse response);
  void reply(const udp::endpoint& to, CacheKey key, dlc::v1::PlanResponse response,
             Clock::time_point arrival, bool cache, std::uint64_t request_hash);
  // Seals (with the robot's key) and sends chunks (those of indices, or all), counting the
  // datagrams sent; returns the bytes sent.
  std::size_t send_chunks(const udp::endpoint& to, std::uint32_t robot,
                          dlc::protocol::MessageType type, std::uint64_t request_id,
                          const std::vector<std::string>& chunks,
                          const std::vector<std::uint16_t>* indices = nullptr);
  // Counts a refusal globally and for the robot.
  void refuse(std::uint32_t robot, dlc::protocol::DropReason reason);
  // Reassembler drops of the last add(), counted globally and for the robot.
  void count_reassembly_drops(std::uint32_t robot);
  void tick();

  ServerConfig config_;
  SolveFn solve_;
  PrepareFn prepare_;
  boost::asio::io_context io_;
  udp::socket socket_;
  boost::asio::steady_timer timer_;
  std::unique_ptr<boost::asio::signal_set> signals_;
  dlc::protocol::KeyRing keys_;
  std::vector<Robot> robots_;  // by key index
  std::optional<dlc::v1::RobotLimits> robot_;
  dlc::protocol::Opener opener_;
  dlc::protocol::Reassembler reassembler_;
  dlc::protocol::DropCounters reassembly_drops_;  // of the last add(), then counted and reset
  ResponseCache cache_;
  std::unordered_map<CacheKey, InFlight, CacheKeyHash> in_flight_;
  // dlc.v1 migration answers: the v1 sender ids answered, and the v1 sequence of the next one.
  std::unordered_set<std::uint32_t> legacy_answered_;
  std::uint32_t legacy_sender_id_;
  std::uint64_t legacy_sequence_ = 1;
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
