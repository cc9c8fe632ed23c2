#pragma once
// Shared helpers of the loopback tests: a fixed test key, an in-process plan server on an
// ephemeral loopback port, client options pointing at it and a cheap plan request.
#include <chrono>
#include <cstdint>

#include "dlc_client/plan_client.hpp"
#include "dlc_protocol/auth.hpp"
#include "dlc_server/plan_server.hpp"
#include "dlc_server/planner_solver.hpp"
#include "test_support.hpp"

namespace dlc_test {

inline dlc::protocol::Key key_a() {
  dlc::protocol::Key k;
  for (std::size_t i = 0; i < k.size(); ++i) k[i] = static_cast<std::uint8_t>(3 * i + 1);
  return k;
}

inline dlc::server::ServerConfig loopback_config() {
  dlc::server::ServerConfig c;
  c.bind = "127.0.0.1";
  c.port = 0;
  c.solver_threads = 1;
  c.planner_threads = 2;
  return c;
}

inline dlc::client::ClientOptions client_options(std::uint16_t port,
                                                 const dlc::protocol::Key& key) {
  dlc::client::ClientOptions o;
  o.host = "127.0.0.1";
  o.port = port;
  o.key = key;
  o.timeout = std::chrono::milliseconds(8000);
  return o;
}

inline dlc::v1::PlanRequest vertical_jump_request() {
  dlc::v1::PlanRequest r;
  r.set_motion("vertical_jump");
  r.mutable_target()->set_apex(0.6);
  r.set_seed(1);
  return r;
}

// A PlanServer with key_a() serving on a background thread; the real planner unless solve is
// given.
struct LoopbackServer {
  explicit LoopbackServer(const dlc::server::ServerConfig& config = loopback_config(),
                          const dlc::server::SolveFn& solve = {})
      : server(config, key_a(),
               solve ? solve : dlc::server::make_planner_solver(context(), config.planner_threads),
               dlc::server::make_request_preparer(context())) {
    server.start();
  }
  dlc::server::PlanServer server;
};

}  // namespace dlc_test
