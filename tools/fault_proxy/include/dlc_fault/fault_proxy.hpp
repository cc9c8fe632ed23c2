#pragma once
// A UDP proxy that injects faults: clients send to it, it forwards to the server and back,
// losing, duplicating, reordering, delaying and corrupting datagrams in each direction as its
// settings say, with a seeded decision stream (FaultDecider) and counters of what it did.
// Each client endpoint gets its own upstream socket, so the server sees one address per client
// and its answers go back to the right one. One I/O thread (Boost.Asio).
#include <boost/asio.hpp>
#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "dlc_fault/fault_counters.hpp"
#include "dlc_fault/fault_decider.hpp"
#include "dlc_fault/fault_settings.hpp"

namespace dlc::fault {

struct ProxyOptions {
  std::string listen_address = "127.0.0.1";
  std::uint16_t listen_port = 0;  // 0 = any free port
  std::string server_host = "127.0.0.1";
  std::uint16_t server_port = 0;
  FaultSettings to_server;  // client -> server datagrams
  FaultSettings to_client;  // server -> client datagrams
  std::uint64_t seed = 1;
  std::size_t max_clients = 256;
};

class FaultProxy {
 public:
  // Binds the listening socket and resolves the server; throws std::runtime_error (naming the
  // address) when either fails or a setting is invalid. Call start() or run() to forward.
  explicit FaultProxy(const ProxyOptions& options);
  ~FaultProxy();
  FaultProxy(const FaultProxy&) = delete;
  FaultProxy& operator=(const FaultProxy&) = delete;

  std::uint16_t port() const;
  // Forwards on a background thread / on the calling thread until stop().
  void start();
  void run();
  // Stops forwarding (datagrams still held back are not sent); idempotent.
  void stop();
  ProxyCounts counts() const;

 private:
  using udp = boost::asio::ip::udp;
  struct Client {
    explicit Client(boost::asio::io_context& io) : upstream(io) {}
    udp::socket upstream;   // this client's socket towards the server
    udp::endpoint address;  // the client's own address (answers go there)
    udp::endpoint sender;   // where the datagram received on upstream came from
    std::vector<std::uint8_t> buffer;
  };

  void receive_from_clients();
  void receive_from_server(Client* client);
  Client* client_for(const udp::endpoint& from);
  // Applies the next decision of the direction and sends (now or after the delay) via socket.
  void forward(const std::uint8_t* data, std::size_t size, FaultDecider& decider,
               DirectionCounters& counters, udp::socket& socket, const udp::endpoint& to);
  void send_later(std::vector<std::uint8_t> datagram, double delay_ms, DirectionCounters& counters,
                  udp::socket& socket, const udp::endpoint& to);
  void send_now(const std::vector<std::uint8_t>& datagram, DirectionCounters& counters,
                udp::socket& socket, const udp::endpoint& to);

  ProxyOptions options_;
  boost::asio::io_context io_;
  udp::socket listener_;
  udp::endpoint server_;
  FaultDecider to_server_decider_, to_client_decider_;
  DirectionCounters to_server_counters_, to_client_counters_;
  std::atomic<std::uint64_t> refused_clients_{0}, client_count_{0};
  std::map<udp::endpoint, std::unique_ptr<Client>> clients_;
  std::vector<std::uint8_t> buffer_;
  udp::endpoint from_;
  std::thread thread_;
  bool stopped_ = false;
};

}  // namespace dlc::fault
