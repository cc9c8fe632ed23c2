// dlc_server: the UDP plan server (protocol dlc.v2, proto/README.md).
// Exit codes: 0 clean shutdown (SIGINT/SIGTERM), 2 bad option or config, 1 start-up failure
// (key file, data files, socket).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "dlc/premotion_library.hpp"
#include "dlc/robot_model.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_protocol/key_dir.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_protocol/realtime.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "dlc_server/plan_server.hpp"
#include "dlc_server/planner_solver.hpp"
#include "dlc_server/server_config.hpp"

namespace {

// The robots' keys: a key directory, or one key file (created on first start). Throws naming the
// file.
dlc::protocol::KeyRing load_keys(dlc::server::ServerConfig& config) {
  dlc::protocol::KeyRing keys;
  if (!config.key_dir.empty()) {
    keys = dlc::protocol::load_key_ring(config.key_dir);
    std::fprintf(stderr, "dlc_server: %zu robot keys from %s:", keys.size(),
                 config.key_dir.c_str());
    for (std::size_t k = 0; k < keys.size(); ++k)
      std::fprintf(stderr, " %s (%08x)", keys.at(k).name().c_str(), keys.at(k).id());
    std::fprintf(stderr, "\n");
  } else {
    if (config.key_file.empty()) config.key_file = dlc::protocol::default_key_path();
    bool created = false;
    const dlc::protocol::Key key =
        dlc::protocol::load_or_create_key_file(config.key_file, &created);
    const std::string name = std::filesystem::path(config.key_file).stem().string();
    keys.add(dlc::protocol::RobotKey(key, name.empty() ? "robot" : name));
    std::fprintf(stderr, "dlc_server: %s key file %s (robot %s, key id %08x)\n",
                 created ? "created new" : "using", config.key_file.c_str(),
                 keys.at(0).name().c_str(), keys.at(0).id());
  }
  return keys;
}

// The library: the one asked for must load; the shipped one is used when it is there. nullptr:
// every plan is cold. Throws when it does not load.
const dlc::PremotionLibrary* load_library(const dlc::server::ServerConfig& config,
                                          const dlc::PlannerContext& ctx,
                                          dlc::PremotionLibrary* library) {
  if (!config.use_library) {
    std::fprintf(stderr, "dlc_server: --no-library: every plan is cold\n");
    return nullptr;
  }
  const bool asked = !config.library_dir.empty();
  const std::string dir = asked ? config.library_dir : config.data_dir + "/premotion";
  if (!asked && !std::filesystem::exists(dlc::PremotionLibrary::index_path(dir))) {
    std::fprintf(stderr, "dlc_server: no pre-motion library at %s: every plan is cold\n",
                 dir.c_str());
    return nullptr;
  }
  const auto t0 = std::chrono::steady_clock::now();
  *library = dlc::PremotionLibrary::load(dir, ctx.model.hash());
  const double ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::fprintf(stderr, "dlc_server: pre-motion library %s: %zu entries, loaded in %.1f ms\n",
               dlc::PremotionLibrary::index_path(dir).c_str(), library->size(), ms);
  return library;
}

// The address and threads served, and the socket buffers the kernel granted.
void announce(const dlc::server::PlanServer& server, const dlc::server::ServerConfig& config) {
  std::fprintf(stderr,
               "dlc_server: listening on %s:%u (%zu solver threads x %zu planner threads, queue "
               "%zu, deadline default %u ms, max %u ms)\n",
               config.bind.c_str(), server.port(), config.solver_threads, config.planner_threads,
               config.queue, config.default_deadline_ms, config.max_deadline_ms);
  const auto buffers = server.socket_buffers();
  std::fprintf(stderr,
               "dlc_server: socket buffers %zu kB receive, %zu kB send (asked %d kB each)%s\n",
               buffers.receive / 1024, buffers.send / 1024, dlc::server::kSocketBufferBytes / 1024,
               buffers.send < std::size_t{dlc::server::kSocketBufferBytes}
                   ? "; the kernel capped them: raise net.core.wmem_max and net.core.rmem_max "
                     "so that bursts of chunks are not dropped"
                   : "");
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DLC plan server: plans jumps for robots over encrypted UDP (protocol dlc.v2)"};
  dlc::cli::setup(app, "dlc_server");
  // Optional values keep the config file's settings unless a flag is given, so the defaults shown
  // by --help are the config's.
  const dlc::server::ServerConfig defaults;
  std::string config_file;
  std::optional<std::string> bind, data_dir, library_dir, key_file, key_dir;
  std::optional<std::uint16_t> port;
  std::optional<std::size_t> threads, queue;
  std::optional<int> io_priority;
  app.add_option("--config", config_file, "YAML config file (server.yaml); flags override it");
  app.add_option("--bind", bind, "address to listen on (default " + defaults.bind + ")");
  app.add_option("--port", port,
                 "UDP port (default " + std::to_string(defaults.port) + "; 0 = any free port)")
      ->transform(dlc::cli::unsigned_in(0, 65535));
  app.add_option("--data-dir", data_dir, "library_data directory (robot, motions, C-space)");
  app.add_option("--library", library_dir,
                 "pre-motion library directory for warm starts (default: the shipped "
                 "library_data/premotion, when present)");
  bool no_library = false;
  app.add_flag("--no-library", no_library, "no pre-motion library: every plan is cold");
  app.add_option("--threads", threads,
                 "solver threads, i.e. concurrent solves (default " +
                     std::to_string(defaults.solver_threads) + ")")
      ->transform(dlc::cli::unsigned_in(1, dlc::server::kMaxSolverThreads));
  app.add_option("--key-file", key_file,
                 "one robot's key (default $XDG_CONFIG_HOME/dlc/psk.key or ~/.config/dlc/psk.key, "
                 "created on first start); a missing file in an existing directory is created, "
                 "one in a missing directory only with --create-key");
  bool create_key = false;
  app.add_flag("--create-key", create_key,
               "create the key file, and its missing directories (mode 0700), when it does not "
               "exist; every robot then needs a copy of the new key");
  app.add_option("--key-dir", key_dir,
                 "a key per robot: every DIR/ROBOT.key (made with dlc_keys add ROBOT --key-dir "
                 "DIR); excludes --key-file");
  app.add_option("--queue", queue,
                 "requests that may wait for a solver (default " + std::to_string(defaults.queue) +
                     "); more are answered busy")
      ->transform(dlc::cli::unsigned_in(1, dlc::server::kMaxQueue));
  app.add_option("--io-priority", io_priority,
                 "SCHED_FIFO priority (1-99) of the I/O thread, which receives, seals and sends "
                 "the datagrams (needs CAP_SYS_NICE; default 0 = normal scheduling)")
      ->transform(dlc::cli::signed_in(0, 99));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  dlc::server::ServerConfig config;
  try {
    if (!config_file.empty()) dlc::server::apply_config_file(config_file, &config);
  } catch (const std::exception& e) {
    std::cerr << "dlc_server: " << e.what() << "\n";
    return 2;
  }
  if (bind) config.bind = *bind;
  if (port) config.port = *port;
  if (data_dir) config.data_dir = *data_dir;
  if (library_dir) config.library_dir = *library_dir;
  if (no_library) config.use_library = false;
  if (key_file) config.key_file = *key_file;
  if (key_dir) config.key_dir = *key_dir;
  if (threads) config.solver_threads = *threads;
  if (queue) config.queue = *queue;
  if (io_priority) config.io_priority = *io_priority;
  if (config.data_dir.empty()) config.data_dir = dlc::default_data_dir();
  if (const std::string err = dlc::server::validate(config); !err.empty()) {
    std::cerr << "dlc_server: " << err << "\n";
    return 2;
  }
  if (config.planner_threads == 0)
    config.planner_threads =
        std::max<std::size_t>(1, std::thread::hardware_concurrency() / config.solver_threads);

  // A key file named on purpose (flag or config) in a directory that does not exist is most
  // likely a mistyped path: creating it would start the server with a key no robot has.
  const bool key_file_named = !config.key_file.empty();
  if (create_key && !config.key_dir.empty())
    return dlc::cli::bad_input("dlc_server",
                               "--create-key makes a --key-file; with --key-dir add robot keys "
                               "with dlc_keys add ROBOT --key-dir DIR");
  if (config.key_dir.empty() && key_file_named && !create_key) {
    const std::filesystem::path path(config.key_file);
    const std::filesystem::path dir = path.has_parent_path() ? path.parent_path() : ".";
    std::error_code ec;
    if (!std::filesystem::exists(std::filesystem::symlink_status(path, ec)) &&
        !std::filesystem::is_directory(dir, ec))
      return dlc::cli::bad_input(
          "dlc_server", "--key-file " + config.key_file + ": directory " + dir.string() +
                            " does not exist (a mistyped path?); pass --create-key to create it "
                            "and a new key, which every robot then needs a copy of");
  }
  dlc::protocol::KeyRing keys;
  try {
    keys = load_keys(config);
  } catch (const std::exception& e) {
    std::cerr << "dlc_server: " << e.what() << "\n";
    return 1;
  }
  dlc::PlannerContext ctx;
  try {
    ctx = dlc::PlannerContext::load(config.data_dir);
  } catch (const std::exception& e) {
    std::cerr << "dlc_server: data directory " << config.data_dir << ": " << e.what() << "\n";
    return 1;
  }
  dlc::PremotionLibrary library;
  const dlc::PremotionLibrary* library_used = nullptr;
  try {
    library_used = load_library(config, ctx, &library);
  } catch (const std::exception& e) {
    std::cerr << "dlc_server: cannot use the pre-motion library (" << e.what()
              << "); fix or rebuild it (dlc_library check), or start with --no-library\n";
    return 1;
  }
  try {
    dlc::server::PlanServer server(
        config, keys, dlc::server::make_planner_solver(ctx, config.planner_threads, library_used),
        dlc::server::make_request_preparer(ctx));
    dlc::v1::RobotLimits robot;
    dlc::server::encode_robot(ctx.model, &robot);
    server.set_robot(robot);
    announce(server, config);
    // The I/O thread is this one; the solver threads, started by the constructor, keep normal
    // scheduling.
    if (config.io_priority > 0) {
      const std::string err = dlc::protocol::set_realtime_priority(config.io_priority);
      if (err.empty())
        std::fprintf(stderr, "dlc_server: I/O thread at SCHED_FIFO priority %d\n",
                     config.io_priority);
      else
        std::fprintf(stderr, "dlc_server: I/O thread keeps normal scheduling: %s\n", err.c_str());
    }
    server.run(true);
    std::fprintf(stderr, "dlc_server: shutting down\n");
    server.stop();
    std::fprintf(stderr, "%s", server.metrics().report().c_str());
  } catch (const std::exception& e) {
    std::cerr << "dlc_server: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
