#include "dlc_client/plan_client.hpp"

#include <poll.h>
#include <sys/socket.h>

#include <algorithm>
#include <cerrno>
#include <stdexcept>

#include "dlc_proto/compact_trajectory.hpp"
#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/realtime.hpp"

namespace dlc::client {

namespace asio = boost::asio;
using dlc::protocol::MessageType;

namespace {

double ms_between(std::chrono::steady_clock::time_point a,
                  std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::milli>(b - a).count();
}

dlc::protocol::OpenerOptions opener_options(const ClientOptions& o) {
  dlc::protocol::OpenerOptions x;
  x.max_datagram = o.max_datagram;
  // Answers are bound to a fresh random request id of this session; the robot's clock may be
  // off, so it does not judge the server's timestamps (it learns its offset from them).
  x.freshness.check_time = false;
  x.freshness.max_sessions_per_key = 16;
  return x;
}

constexpr int kMaxMissingPerAck = 400;
// A status request is first padded to one whole datagram: the server answers with at most 4 times
// the bytes it received, and says how many it needs when that is not enough.
constexpr std::size_t kStatusFirstRequestBytes = 1400;
constexpr int kAcksWithoutProgress = 4;  // then resend the whole request (answered from cache)

}  // namespace

PlanClient::PlanClient(const ClientOptions& options)
    : options_(options),
      socket_(io_),
      sealer_(dlc::protocol::RobotKey(options.key, "")),
      opener_(options.key, opener_options(options)),
      slot_(options.max_datagram + 1),  // one byte more: longer datagrams are seen as oversize
      batch_(kReceiveBatch * slot_),
      batch_lengths_(kReceiveBatch, 0) {
  udp::resolver resolver(io_);
  boost::system::error_code ec;
  const auto results = resolver.resolve(options.host, std::to_string(options.port), ec);
  if (ec || results.empty())
    throw std::runtime_error("cannot resolve server " + options.host + ": " + ec.message());
  // Prefer IPv4 ("localhost" may list ::1 first while the server listens on 127.0.0.1).
  server_ = *results.begin();
  for (const auto& r : results)
    if (r.endpoint().address().is_v4()) {
      server_ = r.endpoint();
      break;
    }
  socket_.open(server_.protocol());
  socket_.bind(udp::endpoint(server_.protocol(), 0));
  socket_.set_option(asio::socket_base::receive_buffer_size(kReceiveBufferBytes), ec);
}

std::size_t PlanClient::receive_buffer_bytes() const {
  asio::socket_base::receive_buffer_size size;
  boost::system::error_code ec;
  socket_.get_option(size, ec);
  return ec ? 0 : static_cast<std::size_t>(size.value());
}

void PlanClient::send(MessageType type, std::uint64_t id, const std::string& message) {
  for (const auto& dg :
       dlc::protocol::chunk_message(sealer_, type, id, message, options_.max_datagram)) {
    boost::system::error_code ec;
    socket_.send_to(asio::buffer(dg), server_, 0, ec);
  }
}

bool PlanClient::drain_socket() {
  const int fd = socket_.native_handle();
  batch_count_ = batch_next_ = 0;
#ifdef __linux__
  iovec iov[kReceiveBatch];
  mmsghdr msgs[kReceiveBatch] = {};
  for (std::size_t k = 0; k < kReceiveBatch; ++k) {
    iov[k].iov_base = batch_.data() + k * slot_;
    iov[k].iov_len = slot_;
    msgs[k].msg_hdr.msg_iov = &iov[k];
    msgs[k].msg_hdr.msg_iovlen = 1;
  }
  int rc;
  do {
    rc = ::recvmmsg(fd, msgs, kReceiveBatch, MSG_DONTWAIT, nullptr);
  } while (rc < 0 && errno == EINTR);
  if (rc <= 0) return false;
  for (int k = 0; k < rc; ++k) batch_lengths_[k] = msgs[k].msg_len;
  batch_count_ = static_cast<std::size_t>(rc);
#else
  while (batch_count_ < kReceiveBatch) {
    const ssize_t n = ::recv(fd, batch_.data() + batch_count_ * slot_, slot_, MSG_DONTWAIT);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    batch_lengths_[batch_count_++] = static_cast<std::size_t>(n);
  }
#endif
  return batch_count_ > 0;
}

std::optional<std::pair<const std::uint8_t*, std::size_t>> PlanClient::next_datagram(
    Clock::time_point until) {
  while (batch_next_ >= batch_count_) {
    if (drain_socket()) break;
    const auto left = std::chrono::ceil<std::chrono::milliseconds>(until - Clock::now());
    if (left.count() <= 0) return std::nullopt;
    pollfd p{socket_.native_handle(), POLLIN, 0};
    const int rc = ::poll(&p, 1, static_cast<int>(left.count()));
    if (rc < 0 && errno != EINTR) return std::nullopt;
  }
  const std::size_t k = batch_next_++;
  return std::make_pair(batch_.data() + k * slot_, batch_lengths_[k]);
}

std::optional<std::string> PlanClient::exchange(MessageType type, std::uint64_t id,
                                                const std::string& request, MessageType reply_type,
                                                Exchange* stats, bool retry_busy) {
  dlc::protocol::ReassemblerOptions ro;
  ro.max_chunk_payload = options_.max_datagram - dlc::protocol::kOverhead;
  ro.max_partial_messages = 4;
  ro.timeout = options_.timeout;
  dlc::protocol::Reassembler reassembler(ro);
  const dlc::protocol::RealtimeScope realtime(options_.realtime_priority);
  realtime_error_ = realtime.error();

  const auto start = Clock::now();
  const auto end = start + options_.timeout;
  auto retry = options_.first_retry;
  send(type, id, request);
  stats->attempts = 1;
  auto next_retry = start + retry;
  bool partial = false;
  std::uint64_t server_sender = 0;
  auto last_chunk = start;
  int acks_without_progress = 0;

  while (true) {
    const auto now = Clock::now();
    if (now >= end) break;
    const auto wake = std::min(end, partial ? last_chunk + options_.chunk_gap : next_retry);
    if (const auto datagram = next_datagram(wake)) {
      const auto d = opener_.open(datagram->first, datagram->second, drops_);
      if (!d) continue;
      if (d->header.type != reply_type || d->header.request_id != id) {
        drops_.count(dlc::protocol::DropReason::unexpected_type);  // e.g. a late older answer
        continue;
      }
      server_sender = d->header.session;
      sealer_.set_clock_offset_us(static_cast<std::int64_t>(d->header.timestamp_us) -
                                  dlc::protocol::wall_clock_us());
      partial = true;
      last_chunk = Clock::now();
      if (stats->first_chunk_ms == 0) stats->first_chunk_ms = ms_between(start, last_chunk);
      stats->chunks = d->header.chunk_count;
      const std::size_t held = reassembler.received(d->key, server_sender, reply_type, id);
      auto m = reassembler.add(*d, last_chunk, drops_);
      // Progress is a chunk not held before; a chunk sent again that was already here is none.
      if (m || reassembler.received(d->key, server_sender, reply_type, id) > held)
        acks_without_progress = 0;
      if (!m) continue;
      if (reply_type == MessageType::plan_response && retry_busy) {
        dlc::v1::PlanResponse peek;
        if (peek.ParseFromString(m->bytes) && peek.status() == dlc::v1::STATUS_BUSY) {
          ++stats->busy_answers;
          stats->first_chunk_ms = 0;  // time the real answer
          partial = false;
          next_retry = Clock::now() + retry;
          retry = std::min(retry * 2, options_.max_retry);
          continue;
        }
      }
      stats->complete = true;
      stats->latency_ms = ms_between(start, Clock::now());
      stats->bytes = m->bytes.size();
      if (reply_type == MessageType::plan_response) {
        dlc::v1::ChunkAck ack;
        ack.set_request_id(id);
        ack.set_complete(true);
        send(MessageType::chunk_ack, id, ack.SerializeAsString());
      }
      return std::move(m->bytes);
    }
    const auto t = Clock::now();
    if (partial && t >= last_chunk + options_.chunk_gap) {
      const auto missing = reassembler.missing(0, server_sender, reply_type, id);
      if (missing.empty() || acks_without_progress >= kAcksWithoutProgress) {
        // Lost track (evicted) or the acks bring nothing: ask for the whole response again, now.
        // The server has answered, so it holds the response in its cache and is not solving:
        // the backoff starts over (a lost re-request is sent again after first_retry, not after
        // the backoff reached while waiting for the solve).
        partial = false;
        next_retry = t;
        retry = options_.first_retry;
        acks_without_progress = 0;
        continue;
      }
      if (reply_type != MessageType::plan_response) {  // status: just ask again
        partial = false;
        next_retry = t;
        continue;
      }
      dlc::v1::ChunkAck ack;
      ack.set_request_id(id);
      for (std::size_t i = 0; i < missing.size() && i < kMaxMissingPerAck; ++i)
        ack.add_missing(missing[i]);
      send(MessageType::chunk_ack, id, ack.SerializeAsString());
      ++stats->ack_requests;
      stats->chunks_requested += static_cast<std::size_t>(ack.missing_size());
      ++acks_without_progress;
      last_chunk = t;
    } else if (!partial && t >= next_retry) {
      send(type, id, request);
      ++stats->attempts;
      retry = std::min(retry * 2, options_.max_retry);
      next_retry = t + retry;
    }
  }
  stats->timed_out = true;
  stats->latency_ms = ms_between(start, Clock::now());
  const std::string within = " within " + std::to_string(options_.timeout.count()) + " ms (" +
                             std::to_string(stats->attempts) + " request datagram(s) sent to " +
                             options_.host + ":" + std::to_string(options_.port) + ")";
  if (stats->busy_answers > 0 && !partial)
    stats->error =
        "server busy until the timeout (" + std::to_string(stats->busy_answers) + " busy answers)";
  else if (partial)
    stats->error = "incomplete answer" + within + ": " + std::to_string(stats->chunks) +
                   " chunks announced, not all arrived; usually datagrams lost on the way (a "
                   "--max-datagram above what the network path carries, or a full socket "
                   "buffer): try a smaller --max-datagram or a longer --timeout-ms";
  else
    // The server sends nothing back to what it cannot authenticate, so silence has one symptom
    // for all of these.
    stats->error = "no answer" + within +
                   "; usual causes: nothing listening there (dlc_server not running, another "
                   "port); the server bound to loopback (--bind 127.0.0.1 takes local clients "
                   "only) or to another address; a key the server does not hold (wrong "
                   "--key-file); clocks further apart than the server's freshness window (10 s "
                   "by default); a --max-datagram larger than the server's or than the network "
                   "path carries";
  return std::nullopt;
}

PlanExchange PlanClient::plan(dlc::v1::PlanRequest request) {
  PlanExchange out;
  if (request.request_id() == 0) request.set_request_id(dlc::protocol::random_request_id());
  const auto bytes = exchange(MessageType::plan_request, request.request_id(),
                              request.SerializeAsString(), MessageType::plan_response, &out, true);
  if (!bytes) return out;
  if (!out.response.ParseFromString(*bytes)) {
    out.complete = false;
    out.error = "the response does not parse as a PlanResponse";
    return out;
  }
  // A compact trajectory becomes samples here, so every reader sees one form. One that does not
  // decode stays compact and verify_response refuses it with the reason.
  out.compact = out.response.trajectory().has_compact();
  dlc::compact::expand_response(&out.response);
  return out;
}

StatusExchange PlanClient::status() {
  StatusExchange out;
  std::size_t wanted = kStatusFirstRequestBytes;
  for (int round = 0; round < 2; ++round) {
    dlc::v1::StatusRequest req;
    req.set_request_id(dlc::protocol::random_request_id());
    // Pad so that the request's datagrams (each with kOverhead) hold about wanted bytes.
    const std::size_t per = options_.max_datagram - dlc::protocol::kOverhead;
    const std::size_t chunks = (wanted + options_.max_datagram - 1) / options_.max_datagram;
    const std::size_t message = wanted > chunks * dlc::protocol::kOverhead
                                    ? wanted - chunks * dlc::protocol::kOverhead
                                    : per;
    req.set_padding(std::string(message > 16 ? message - 16 : 0, '\0'));
    StatusExchange attempt;
    const auto bytes =
        exchange(MessageType::status_request, req.request_id(), req.SerializeAsString(),
                 MessageType::status_response, &attempt, false);
    out = std::move(attempt);
    if (!bytes) return out;
    if (!out.response.ParseFromString(*bytes)) {
      out.complete = false;
      out.error = "the response does not parse as a StatusResponse";
      return out;
    }
    if (out.response.status_request_bytes_needed() == 0) return out;
    wanted = out.response.status_request_bytes_needed();
  }
  out.complete = false;
  out.error =
      "the server still wanted a longer status request (" + std::to_string(wanted) + " bytes)";
  return out;
}

}  // namespace dlc::client
