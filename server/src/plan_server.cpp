#include "dlc_server/plan_server.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "dlc_protocol/chunker.hpp"

namespace dlc::server {

namespace asio = boost::asio;
using dlc::protocol::DropReason;
using dlc::protocol::MessageType;

namespace {

dlc::protocol::ReassemblerOptions reassembly_options(const ServerConfig& c) {
  dlc::protocol::ReassemblerOptions o;
  o.max_partial_messages = c.max_partial_messages;
  o.max_partial_bytes = c.max_partial_bytes;
  o.max_chunk_payload = c.max_datagram - dlc::protocol::kOverhead;
  o.timeout = c.reassembly_timeout;
  return o;
}

dlc::protocol::OpenerOptions opener_options(const ServerConfig& c) {
  dlc::protocol::OpenerOptions o;
  o.max_datagram = c.max_datagram;
  return o;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::uint64_t hash_bytes(const std::string& s) {
  return std::hash<std::string>{}(s);
}

}  // namespace

PlanServer::PlanServer(const ServerConfig& config, const dlc::protocol::Key& key, SolveFn solve,
                       CheckFn check)
    : config_(config),
      solve_(std::move(solve)),
      check_(std::move(check)),
      socket_(io_),
      timer_(io_),
      sealer_(key, dlc::protocol::random_sender_id()),
      opener_(key, opener_options(config)),
      reassembler_(reassembly_options(config)),
      cache_(config.cache_entries, config.cache_bytes, config.cache_ttl),
      pool_(config.solver_threads, config.queue),
      sender_(config.max_datagram),
      buffer_(config.max_datagram + 1),
      started_(Clock::now()) {
  boost::system::error_code ec;
  const auto address = asio::ip::make_address(config.bind, ec);
  if (ec) throw std::runtime_error("bind address '" + config.bind + "' is not an IP address");
  const udp::endpoint ep(address, config.port);
  socket_.open(ep.protocol(), ec);
  if (!ec) socket_.bind(ep, ec);
  if (ec)
    throw std::runtime_error("cannot bind UDP " + config.bind + ":" + std::to_string(config.port) +
                             ": " + ec.message());
  socket_.set_option(asio::socket_base::receive_buffer_size(kSocketBufferBytes), ec);
  socket_.set_option(asio::socket_base::send_buffer_size(kSocketBufferBytes), ec);
  receive();
  tick();
}

PlanServer::~PlanServer() {
  stop();
}

std::uint16_t PlanServer::port() const {
  return socket_.local_endpoint().port();
}

PlanServer::SocketBuffers PlanServer::socket_buffers() const {
  asio::socket_base::receive_buffer_size receive;
  asio::socket_base::send_buffer_size send;
  boost::system::error_code ec;
  socket_.get_option(receive, ec);
  socket_.get_option(send, ec);
  return {static_cast<std::size_t>(receive.value()), static_cast<std::size_t>(send.value())};
}

void PlanServer::run(bool handle_signals) {
  if (handle_signals) {
    signals_ = std::make_unique<asio::signal_set>(io_, SIGINT, SIGTERM);
    signals_->async_wait([this](const boost::system::error_code& ec, int) {
      if (!ec) io_.stop();
    });
  }
  io_.run();
}

void PlanServer::start() {
  io_thread_ = std::thread([this] { io_.run(); });
}

void PlanServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  io_.stop();
  if (io_thread_.joinable()) io_thread_.join();
  pool_.stop();
}

void PlanServer::receive() {
  socket_.async_receive_from(asio::buffer(buffer_), from_,
                             [this](const boost::system::error_code& ec, std::size_t n) {
                               if (ec == asio::error::operation_aborted) return;
                               if (!ec) on_datagram(n);
                               receive();
                             });
}

void PlanServer::tick() {
  timer_.expires_after(std::chrono::milliseconds(250));
  timer_.async_wait([this](const boost::system::error_code& ec) {
    if (ec) return;
    const auto now = Clock::now();
    reassembler_.expire(now, metrics_.drops);
    cache_.expire(now);
    tick();
  });
}

void PlanServer::on_datagram(std::size_t n) {
  ++metrics_.datagrams_received;
  metrics_.bytes_received += n;
  const auto d = opener_.open(buffer_.data(), n, metrics_.drops);
  if (!d) {  // counted; never answered
    metrics_.bytes_dropped += n;
    return;
  }
  const auto t = d->header.type;
  if (t != MessageType::plan_request && t != MessageType::chunk_ack &&
      t != MessageType::status_request) {
    metrics_.drops.count(DropReason::unexpected_type);
    return;
  }
  if (auto m = reassembler_.add(*d, Clock::now(), metrics_.drops)) on_message(*m, from_);
}

void PlanServer::on_message(const dlc::protocol::Message& m, const udp::endpoint& from) {
  switch (m.type) {
    case MessageType::plan_request:
      on_plan_request(m, from);
      break;
    case MessageType::chunk_ack:
      on_chunk_ack(m, from);
      break;
    case MessageType::status_request:
      on_status_request(m, from);
      break;
    default:
      metrics_.drops.count(DropReason::unexpected_type);
  }
}

void PlanServer::on_plan_request(const dlc::protocol::Message& m, const udp::endpoint& from) {
  const auto arrival = Clock::now();
  dlc::v1::PlanRequest request;
  if (!request.ParseFromString(m.bytes)) {
    metrics_.drops.count(DropReason::malformed_message);
    return;
  }
  ++metrics_.requests;
  const std::uint64_t id = m.request_id;
  const std::uint64_t hash = hash_bytes(m.bytes);
  auto bad = [&](const std::string& why) {
    ++metrics_.bad_requests;
    dlc::v1::PlanResponse r;
    r.set_status(dlc::v1::STATUS_BAD_REQUEST);
    r.set_error(why);
    reply(from, id, std::move(r), arrival, false, hash);
  };
  if (request.request_id() != id) {
    bad("request_id " + std::to_string(request.request_id()) +
        " differs from the datagram header's " + std::to_string(id));
    return;
  }
  if (const CachedResponse* c = cache_.find(id, arrival)) {
    if (c->request_hash != hash) {
      bad("request_id " + std::to_string(id) + " was already used for a different request");
      return;
    }
    ++metrics_.cache_hits;
    send_chunks(from, MessageType::plan_response, id, c->chunks);
    metrics_.service_ms.add(ms_since(arrival));
    return;
  }
  if (auto it = in_flight_.find(id); it != in_flight_.end()) {
    ++metrics_.in_progress_retries;
    it->second.client = from;  // answer where the client now is
    return;
  }
  if (check_) {
    if (const std::string err = check_(request); !err.empty()) {
      bad(err);
      return;
    }
  }
  std::uint32_t deadline_ms =
      request.deadline_ms() ? request.deadline_ms() : config_.default_deadline_ms;
  if (deadline_ms > config_.max_deadline_ms) deadline_ms = config_.max_deadline_ms;
  const auto deadline = arrival + std::chrono::milliseconds(deadline_ms);
  in_flight_[id] = InFlight{from, hash, arrival};
  auto job = [this, id, deadline, arrival, request = std::move(request)] {
    dlc::v1::PlanResponse response;
    const double queue_ms = ms_since(arrival);
    if (Clock::now() >= deadline) {
      response.set_status(dlc::v1::STATUS_DEADLINE_EXCEEDED);
      response.set_error("the deadline passed while the request waited for a solver");
    } else {
      ++metrics_.solves;
      const auto solve_start = Clock::now();
      try {
        response = solve_(request, deadline);
      } catch (const std::exception& e) {
        response.Clear();
        response.set_status(dlc::v1::STATUS_BAD_REQUEST);
        response.set_error(std::string("planner error: ") + e.what());
      }
      if (response.has_summary()) metrics_.solve_ms.add(response.summary().solve_ms());
      const double took = ms_since(solve_start);
      const double before = recent_solve_ms_.load();
      recent_solve_ms_.store(before == 0.0 ? took : before + (took - before) / 8.0);
    }
    response.mutable_summary()->set_queue_ms(queue_ms);
    asio::post(io_, [this, id, r = std::move(response)]() mutable { finish(id, std::move(r)); });
  };
  // The queue ahead, at the recent solve time per request and solver thread: when the deadline
  // would pass before a solver is free, busy now is more use to the client than a late refusal.
  const double expected_wait_ms = static_cast<double>(pool_.queue_depth()) *
                                  recent_solve_ms_.load() /
                                  static_cast<double>(std::max<std::size_t>(pool_.threads(), 1));
  const bool queue_too_long = expected_wait_ms > static_cast<double>(deadline_ms);
  if (queue_too_long || !pool_.try_submit(std::move(job))) {
    in_flight_.erase(id);
    ++metrics_.busy;
    dlc::v1::PlanResponse r;
    r.set_status(dlc::v1::STATUS_BUSY);
    char why[160];
    if (queue_too_long)
      std::snprintf(why, sizeof why,
                    "server busy: the %zu queued requests would take about %.0f ms, more than the "
                    "deadline of %u ms; retry later with the same request id",
                    pool_.queue_depth(), expected_wait_ms, deadline_ms);
    else
      std::snprintf(why, sizeof why,
                    "server busy: %zu requests already queued; retry later with the same "
                    "request id",
                    pool_.capacity());
    r.set_error(why);
    reply(from, id, std::move(r), arrival, false, hash);
  }
}

void PlanServer::finish(std::uint64_t id, dlc::v1::PlanResponse response) {
  const auto it = in_flight_.find(id);
  if (it == in_flight_.end()) return;
  const InFlight f = it->second;
  in_flight_.erase(it);
  if (response.status() == dlc::v1::STATUS_BAD_REQUEST) ++metrics_.bad_requests;
  if (response.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED) ++metrics_.deadline_exceeded;
  reply(f.client, id, std::move(response), f.arrival, true, f.request_hash);
}

void PlanServer::reply(const udp::endpoint& to, std::uint64_t id, dlc::v1::PlanResponse response,
                       Clock::time_point arrival, bool cache, std::uint64_t request_hash) {
  response.set_request_id(id);
  response.set_schema_version(1);
  if (response.has_summary()) response.mutable_summary()->set_server_ms(ms_since(arrival));
  const std::string bytes = response.SerializeAsString();
  CachedResponse entry;
  entry.request_hash = request_hash;
  entry.chunks = dlc::protocol::split_message(bytes, config_.max_datagram);
  send_chunks(to, MessageType::plan_response, id, entry.chunks);
  metrics_.service_ms.add(ms_since(arrival));
  if (cache) cache_.put(id, std::move(entry), Clock::now());
}

void PlanServer::on_chunk_ack(const dlc::protocol::Message& m, const udp::endpoint& from) {
  dlc::v1::ChunkAck ack;
  if (!ack.ParseFromString(m.bytes)) {
    metrics_.drops.count(DropReason::malformed_message);
    return;
  }
  if (ack.complete()) {
    ++metrics_.acks_complete;
    return;
  }
  const CachedResponse* c = cache_.find(m.request_id, Clock::now());
  if (!c) return;
  std::vector<std::uint16_t> missing;
  for (const std::uint32_t i : ack.missing())
    if (i < c->chunks.size()) missing.push_back(static_cast<std::uint16_t>(i));
  metrics_.retransmitted_chunks += missing.size();
  send_chunks(from, MessageType::plan_response, m.request_id, c->chunks, &missing);
}

dlc::v1::StatusResponse PlanServer::status() const {
  dlc::v1::StatusResponse s;
  s.set_schema_version(1);
  s.set_server_version(kServerVersion);
  s.set_uptime_s(ms_since(started_) / 1000.0);
  metrics_.to_proto(&s);
  s.set_queue_depth(static_cast<std::uint32_t>(pool_.queue_depth()));
  s.set_queue_capacity(static_cast<std::uint32_t>(pool_.capacity()));
  s.set_solver_threads(static_cast<std::uint32_t>(config_.solver_threads));
  s.set_cache_entries(static_cast<std::uint32_t>(cache_.size()));
  return s;
}

void PlanServer::on_status_request(const dlc::protocol::Message& m, const udp::endpoint& from) {
  dlc::v1::StatusRequest req;
  if (!req.ParseFromString(m.bytes)) {
    metrics_.drops.count(DropReason::malformed_message);
    return;
  }
  ++metrics_.status_requests;
  dlc::v1::StatusResponse s = status();
  s.set_request_id(m.request_id);
  send_chunks(from, MessageType::status_response, m.request_id,
              dlc::protocol::split_message(s.SerializeAsString(), config_.max_datagram));
}

void PlanServer::send_chunks(const udp::endpoint& to, MessageType type, std::uint64_t id,
                             const std::vector<std::string>& chunks,
                             const std::vector<std::uint16_t>* indices) {
  const SendResult r =
      sender_.send(socket_.native_handle(), to.data(), static_cast<socklen_t>(to.size()), sealer_,
                   type, id, chunks, indices);
  metrics_.datagrams_sent += r.sent;
  metrics_.bytes_sent += r.bytes;
}

}  // namespace dlc::server
