#include "dlc_server/server_config.hpp"

#include <yaml-cpp/yaml.h>

#include <boost/asio/ip/address.hpp>
#include <filesystem>
#include <set>

namespace dlc::server {
namespace {

template <typename T>
T get(const YAML::Node& node, const std::string& path, const std::string& key) {
  if (node.IsNull()) throw ConfigError("config " + path + ": key '" + key + "' has no value");
  try {
    return node.as<T>();
  } catch (const YAML::Exception&) {
    throw ConfigError("config " + path + ": key '" + key + "': invalid value '" + YAML::Dump(node) +
                      "'");
  }
}

// A size given in kilobytes or megabytes (unit_shift 10 or 20), refused above max_units before it
// is scaled, so that a huge value cannot wrap around to a small one.
std::size_t get_scaled(const YAML::Node& node, const std::string& path, const std::string& key,
                       int unit_shift, std::size_t max_units) {
  const auto units = get<std::size_t>(node, path, key);
  if (units > max_units)
    throw ConfigError("config " + path + ": key '" + key + "': " + std::to_string(units) +
                      " is above the largest allowed, " + std::to_string(max_units));
  return units << unit_shift;
}

}  // namespace

void apply_config_file(const std::string& path, ServerConfig* c) {
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::BadFile&) {
    throw ConfigError("config " + path + ": cannot open file");
  } catch (const YAML::Exception& e) {
    throw ConfigError("config " + path + ": invalid YAML: " + e.what());
  }
  if (root.IsNull()) return;
  if (!root.IsMap()) throw ConfigError("config " + path + ": expected a mapping of keys");
  std::set<std::string> seen;
  for (const auto& kv : root) {
    const std::string key = kv.first.as<std::string>();
    // YAML readers disagree on which of two equal keys wins: refuse the ambiguity.
    if (!seen.insert(key).second)
      throw ConfigError("config " + path + ": key '" + key + "' appears more than once");
    const YAML::Node& v = kv.second;
    if (key == "bind")
      c->bind = get<std::string>(v, path, key);
    else if (key == "port")
      c->port = get<std::uint16_t>(v, path, key);
    else if (key == "data_dir")
      c->data_dir = get<std::string>(v, path, key);
    else if (key == "library_dir")
      c->library_dir = get<std::string>(v, path, key);
    else if (key == "use_library")
      c->use_library = get<bool>(v, path, key);
    else if (key == "key_file")
      c->key_file = get<std::string>(v, path, key);
    else if (key == "solver_threads")
      c->solver_threads = get<std::size_t>(v, path, key);
    else if (key == "planner_threads")
      c->planner_threads = get<std::size_t>(v, path, key);
    else if (key == "queue")
      c->queue = get<std::size_t>(v, path, key);
    else if (key == "default_deadline_ms")
      c->default_deadline_ms = get<std::uint32_t>(v, path, key);
    else if (key == "max_deadline_ms")
      c->max_deadline_ms = get<std::uint32_t>(v, path, key);
    else if (key == "max_datagram")
      c->max_datagram = get<std::size_t>(v, path, key);
    else if (key == "cache_entries")
      c->cache_entries = get<std::size_t>(v, path, key);
    else if (key == "cache_megabytes")
      c->cache_bytes = get_scaled(v, path, key, 20, 16384);
    else if (key == "cache_ttl_s")
      c->cache_ttl = std::chrono::seconds(get<std::uint32_t>(v, path, key));
    else if (key == "reassembly_timeout_ms")
      c->reassembly_timeout = std::chrono::milliseconds(get<std::uint32_t>(v, path, key));
    else if (key == "max_partial_messages")
      c->max_partial_messages = get<std::size_t>(v, path, key);
    else if (key == "max_partial_megabytes")
      c->max_partial_bytes = get_scaled(v, path, key, 20, 16384);
    else if (key == "io_priority")
      c->io_priority = get<int>(v, path, key);
    else if (key == "key_dir")
      c->key_dir = get<std::string>(v, path, key);
    else if (key == "max_partial_messages_per_key")
      c->max_partial_messages_per_key = get<std::size_t>(v, path, key);
    else if (key == "max_partial_kilobytes_per_key")
      c->max_partial_bytes_per_key = get_scaled(v, path, key, 10, std::size_t{16} << 20);
    else if (key == "max_solves_per_key")
      c->max_solves_per_key = get<std::size_t>(v, path, key);
    else if (key == "max_request_kilobytes")
      c->max_request_bytes = get_scaled(v, path, key, 10, 8192);
    else if (key == "freshness_window_s")
      c->freshness_window = std::chrono::seconds(get<std::uint32_t>(v, path, key));
    else if (key == "max_sessions_per_key")
      c->max_sessions_per_key = get<std::size_t>(v, path, key);
    else
      throw ConfigError("config " + path + ": unknown key '" + key + "'");
  }
}

std::string validate(const ServerConfig& c) {
  namespace fs = std::filesystem;
  boost::system::error_code address_error;
  boost::asio::ip::make_address(c.bind, address_error);
  if (address_error) return "bind address '" + c.bind + "' is not an IP address";
  if (c.solver_threads < 1 || c.solver_threads > kMaxSolverThreads)
    return "threads must be within [1, " + std::to_string(kMaxSolverThreads) + "]";
  if (c.planner_threads > kMaxSolverThreads)
    return "planner_threads must be within [0, " + std::to_string(kMaxSolverThreads) + "]";
  // A queue of 0 would answer every plan request busy.
  if (c.queue < 1 || c.queue > kMaxQueue)
    return "queue must be within [1, " + std::to_string(kMaxQueue) + "]";
  if (c.max_datagram < 132 || c.max_datagram > 65507)
    return "max_datagram must be within [132, 65507] bytes";
  if (c.default_deadline_ms < 1 || c.max_deadline_ms < 1)
    return "default_deadline_ms and max_deadline_ms must be at least 1";
  if (c.default_deadline_ms > c.max_deadline_ms)
    return "default_deadline_ms exceeds max_deadline_ms";
  if (c.max_partial_messages < 1) return "max_partial_messages must be at least 1";
  if (c.io_priority < 0 || c.io_priority > 99) return "io_priority must be within [0, 99]";
  if (!c.key_dir.empty() && !c.key_file.empty())
    return "--key-dir (key_dir) and --key-file (key_file) exclude each other";
  if (c.max_partial_messages_per_key < 1 || c.max_solves_per_key < 1 || c.max_sessions_per_key < 1)
    return "max_partial_messages_per_key, max_solves_per_key and max_sessions_per_key must be at "
           "least 1";
  if (c.max_request_bytes < 1024 || c.max_request_bytes > (8u << 20))
    return "max_request_kilobytes must be within [1, 8192]";
  if (c.freshness_window.count() < 1 || c.freshness_window.count() > 3600)
    return "freshness_window_s must be within [1, 3600]";
  if (!c.use_library && !c.library_dir.empty())
    return "--library (library_dir) and --no-library (use_library: false) exclude each other";
  std::error_code ec;
  if (!c.data_dir.empty() && !fs::is_directory(c.data_dir, ec))
    return "data directory " + c.data_dir + " does not exist or is not a directory";
  if (!c.library_dir.empty() && !fs::is_directory(c.library_dir, ec))
    return "library directory " + c.library_dir + " does not exist or is not a directory";
  return "";
}

}  // namespace dlc::server
