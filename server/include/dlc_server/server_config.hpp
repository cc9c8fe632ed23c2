#pragma once
// Server settings: defaults, then the YAML config file (--config), then command-line flags.
#include <chrono>
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace dlc::server {

struct ConfigError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Upper bounds of the settings that start threads or hold requests: far above any useful value,
// low enough that a typo cannot exhaust the machine.
constexpr std::size_t kMaxSolverThreads = 256;
constexpr std::size_t kMaxQueue = 100000;

struct ServerConfig {
  std::string bind = "127.0.0.1";
  std::uint16_t port = 7600;        // 0 = an ephemeral port (tests)
  std::string data_dir;             // library_data; empty = the build's default
  std::string library_dir;          // pre-motion library; empty = <data_dir>/premotion if present
  bool use_library = true;          // false: no library (every plan cold)
  std::string key_file;             // one robot's key; empty (and no key_dir) = default_key_path()
  std::string key_dir;              // a key per robot, DIR/ROBOT.key (dlc_keys); excludes key_file
  std::size_t solver_threads = 1;   // concurrent solves
  std::size_t planner_threads = 0;  // fitness threads per solve; 0 = cores / solver_threads
  std::size_t queue = 8;            // requests waiting for a solver (>= 1); more are answered busy
  std::uint32_t default_deadline_ms = 2000;
  std::uint32_t max_deadline_ms = 10000;
  std::size_t max_datagram = 1400;
  std::size_t cache_entries = 256;
  std::size_t cache_bytes = 64u << 20;
  std::chrono::seconds cache_ttl{60};
  std::chrono::milliseconds reassembly_timeout{2000};
  std::size_t max_partial_messages = 64;
  std::size_t max_partial_bytes = 16u << 20;
  // Per robot key: partial messages and bytes the reassembler holds, requests queued or solving.
  std::size_t max_partial_messages_per_key = 8;
  std::size_t max_partial_bytes_per_key = 1u << 20;
  std::size_t max_solves_per_key = 2;
  std::size_t max_request_bytes = 64u << 10;  // a reassembled request message
  // Accepted difference between a datagram's timestamp and the server's clock, either way.
  std::chrono::seconds freshness_window{10};
  std::size_t max_sessions_per_key = 1024;  // client sessions per key within the window
  // SCHED_FIFO priority of the I/O thread (1..99; 0 = normal scheduling): it then runs as soon as
  // a datagram arrives or a solve finishes, not when the machine's load gives it a time slice.
  // The solver threads keep normal scheduling.
  int io_priority = 0;
};

// Applies a YAML file's keys onto config (unknown keys, a key given twice and bad values:
// ConfigError naming the file and the key). Keys: bind, port, data_dir, library_dir, use_library,
// key_file, solver_threads, planner_threads, queue, default_deadline_ms, max_deadline_ms,
// max_datagram, cache_entries, cache_megabytes, cache_ttl_s, reassembly_timeout_ms,
// max_partial_messages, max_partial_megabytes, io_priority, key_dir, max_partial_messages_per_key,
// max_partial_kilobytes_per_key, max_solves_per_key, max_request_kilobytes, freshness_window_s,
// max_sessions_per_key.
void apply_config_file(const std::string& path, ServerConfig* config);
// Empty when the config is usable, otherwise what is wrong (bind address, ranges, directories).
std::string validate(const ServerConfig& config);

}  // namespace dlc::server
