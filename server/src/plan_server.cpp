#include "dlc_server/plan_server.hpp"

#include <algorithm>
#include <cstdio>
#include <functional>
#include <stdexcept>

#include "dlc_protocol/chunker.hpp"
#include "dlc_protocol/legacy_v1.hpp"

namespace dlc::server {

namespace asio = boost::asio;
using dlc::protocol::DropReason;
using dlc::protocol::MessageType;

namespace {

dlc::protocol::ReassemblerOptions reassembly_options(const ServerConfig& c, std::size_t keys) {
  dlc::protocol::ReassemblerOptions o;
  // The global bounds never bind before every key has its own share: one robot filling its
  // share cannot take another's.
  o.max_partial_messages = std::max(c.max_partial_messages, c.max_partial_messages_per_key * keys);
  o.max_partial_bytes = std::max(c.max_partial_bytes, c.max_partial_bytes_per_key * keys);
  o.max_partial_messages_per_key = c.max_partial_messages_per_key;
  o.max_partial_bytes_per_key = c.max_partial_bytes_per_key;
  o.max_message_bytes = c.max_request_bytes;
  o.max_chunk_payload = c.max_datagram - dlc::protocol::kOverhead;
  o.timeout = c.reassembly_timeout;
  return o;
}

dlc::protocol::OpenerOptions opener_options(const ServerConfig& c) {
  dlc::protocol::OpenerOptions o;
  o.max_datagram = c.max_datagram;
  o.freshness.check_time = true;
  o.freshness.window_us =
      std::chrono::duration_cast<std::chrono::microseconds>(c.freshness_window).count();
  // Nothing sealed before this server started is fresh: a request captured before a restart is
  // refused after it, whatever its age.
  o.freshness.not_before_us = dlc::protocol::wall_clock_us();
  o.freshness.max_sessions_per_key = c.max_sessions_per_key;
  return o;
}

dlc::protocol::KeyRing ring_of(const dlc::protocol::Key& key) {
  return dlc::protocol::KeyRing(dlc::protocol::RobotKey(key, "robot"));
}

std::string endpoint_text(const boost::asio::ip::udp::endpoint& e) {
  return e.address().to_string() + ":" + std::to_string(e.port());
}

// Bytes of the datagrams that carry chunks (header and tag each).
std::size_t datagram_bytes(const std::vector<std::string>& chunks,
                           const std::vector<std::uint16_t>* indices = nullptr) {
  std::size_t n = 0;
  if (indices) {
    for (const auto i : *indices) n += chunks[i].size() + dlc::protocol::kOverhead;
  } else {
    for (const auto& c : chunks) n += c.size() + dlc::protocol::kOverhead;
  }
  return n;
}

double ms_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

std::uint64_t hash_bytes(const std::string& s) {
  return std::hash<std::string>{}(s);
}

}  // namespace

PlanServer::PlanServer(const ServerConfig& config, const dlc::protocol::Key& key, SolveFn solve,
                       PrepareFn prepare)
    : PlanServer(config, ring_of(key), std::move(solve), std::move(prepare)) {}

PlanServer::PlanServer(const ServerConfig& config, const dlc::protocol::KeyRing& keys,
                       SolveFn solve, PrepareFn prepare)
    : config_(config),
      solve_(std::move(solve)),
      prepare_(std::move(prepare)),
      socket_(io_),
      timer_(io_),
      keys_(keys),
      opener_(keys, opener_options(config)),
      reassembler_(reassembly_options(config, keys.size())),
      cache_(config.cache_entries, config.cache_bytes, config.cache_ttl),
      legacy_sender_id_(static_cast<std::uint32_t>(dlc::protocol::random_session() | 1u)),
      pool_(config.solver_threads, config.queue),
      sender_(config.max_datagram),
      buffer_(config.max_datagram + 1),
      started_(Clock::now()) {
  if (keys.empty()) throw std::runtime_error("the server needs at least one robot key");
  const std::uint64_t session = dlc::protocol::random_session();
  for (std::size_t k = 0; k < keys.size(); ++k) {
    robots_.push_back(Robot{dlc::protocol::Sealer(keys.at(k), session), 0});
    auto m = std::make_unique<RobotMetrics>();
    m->name = keys.at(k).name();
    m->key_id = keys.at(k).id();
    metrics_.robots.push_back(std::move(m));
  }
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

void PlanServer::refuse(std::uint32_t robot, DropReason reason) {
  metrics_.drops.count(reason);
  metrics_.robots[robot]->refused.count(reason);
}

void PlanServer::count_reassembly_drops(std::uint32_t robot) {
  if (reassembly_drops_.total() == 0) return;
  metrics_.drops.add(reassembly_drops_);
  metrics_.robots[robot]->refused.add(reassembly_drops_);
  reassembly_drops_.reset();
}

void PlanServer::on_datagram(std::size_t n) {
  ++metrics_.datagrams_received;
  metrics_.bytes_received += n;
  if (dlc::protocol::is_legacy_v1(buffer_.data(), n)) {
    on_legacy_datagram(n);
    return;
  }
  const auto d = opener_.open(buffer_.data(), n, metrics_.drops);
  if (!d) {  // counted; never answered
    metrics_.bytes_dropped += n;
    if (const int k = opener_.last_refused_key(); k >= 0)
      metrics_.robots[static_cast<std::size_t>(k)]->refused.count(opener_.last_refused_reason());
    return;
  }
  RobotMetrics& robot = *metrics_.robots[d->key];
  ++robot.datagrams_received;
  robot.bytes_received += n;
  const auto t = d->header.type;
  if (!dlc::protocol::is_to_server(t)) {
    refuse(d->key, DropReason::unexpected_type);
    return;
  }
  auto m = reassembler_.add(*d, Clock::now(), reassembly_drops_);
  count_reassembly_drops(d->key);
  if (m) on_message(*m, from_);
}

void PlanServer::on_legacy_datagram(std::size_t n) {
  const auto d = dlc::protocol::open_legacy_v1(keys_, buffer_.data(), n);
  if (!d) {  // not authentic under any key: as every unauthenticated datagram, never answered
    metrics_.drops.count(DropReason::bad_version);
    metrics_.bytes_dropped += n;
    return;
  }
  refuse(d->key, DropReason::old_version);
  // One answer per v1 sender id and server run, to plan requests only.
  if (d->type != MessageType::plan_request || d->request_id == 0) return;
  if (legacy_answered_.size() >= kMaxLegacyAnswers || !legacy_answered_.insert(d->sender_id).second)
    return;
  dlc::v1::PlanResponse r;
  r.set_request_id(d->request_id);
  r.set_schema_version(1);
  r.set_status(dlc::v1::STATUS_BAD_REQUEST);
  r.set_error(std::string("protocol dlc.v1 is no longer served: this server speaks dlc.v2 (") +
              kServerVersion +
              "); upgrade the client (proto/README.md, Migration) and give it its robot key");
  const auto datagram = dlc::protocol::seal_legacy_v1(
      keys_.at(d->key).master(), MessageType::plan_response, legacy_sender_id_, legacy_sequence_++,
      d->request_id, r.SerializeAsString());
  boost::system::error_code ec;
  socket_.send_to(asio::buffer(datagram), from_, 0, ec);
  if (!ec) {
    ++metrics_.datagrams_sent;
    metrics_.bytes_sent += datagram.size();
    ++metrics_.robots[d->key]->datagrams_sent;
    metrics_.robots[d->key]->bytes_sent += datagram.size();
  }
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
  RobotMetrics& robot = *metrics_.robots[m.key];
  dlc::v1::PlanRequest request;
  if (!request.ParseFromString(m.bytes)) {
    refuse(m.key, DropReason::malformed_message);
    return;
  }
  ++metrics_.requests;
  ++robot.requests;
  const CacheKey key{m.key, m.request_id};
  const std::uint64_t id = m.request_id;
  const std::uint64_t hash = hash_bytes(m.bytes);
  auto bad = [&](const std::string& why) {
    ++metrics_.bad_requests;
    ++robot.bad_requests;
    dlc::v1::PlanResponse r;
    r.set_status(dlc::v1::STATUS_BAD_REQUEST);
    r.set_error(why);
    reply(from, key, std::move(r), arrival, false, hash);
  };
  if (request.request_id() != id) {
    bad("request_id " + std::to_string(request.request_id()) +
        " differs from the datagram header's " + std::to_string(id));
    return;
  }
  if (CachedResponse* c = cache_.find(key, arrival)) {
    // Retries are answered to the address that asked only, and within the request's budget.
    if (c->requester != endpoint_text(from)) {
      refuse(m.key, DropReason::foreign_sender);
      return;
    }
    if (c->request_hash != hash) {
      bad("request_id " + std::to_string(id) + " was already used for a different request");
      return;
    }
    const std::size_t cost = datagram_bytes(c->chunks);
    if (cost > c->budget_bytes) {
      refuse(m.key, DropReason::send_budget);
      return;
    }
    c->budget_bytes -= cost;
    ++metrics_.cache_hits;
    ++robot.cache_hits;
    send_chunks(from, m.key, MessageType::plan_response, id, c->chunks);
    metrics_.service_ms.add(ms_since(arrival));
    return;
  }
  if (auto it = in_flight_.find(key); it != in_flight_.end()) {
    if (it->second.client != from) {
      refuse(m.key, DropReason::foreign_sender);
      return;
    }
    ++metrics_.in_progress_retries;
    return;
  }
  // Parsed and validated here, once: the job carries the result to the solver.
  std::shared_ptr<const PreparedRequest> prepared;
  if (prepare_) {
    prepared = prepare_(request);
    if (!prepared->error.empty()) {
      bad(prepared->error);
      return;
    }
  }
  std::uint32_t deadline_ms =
      request.deadline_ms() ? request.deadline_ms() : config_.default_deadline_ms;
  if (deadline_ms > config_.max_deadline_ms) deadline_ms = config_.max_deadline_ms;
  const auto deadline = arrival + std::chrono::milliseconds(deadline_ms);
  auto busy = [&](const std::string& why) {
    ++metrics_.busy;
    ++robot.busy;
    dlc::v1::PlanResponse r;
    r.set_status(dlc::v1::STATUS_BUSY);
    r.set_error(why);
    reply(from, key, std::move(r), arrival, false, hash);
  };
  Robot& owner = robots_[m.key];
  if (owner.solves >= config_.max_solves_per_key) {
    busy("server busy for robot '" + robot.name + "': " + std::to_string(owner.solves) +
         " of its requests are queued or solving (at most " +
         std::to_string(config_.max_solves_per_key) +
         " per robot); retry later with the same request id");
    return;
  }
  in_flight_[key] = InFlight{from, hash, arrival};
  auto job = [this, key, deadline, arrival, request = std::move(request),
              prepared = std::move(prepared)] {
    dlc::v1::PlanResponse response;
    const double queue_ms = ms_since(arrival);
    if (Clock::now() >= deadline) {
      response.set_status(dlc::v1::STATUS_DEADLINE_EXCEEDED);
      response.set_error("the deadline passed while the request waited for a solver");
    } else {
      ++metrics_.solves;
      ++metrics_.robots[key.key]->solves;
      const auto solve_start = Clock::now();
      try {
        response = solve_(request, prepared.get(), deadline);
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
    asio::post(io_, [this, key, r = std::move(response)]() mutable { finish(key, std::move(r)); });
  };
  // The queue ahead, at the recent solve time per request and solver thread: when the deadline
  // would pass before a solver is free, busy now is more use to the client than a late refusal.
  const double expected_wait_ms = static_cast<double>(pool_.queue_depth()) *
                                  recent_solve_ms_.load() /
                                  static_cast<double>(std::max<std::size_t>(pool_.threads(), 1));
  const bool queue_too_long = expected_wait_ms > static_cast<double>(deadline_ms);
  if (queue_too_long || !pool_.try_submit(std::move(job))) {
    in_flight_.erase(key);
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
    busy(why);
    return;
  }
  ++owner.solves;
  ++robot.solves_in_progress;
}

void PlanServer::finish(CacheKey key, dlc::v1::PlanResponse response) {
  Robot& owner = robots_[key.key];
  if (owner.solves > 0) --owner.solves;
  --metrics_.robots[key.key]->solves_in_progress;
  const auto it = in_flight_.find(key);
  if (it == in_flight_.end()) return;
  const InFlight f = it->second;
  in_flight_.erase(it);
  if (response.status() == dlc::v1::STATUS_BAD_REQUEST) {
    ++metrics_.bad_requests;
    ++metrics_.robots[key.key]->bad_requests;
  }
  if (response.status() == dlc::v1::STATUS_DEADLINE_EXCEEDED) ++metrics_.deadline_exceeded;
  reply(f.client, key, std::move(response), f.arrival, true, f.request_hash);
}

void PlanServer::reply(const udp::endpoint& to, CacheKey key, dlc::v1::PlanResponse response,
                       Clock::time_point arrival, bool cache, std::uint64_t request_hash) {
  response.set_request_id(key.request_id);
  response.set_schema_version(1);
  if (response.has_summary()) response.mutable_summary()->set_server_ms(ms_since(arrival));
  const std::string bytes = response.SerializeAsString();
  CachedResponse entry;
  entry.request_hash = request_hash;
  entry.chunks = dlc::protocol::split_message(bytes, config_.max_datagram);
  entry.requester = endpoint_text(to);
  const std::size_t size = datagram_bytes(entry.chunks);
  entry.budget_bytes = kSendBudgetFactor * size - size;  // the first answer is sent now
  send_chunks(to, key.key, MessageType::plan_response, key.request_id, entry.chunks);
  metrics_.service_ms.add(ms_since(arrival));
  if (cache) cache_.put(key, std::move(entry), Clock::now());
}

void PlanServer::on_chunk_ack(const dlc::protocol::Message& m, const udp::endpoint& from) {
  dlc::v1::ChunkAck ack;
  if (!ack.ParseFromString(m.bytes) || ack.request_id() != m.request_id) {
    refuse(m.key, DropReason::malformed_message);
    return;
  }
  CachedResponse* c = cache_.find(CacheKey{m.key, m.request_id}, Clock::now());
  if (!c) return;  // nothing held for this robot's request id: nothing to send
  if (c->requester != endpoint_text(from)) {
    refuse(m.key, DropReason::foreign_sender);
    return;
  }
  if (ack.complete()) {
    ++metrics_.acks_complete;
    c->complete = true;
    return;
  }
  if (c->complete) return;  // acknowledged whole: later acks are stale
  // In range, each index once, at most kMaxMissingPerAck, and no more than the budget allows.
  std::vector<bool> named(c->chunks.size(), false);
  std::vector<std::uint16_t> missing;
  std::size_t cost = 0;
  bool over_budget = false;
  for (const std::uint32_t i : ack.missing()) {
    if (missing.size() >= kMaxMissingPerAck) break;
    if (i >= c->chunks.size() || named[i]) continue;
    named[i] = true;
    const std::size_t bytes = c->chunks[i].size() + dlc::protocol::kOverhead;
    if (cost + bytes > c->budget_bytes) {
      over_budget = true;
      break;
    }
    cost += bytes;
    missing.push_back(static_cast<std::uint16_t>(i));
  }
  if (over_budget) refuse(m.key, DropReason::send_budget);
  if (missing.empty()) return;
  c->budget_bytes -= cost;
  metrics_.retransmitted_chunks += missing.size();
  metrics_.robots[m.key]->retransmitted_chunks += missing.size();
  send_chunks(from, m.key, MessageType::plan_response, m.request_id, c->chunks, &missing);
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
  if (robot_) *s.mutable_robot() = *robot_;
  return s;
}

void PlanServer::on_status_request(const dlc::protocol::Message& m, const udp::endpoint& from) {
  dlc::v1::StatusRequest req;
  if (!req.ParseFromString(m.bytes)) {
    refuse(m.key, DropReason::malformed_message);
    return;
  }
  ++metrics_.status_requests;
  dlc::v1::StatusResponse s = status();
  s.set_request_id(m.request_id);
  auto chunks = dlc::protocol::split_message(s.SerializeAsString(), config_.max_datagram);
  const std::size_t budget = kStatusAnswerFactor * m.datagram_bytes;
  if (const std::size_t size = datagram_bytes(chunks); size > budget) {
    // Too long for what was received: say how long the request must be, in a short answer.
    dlc::v1::StatusResponse short_answer;
    short_answer.set_request_id(m.request_id);
    short_answer.set_schema_version(1);
    short_answer.set_status_request_bytes_needed(
        (size + kStatusAnswerFactor - 1) / kStatusAnswerFactor + 512);
    chunks = dlc::protocol::split_message(short_answer.SerializeAsString(), config_.max_datagram);
    if (datagram_bytes(chunks) > budget) {  // cannot happen for a parsed request; never amplify
      refuse(m.key, DropReason::send_budget);
      return;
    }
  }
  send_chunks(from, m.key, MessageType::status_response, m.request_id, chunks);
}

std::size_t PlanServer::send_chunks(const udp::endpoint& to, std::uint32_t robot, MessageType type,
                                    std::uint64_t id, const std::vector<std::string>& chunks,
                                    const std::vector<std::uint16_t>* indices) {
  const SendResult r =
      sender_.send(socket_.native_handle(), to.data(), static_cast<socklen_t>(to.size()),
                   robots_[robot].sealer, type, id, chunks, indices);
  metrics_.datagrams_sent += r.sent;
  metrics_.bytes_sent += r.bytes;
  metrics_.robots[robot]->datagrams_sent += r.sent;
  metrics_.robots[robot]->bytes_sent += r.bytes;
  return r.bytes;
}

}  // namespace dlc::server
