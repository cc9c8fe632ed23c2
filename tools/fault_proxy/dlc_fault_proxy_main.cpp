// dlc_fault_proxy: a UDP proxy between robot clients and dlc_server that loses, duplicates,
// reorders, delays and corrupts datagrams in both directions (seeded), and reports what it did.
//   dlc_fault_proxy --listen PORT --server HOST:PORT [--loss P] [--duplicate P] [--reorder P]
//                   [--delay-ms D] [--jitter-ms J] [--corrupt P] [--seed S]
// Runs until SIGINT/SIGTERM, then prints its counters. Exit 0, or 2 for bad flags, 1 when it
// cannot bind or resolve.
#include <boost/asio.hpp>
#include <csignal>
#include <cstdio>
#include <functional>
#include <iostream>
#include <memory>
#include <thread>

#include "dlc_cli/options.hpp"
#include "dlc_fault/fault_proxy.hpp"
#include "dlc_protocol/host_port.hpp"

namespace {

void print_counts(const dlc::fault::ProxyCounts& c) {
  std::fprintf(stderr, "dlc_fault_proxy: client -> server: %s\n",
               dlc::fault::describe(c.to_server).c_str());
  std::fprintf(stderr, "dlc_fault_proxy: server -> client: %s\n",
               dlc::fault::describe(c.to_client).c_str());
  std::fprintf(stderr, "dlc_fault_proxy: %llu clients, %llu datagrams refused (client limit)\n",
               (unsigned long long)c.clients, (unsigned long long)c.refused_clients);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"UDP fault proxy: loss, duplication, reordering, delay and corruption, seeded"};
  dlc::cli::setup(app, "dlc_fault_proxy");
  dlc::fault::ProxyOptions options;
  dlc::fault::FaultSettings faults;
  std::string server;
  unsigned stats_interval_s = 0;
  app.add_option("--listen", options.listen_port, "UDP port to listen on (0 = any free port)")
      ->required()
      ->transform(dlc::cli::unsigned_in(0, 65535));
  app.add_option("--bind", options.listen_address, "address to listen on (default 127.0.0.1)");
  app.add_option("--server", server, "HOST:PORT of dlc_server")->required();
  app.add_option("--loss", faults.loss, "probability that a datagram is dropped")
      ->transform(dlc::cli::real_in(0, 1));
  app.add_option("--duplicate", faults.duplicate, "probability that a datagram is sent twice")
      ->transform(dlc::cli::real_in(0, 1));
  app.add_option("--reorder", faults.reorder,
                 "probability that a datagram is held back --reorder-ms, so later ones overtake "
                 "it")
      ->transform(dlc::cli::real_in(0, 1));
  app.add_option("--reorder-ms", faults.reorder_ms, "hold-back of a reordered datagram (ms)")
      ->transform(dlc::cli::real_in(0, 60000));
  app.add_option("--delay-ms", faults.delay_ms, "delay of every datagram (ms)")
      ->transform(dlc::cli::real_in(0, 60000));
  app.add_option("--jitter-ms", faults.jitter_ms, "extra uniform delay in [0, J] ms")
      ->transform(dlc::cli::real_in(0, 60000));
  app.add_option("--corrupt", faults.corrupt,
                 "probability that one bit at a random position is flipped")
      ->transform(dlc::cli::real_in(0, 1));
  app.add_option("--seed", options.seed, "seed of the decision stream")
      ->transform(dlc::cli::seed());
  app.add_option("--stats-interval", stats_interval_s,
                 "print the counters every S seconds (0 = only at exit)")
      ->transform(dlc::cli::unsigned_in(0, 86400));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (!dlc::protocol::parse_host_port(server, &options.server_host, &options.server_port)) {
    std::cerr << "dlc_fault_proxy: --server must be HOST:PORT, got '" << server << "'\n";
    return 2;
  }
  if (const std::string err = dlc::fault::validate(faults); !err.empty()) {
    std::cerr << "dlc_fault_proxy: " << err << "\n";
    return 2;
  }
  options.to_server = faults;
  options.to_client = faults;
  std::unique_ptr<dlc::fault::FaultProxy> proxy;
  try {
    proxy = std::make_unique<dlc::fault::FaultProxy>(options);
  } catch (const std::exception& e) {
    std::cerr << "dlc_fault_proxy: " << e.what() << "\n";
    return 1;
  }
  std::fprintf(stderr,
               "dlc_fault_proxy: listening on %s:%u -> %s (%s, both directions, seed %llu)\n",
               options.listen_address.c_str(), proxy->port(), server.c_str(),
               dlc::fault::describe(faults).c_str(), (unsigned long long)options.seed);
  proxy->start();

  boost::asio::io_context signal_io;
  boost::asio::signal_set signals(signal_io, SIGINT, SIGTERM);
  signals.async_wait([&](const boost::system::error_code&, int) { signal_io.stop(); });
  boost::asio::steady_timer stats_timer(signal_io);
  std::function<void()> schedule_stats = [&] {
    if (stats_interval_s == 0) return;
    stats_timer.expires_after(std::chrono::seconds(stats_interval_s));
    stats_timer.async_wait([&](const boost::system::error_code& ec) {
      if (ec) return;
      print_counts(proxy->counts());
      schedule_stats();
    });
  };
  schedule_stats();
  signal_io.run();
  proxy->stop();
  print_counts(proxy->counts());
  return 0;
}
