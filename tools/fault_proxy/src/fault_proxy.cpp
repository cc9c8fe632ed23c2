#include "dlc_fault/fault_proxy.hpp"

#include <chrono>
#include <stdexcept>

namespace dlc::fault {

namespace asio = boost::asio;

namespace {

constexpr std::size_t kMaxUdpPayload = 65536;

}  // namespace

FaultProxy::FaultProxy(const ProxyOptions& options)
    : options_(options),
      listener_(io_),
      to_server_decider_(options.to_server, direction_seed(options.seed, 0)),
      to_client_decider_(options.to_client, direction_seed(options.seed, 1)),
      buffer_(kMaxUdpPayload) {
  for (const auto* s : {&options.to_server, &options.to_client})
    if (const std::string err = validate(*s); !err.empty())
      throw std::runtime_error("fault settings: " + err);
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(options.listen_address, ec);
  if (ec)
    throw std::runtime_error("listen address '" + options.listen_address +
                             "' is not an IP address");
  const udp::endpoint listen(address, options.listen_port);
  listener_.open(listen.protocol(), ec);
  if (!ec) listener_.bind(listen, ec);
  if (ec)
    throw std::runtime_error("cannot bind UDP " + options.listen_address + ":" +
                             std::to_string(options.listen_port) + ": " + ec.message());
  listener_.set_option(asio::socket_base::receive_buffer_size(4 << 20), ec);
  listener_.set_option(asio::socket_base::send_buffer_size(4 << 20), ec);
  udp::resolver resolver(io_);
  const auto results = resolver.resolve(listen.protocol(), options.server_host,
                                        std::to_string(options.server_port), ec);
  if (ec || results.empty())
    throw std::runtime_error("cannot resolve server " + options.server_host + ":" +
                             std::to_string(options.server_port) + ": " + ec.message());
  server_ = *results.begin();
  receive_from_clients();
}

FaultProxy::~FaultProxy() {
  stop();
}

std::uint16_t FaultProxy::port() const {
  return listener_.local_endpoint().port();
}

void FaultProxy::start() {
  thread_ = std::thread([this] { io_.run(); });
}

void FaultProxy::run() {
  io_.run();
}

void FaultProxy::stop() {
  if (stopped_) return;
  stopped_ = true;
  io_.stop();
  if (thread_.joinable()) thread_.join();
}

ProxyCounts FaultProxy::counts() const {
  ProxyCounts c;
  c.to_server = to_server_counters_.snapshot();
  c.to_client = to_client_counters_.snapshot();
  c.clients = client_count_;
  c.refused_clients = refused_clients_;
  return c;
}

void FaultProxy::receive_from_clients() {
  listener_.async_receive_from(asio::buffer(buffer_), from_,
                               [this](const boost::system::error_code& ec, std::size_t n) {
                                 if (ec == asio::error::operation_aborted) return;
                                 if (!ec) {
                                   if (Client* c = client_for(from_))
                                     forward(buffer_.data(), n, to_server_decider_,
                                             to_server_counters_, c->upstream, server_);
                                 }
                                 receive_from_clients();
                               });
}

void FaultProxy::receive_from_server(Client* client) {
  client->upstream.async_receive_from(
      asio::buffer(client->buffer), client->sender,
      [this, client](const boost::system::error_code& ec, std::size_t n) {
        if (ec == asio::error::operation_aborted) return;
        // Only the server's datagrams go back; anything else reaching the upstream port is not
        // part of the conversation.
        if (!ec && client->sender == server_)
          forward(client->buffer.data(), n, to_client_decider_, to_client_counters_, listener_,
                  client->address);
        receive_from_server(client);
      });
}

FaultProxy::Client* FaultProxy::client_for(const udp::endpoint& from) {
  if (const auto it = clients_.find(from); it != clients_.end()) return it->second.get();
  if (clients_.size() >= options_.max_clients) {
    ++refused_clients_;
    return nullptr;
  }
  auto client = std::make_unique<Client>(io_);
  boost::system::error_code ec;
  client->upstream.open(server_.protocol(), ec);
  if (!ec) client->upstream.bind(udp::endpoint(server_.protocol(), 0), ec);
  if (ec) {
    ++refused_clients_;
    return nullptr;
  }
  client->upstream.set_option(asio::socket_base::receive_buffer_size(4 << 20), ec);
  client->address = from;
  client->buffer.resize(kMaxUdpPayload);
  Client* raw = client.get();
  clients_.emplace(from, std::move(client));
  ++client_count_;
  receive_from_server(raw);
  return raw;
}

void FaultProxy::forward(const std::uint8_t* data, std::size_t size, FaultDecider& decider,
                         DirectionCounters& counters, udp::socket& socket,
                         const udp::endpoint& to) {
  ++counters.received;
  counters.bytes_received += size;
  const FaultDecision d = decider.next(size);
  if (d.drop) {
    ++counters.dropped;
    return;
  }
  std::vector<std::uint8_t> datagram(data, data + size);
  if (d.corrupt) {
    datagram[d.corrupt_bit / 8] ^= static_cast<std::uint8_t>(1u << (d.corrupt_bit % 8));
    ++counters.corrupted;
  }
  if (d.reorder) ++counters.reordered;
  if (d.duplicate) {
    ++counters.duplicated;
    send_later(datagram, d.duplicate_delay_ms, counters, socket, to);
  }
  send_later(std::move(datagram), d.delay_ms, counters, socket, to);
}

void FaultProxy::send_later(std::vector<std::uint8_t> datagram, double delay_ms,
                            DirectionCounters& counters, udp::socket& socket,
                            const udp::endpoint& to) {
  if (delay_ms <= 0) {
    send_now(datagram, counters, socket, to);
    return;
  }
  ++counters.delayed;
  auto timer = std::make_shared<asio::steady_timer>(io_);
  timer->expires_after(std::chrono::microseconds(static_cast<long long>(delay_ms * 1000.0)));
  timer->async_wait([this, timer, datagram = std::move(datagram), &counters, &socket,
                     to](const boost::system::error_code& ec) {
    if (!ec) send_now(datagram, counters, socket, to);
  });
}

void FaultProxy::send_now(const std::vector<std::uint8_t>& datagram, DirectionCounters& counters,
                          udp::socket& socket, const udp::endpoint& to) {
  boost::system::error_code ec;
  socket.send_to(asio::buffer(datagram), to, 0, ec);
  if (ec) {
    ++counters.send_errors;
    return;
  }
  ++counters.forwarded;
  counters.bytes_forwarded += datagram.size();
}

}  // namespace dlc::fault
