#include "dlc_server/datagram_sender.hpp"

#include <poll.h>
#include <sys/uio.h>

#include <cerrno>
#include <stdexcept>

namespace dlc::server {

DatagramSender::DatagramSender(std::size_t max_datagram, std::chrono::milliseconds full_buffer_wait)
    : slot_(max_datagram),
      full_buffer_wait_(full_buffer_wait),
      buffer_(kSendBatch * max_datagram),
      lengths_(kSendBatch, 0) {}

SendResult DatagramSender::send(int fd, const sockaddr* to, socklen_t to_length,
                                dlc::protocol::Sealer& sealer, dlc::protocol::MessageType type,
                                std::uint64_t request_id, const std::vector<std::string>& chunks,
                                const std::vector<std::uint16_t>* indices) {
  SendResult result;
  stalled_ = false;
  const auto count = static_cast<std::uint16_t>(chunks.size());
  const std::size_t total = indices ? indices->size() : chunks.size();
  std::size_t in_batch = 0;
  for (std::size_t k = 0; k < total; ++k) {
    const std::uint16_t i = indices ? (*indices)[k] : static_cast<std::uint16_t>(k);
    const std::string& payload = chunks[i];
    if (payload.size() + dlc::protocol::kOverhead > slot_)
      throw std::logic_error("chunk " + std::to_string(i) + " of " +
                             std::to_string(payload.size()) + " bytes does not fit a datagram of " +
                             std::to_string(slot_));
    lengths_[in_batch] = sealer.seal_into(type, request_id, i, count,
                                          reinterpret_cast<const std::uint8_t*>(payload.data()),
                                          payload.size(), buffer_.data() + in_batch * slot_);
    if (++in_batch == kSendBatch) {
      flush(fd, to, to_length, in_batch, &result);
      in_batch = 0;
    }
  }
  if (in_batch > 0) flush(fd, to, to_length, in_batch, &result);
  return result;
}

namespace {

constexpr int kMaxWaits = 3;  // per batch

bool would_block(int err) {
  return err == EAGAIN || err == EWOULDBLOCK || err == ENOBUFS;
}

bool wait_writable(int fd, std::chrono::milliseconds timeout) {
  pollfd p{fd, POLLOUT, 0};
  int rc;
  do {
    rc = ::poll(&p, 1, static_cast<int>(timeout.count()));
  } while (rc < 0 && errno == EINTR);
  return rc > 0 && (p.revents & POLLOUT);
}

}  // namespace

void DatagramSender::flush(int fd, const sockaddr* to, socklen_t to_length, std::size_t n,
                           SendResult* result) {
  std::size_t done = 0;
  int waits = 0;
#ifdef __linux__
  iovec iov[kSendBatch];
  mmsghdr msgs[kSendBatch] = {};
  for (std::size_t k = 0; k < n; ++k) {
    iov[k].iov_base = buffer_.data() + k * slot_;
    iov[k].iov_len = lengths_[k];
    msgs[k].msg_hdr.msg_name = const_cast<sockaddr*>(to);
    msgs[k].msg_hdr.msg_namelen = to_length;
    msgs[k].msg_hdr.msg_iov = &iov[k];
    msgs[k].msg_hdr.msg_iovlen = 1;
  }
#endif
  while (done < n) {
    if (stalled_) {
      result->failed += n - done;
      return;
    }
#ifdef __linux__
    const int rc = ::sendmmsg(fd, msgs + done, static_cast<unsigned>(n - done), 0);
#else
    const int rc =
        ::sendto(fd, buffer_.data() + done * slot_, lengths_[done], 0, to, to_length) >= 0 ? 1 : -1;
#endif
    if (rc > 0) {
      for (std::size_t k = done; k < done + static_cast<std::size_t>(rc); ++k)
        result->bytes += lengths_[k];
      done += static_cast<std::size_t>(rc);
      result->sent += static_cast<std::size_t>(rc);
      continue;
    }
    if (rc < 0 && errno == EINTR) continue;
    if (rc < 0 && would_block(errno)) {
      // The send buffer is full: wait for room, a few times at most, then give up the rest.
      if (++waits > kMaxWaits || !wait_writable(fd, full_buffer_wait_)) stalled_ = true;
      continue;
    }
    ++done;  // the kernel refuses this datagram: skip it
    ++result->failed;
  }
}

}  // namespace dlc::server
