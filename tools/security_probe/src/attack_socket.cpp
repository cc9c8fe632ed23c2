#include "dlc_security/attack_socket.hpp"

#include <stdexcept>
#include <thread>
#include <vector>

namespace dlc::security {

namespace asio = boost::asio;
using udp = asio::ip::udp;

AttackSocket::AttackSocket(const std::string& host, std::uint16_t port) : socket_(io_) {
  udp::resolver resolver(io_);
  boost::system::error_code ec;
  const auto results = resolver.resolve(udp::v4(), host, std::to_string(port), ec);
  if (ec || results.empty())
    throw std::runtime_error("cannot resolve server " + host + ": " + ec.message());
  server_ = *results.begin();
  socket_.open(udp::v4());
  socket_.bind(udp::endpoint(udp::v4(), 0));
  socket_.set_option(asio::socket_base::send_buffer_size(4 << 20), ec);
  socket_.non_blocking(true);
}

void AttackSocket::send(const Bytes& datagram) {
  boost::system::error_code ec;
  for (int tries = 0; tries < 1000; ++tries) {
    socket_.send_to(asio::buffer(datagram), server_, 0, ec);
    if (ec != asio::error::would_block && ec != asio::error::no_buffer_space) break;
    std::this_thread::sleep_for(std::chrono::microseconds(200));
  }
  if (ec) return;
  ++counts_.datagrams_sent;
  counts_.bytes_sent += datagram.size();
}

void AttackSocket::send(const Attack& attack, std::size_t pace_every) {
  std::size_t k = 0;
  for (const Bytes& d : attack.datagrams) {
    send(d);
    if (pace_every > 0 && ++k % pace_every == 0)
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

void AttackSocket::sniff(std::chrono::milliseconds duration) {
  std::vector<std::uint8_t> buf(65536);
  const auto end = std::chrono::steady_clock::now() + duration;
  while (std::chrono::steady_clock::now() < end) {
    udp::endpoint from;
    boost::system::error_code ec;
    const std::size_t n = socket_.receive_from(asio::buffer(buf), from, 0, ec);
    if (ec) {
      std::this_thread::sleep_for(std::chrono::milliseconds(1));
      continue;
    }
    ++counts_.responses;
    counts_.response_bytes += n;
  }
}

}  // namespace dlc::security
