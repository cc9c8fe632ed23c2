#include "dlc_robot/sim_robot_io.hpp"

#include <fcntl.h>
#include <netdb.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>

namespace dlc::robot {
namespace {

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

bool parse_sim_address(const std::string& text, std::string* host, std::uint16_t* port) {
  const std::size_t colon = text.rfind(':');
  if (colon == std::string::npos || colon == 0 || colon + 1 >= text.size()) return false;
  std::string h = text.substr(0, colon);
  if (h.size() >= 2 && h.front() == '[' && h.back() == ']') h = h.substr(1, h.size() - 2);
  if (h.empty()) return false;
  const std::string p = text.substr(colon + 1);
  if (p.size() > 5) return false;
  unsigned value = 0;
  for (const char c : p) {
    if (c < '0' || c > '9') return false;
    value = value * 10 + static_cast<unsigned>(c - '0');
  }
  if (value < 1 || value > 65535) return false;
  *host = h;
  *port = static_cast<std::uint16_t>(value);
  return true;
}

SimRobotIO::SimRobotIO(const std::string& host, std::uint16_t port)
    : address_(host + ":" + std::to_string(port)) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_DGRAM;
  addrinfo* res = nullptr;
  const int rc = ::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &res);
  if (rc != 0 || !res) {
    error_ = "cannot resolve " + host + ": " + ::gai_strerror(rc);
    return;
  }
  for (addrinfo* a = res; a; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC, a->ai_protocol);
    if (fd < 0) continue;
    if (::connect(fd, a->ai_addr, a->ai_addrlen) == 0) {
      fd_ = fd;
      break;
    }
    ::close(fd);
  }
  ::freeaddrinfo(res);
  if (fd_ < 0) {
    error_ = "cannot open a UDP socket to " + address_ + ": " + std::strerror(errno);
    return;
  }
  hello();
}

SimRobotIO::~SimRobotIO() {
  if (fd_ >= 0) ::close(fd_);
}

bool SimRobotIO::hello() {
  if (fd_ < 0) return false;
  lowlevel::Buffer buf;
  const std::size_t n = lowlevel::encode_hello(++tx_seq_, &buf);
  return ::send(fd_, buf.data(), n, 0) == static_cast<ssize_t>(n);
}

ReadStatus SimRobotIO::read(SensorData* out, double timeout_s) {
  if (fd_ < 0) return ReadStatus::error;
  if (!(timeout_s >= 0)) timeout_s = 0;  // NaN or negative: only what is queued
  timeout_s = std::min(timeout_s, 3600.0);
  const double start = wall_now();
  double last_hello = start;
  lowlevel::SensorsMessage newest;
  bool fresh = false;
  for (;;) {
    // Everything that is queued: the newest new sample wins.
    for (;;) {
      std::uint8_t buf[lowlevel::kMaxDatagramSize + 1];
      const ssize_t n = ::recv(fd_, buf, sizeof buf, MSG_DONTWAIT);
      if (n < 0) {
        if (errno == EINTR) continue;
        // Nothing queued, or an ICMP "port unreachable" of an earlier send (no robot side yet).
        if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED) break;
        return ReadStatus::error;
      }
      lowlevel::Message m;
      if (counters_.decode_counted(buf, static_cast<std::size_t>(n), &m) !=
          lowlevel::DecodeError::ok) {
        ++stats_.malformed;
        continue;
      }
      if (m.type == lowlevel::MessageType::truth) {
        truth_ = m.truth;  // precedes the sensors datagram of its tick
        have_truth_ = true;
        continue;
      }
      if (m.type != lowlevel::MessageType::sensors) {
        ++stats_.unexpected;
        continue;
      }
      // New means a later control tick: a repeated sample (the answer to a repeated hello in
      // lock-step) or one out of order is skipped.
      const std::uint64_t after = fresh ? newest.tick : last_.tick;
      if ((fresh || have_sample_) && m.sensors.tick <= after) {
        ++stats_.skipped_samples;
        continue;
      }
      if (fresh) ++stats_.skipped_samples;
      newest = m.sensors;
      fresh = true;
    }
    if (fresh) {
      last_ = newest;
      have_sample_ = true;
      *out = newest.data;
      ++stats_.samples;
      return ReadStatus::ok;
    }
    const double now = wall_now();
    const double left = start + timeout_s - now;
    if (left <= 0) {
      ++stats_.read_timeouts;
      return ReadStatus::timeout;
    }
    if (now - last_hello >= kHelloRepeat) {
      hello();
      last_hello = now;
    }
    const double wait = std::min(left, last_hello + kHelloRepeat - now);
    pollfd p{fd_, POLLIN, 0};
    const int ms = std::max(1, static_cast<int>(std::ceil(wait * 1000)));
    if (::poll(&p, 1, ms) < 0 && errno != EINTR) return ReadStatus::error;
  }
}

bool SimRobotIO::write(const MotorCommand& command) {
  if (fd_ < 0 || !check_command(command).empty()) {
    ++stats_.send_errors;
    return false;
  }
  lowlevel::CommandMessage m;
  m.seq = ++tx_seq_;
  m.ack = have_sample_ ? last_.seq : 0;
  m.command = command;
  lowlevel::Buffer buf;
  const std::size_t n = lowlevel::encode_command(m, &buf);
  for (;;) {
    const ssize_t sent = ::send(fd_, buf.data(), n, 0);
    if (sent == static_cast<ssize_t>(n)) {
      ++stats_.commands;
      return true;
    }
    if (sent < 0 && errno == EINTR) continue;
    ++stats_.send_errors;
    return false;
  }
}

bool SimRobotIO::ground_truth(lowlevel::TruthMessage* out) const {
  if (!have_truth_ || !have_sample_ || truth_.tick != last_.tick) return false;
  *out = truth_;
  return true;
}

RobotIOStats SimRobotIO::stats() const {
  return stats_;
}

std::string SimRobotIO::describe() const {
  return "sim " + address_;
}

}  // namespace dlc::robot
