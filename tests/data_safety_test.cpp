// Data safety: damaged pre-motion libraries, data files and server configs are refused with a
// message that names the file (and the entry or key), never loaded half-way; the cases not covered
// by premotion_library_test.cpp and library_data_test.cpp. (A library build killed with SIGKILL:
// scripts/library_kill_test.sh, run by ctest as library_sigkill.)
#include <catch2/catch.hpp>
#include <filesystem>
#include <string>

#include "dlc/file_io.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc_server/server_config.hpp"
#include "test_support.hpp"

namespace {

using Catch::Matchers::Contains;

const dlc::PremotionLibrary& shipped_library() {
  static const dlc::PremotionLibrary lib = dlc::PremotionLibrary::load(
      dlc::PremotionLibrary::default_dir(), dlc_test::context().model.hash());
  return lib;
}

std::string library_error(const std::string& dir) {
  try {
    dlc::PremotionLibrary::load(dir, dlc_test::context().model.hash());
  } catch (const dlc::LibraryError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a LibraryError: ") + e.what();
  }
  return "";
}

// The text with its file checksum recomputed: a damage that the checksum does not catch, as if
// the file had been written so by a buggy writer.
std::string with_valid_checksum(std::string text) {
  const std::string key = "checksum_fnv1a64: \"";
  const std::size_t at = text.find(key);
  const std::size_t body = text.find('\n', at) + 1;
  text.replace(at + key.size(), 16, dlc::fnv1a64_hex(text.data() + body, text.size() - body));
  return text;
}

std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const std::size_t at = text.find(from);
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

std::string config_error(const std::string& path) {
  try {
    dlc::server::ServerConfig c;
    dlc::server::apply_config_file(path, &c);
    return dlc::server::validate(c);
  } catch (const dlc::server::ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
}

}  // namespace

TEST_CASE("data safety: a damaged library index is refused naming the file, entry or key",
          "[library][data_safety]") {
  dlc_test::TempDir dir("data_safety_library");
  const std::string d = dir.path().string();
  const std::string index = dlc::PremotionLibrary::index_path(d);
  dlc::PremotionLibrary lib(shipped_library().header());
  for (std::size_t i = 0; i < 3; ++i) lib.add(shipped_library().entries()[i]);
  lib.save(d);
  const std::string good = dlc_test::read_text(index);
  REQUIRE(library_error(d).empty());
  const std::string first_id = lib.entries()[0].id;

  auto refused = [&](const std::string& text, const std::string& mention) {
    dlc_test::write_text(index, text);
    const std::string e = library_error(d);
    INFO(e);
    CHECK_THAT(e, Contains("pre-motion library " + index));
    CHECK_THAT(e, Contains(mention));
  };
  SECTION("empty") {
    refused("", "no 'format:' line");
  }
  SECTION("not a library") {
    refused(
        "\x7f"
        "ELF\x02\x01\x01 garbage\n",
        "no 'format:' line");
  }
  SECTION("cut right after the format line") {
    refused(good.substr(0, good.find("robot_model:")), "checksum");
  }
  SECTION("a header value of the wrong type") {
    refused(with_valid_checksum(replaced(good, "step: ", "step: abc #")), "key 'step'");
  }
  SECTION("a header key missing") {
    const std::size_t at = good.find("robot_model_hash:");
    std::string text = good;
    text.erase(at, good.find('\n', at) + 1 - at);
    refused(with_valid_checksum(text), "missing key 'robot_model_hash'");
  }
  SECTION("seeds that are not numbers") {
    refused(with_valid_checksum(replaced(good, "seeds: [\"", "seeds: [\"x")), "seeds");
  }
  SECTION("an entry twice") {
    const std::size_t at = good.find("  - {id: \"" + first_id);
    const std::string line = good.substr(at, good.find('\n', at) + 1 - at);
    std::string text = replaced(good, "entry_count: 3", "entry_count: 4");
    text += line;
    refused(with_valid_checksum(text), "entry '" + first_id + "': duplicate id");
  }
  SECTION("an entry count that does not match") {
    refused(with_valid_checksum(replaced(good, "entry_count: 3", "entry_count: 5")),
            "has 3 entries, the header says 5");
  }
  SECTION("an entry line edited and its own sum recomputed, the file's not") {
    refused(replaced(good, "feasible: true", "feasible: yes!"), "checksum mismatch");
  }
  SECTION("a directory where the index should be") {
    std::filesystem::remove(index);
    std::filesystem::create_directories(index);
    const std::string e = library_error(d);
    CHECK_THAT(e, Contains(index));
  }
}

TEST_CASE("data safety: damaged data files are refused naming the file", "[data_safety]") {
  dlc_test::TempDir dir("data_safety_data");
  const std::filesystem::path data = dir.path() / "library_data";
  std::filesystem::copy(dlc::default_data_dir(), data, std::filesystem::copy_options::recursive);
  REQUIRE_NOTHROW(dlc::PlannerContext::load(data.string()));
  auto load_error = [&] {
    try {
      dlc::PlannerContext::load(data.string());
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string motions = (data / "motions.yaml").string();
  const std::string table = (data / "cspace" / "mini_cheetah" / "four_feet.yaml").string();
  const std::string motions_text = dlc_test::read_text(motions);
  const std::string table_text = dlc_test::read_text(table);
  SECTION("the motion catalogue truncated") {
    dlc_test::write_text(motions, motions_text.substr(0, motions_text.size() / 2));
    const std::string e = load_error();
    INFO(e);
    CHECK_THAT(e, Contains(motions));
  }
  SECTION("a motion's swing pose outside the robot's joint range") {
    const std::string line = "pose: [0.0, -1.6, 2.45]";
    std::string text = motions_text;
    REQUIRE(text.find(line) != std::string::npos);
    text.replace(text.find(line), line.size(), "pose: [0.0, -1.6, 2.9]");
    dlc_test::write_text(motions, text);
    const std::string e = load_error();
    INFO(e);
    CHECK_THAT(e, Contains(motions) && Contains("window_jump.swing.pose") && Contains("knee 2.9") &&
                      Contains("joint range [0.3, 2.7]"));
  }
  SECTION("the motion catalogue emptied") {
    dlc_test::write_text(motions, "");
    const std::string e = load_error();
    INFO(e);
    CHECK_THAT(e, Contains(motions));
  }
  SECTION("a C-space table truncated") {
    dlc_test::write_text(table, table_text.substr(0, table_text.size() / 2));
    const std::string e = load_error();
    INFO(e);
    CHECK_THAT(e, Contains(table));
  }
  SECTION("a C-space table with a byte flipped into garbage") {
    std::string bad = table_text;
    bad[bad.size() / 2] = '\x01';
    dlc_test::write_text(table, bad);
    const std::string e = load_error();
    INFO(e);
    CHECK_THAT(e, Contains(table));
  }
  SECTION("a C-space table missing") {
    std::filesystem::remove(table);
    const std::string e = load_error();
    INFO(e);
    CHECK_THAT(e, Contains(table));
  }
}

TEST_CASE("data safety: a bad server.yaml names the file and the key", "[server][data_safety]") {
  dlc_test::TempDir dir("data_safety_config");
  const std::string path = dir.file("server.yaml");
  const std::pair<std::string, std::string> cases[] = {
      {"port:\n", "key 'port' has no value"},  // a key without a value
      {"port: seventy\n", "key 'port'"},       // not a number
      {"port: 70000\n", "key 'port'"},         // out of a port's range
      {"port: -1\n", "key 'port'"},            // negative
      {"queue: -1\n", "key 'queue'"},          // negative for an unsigned size
      {"solver_threads: 1.5\n", "key 'solver_threads'"},
      {"use_library: maybe\n", "key 'use_library'"},
      {"cache_ttl_s: [1, 2]\n", "key 'cache_ttl_s'"},
      {"default_deadline_ms: 99999999999\n", "key 'default_deadline_ms'"},
      {"- port\n- 7600\n", "expected a mapping"},
      {"port: [7600\n", "invalid YAML"},                    // an unclosed sequence
      {"bind: \"127.0.0.1\nport: 7600\n", "bind address"},  // a quote that swallows a line
      {"port: 7600\n  queue: 8\n", "invalid YAML"},         // bad indentation
      {"port: 7600\nport: 7601\n", "key 'port' appears more than once"},
      {"max_datagram: 10\n", "max_datagram must be within"},
      {"solver_threads: 0\n", "threads must be within"},
      {"io_priority: 100\n", "io_priority must be within [0, 99]"},
  };
  for (const auto& [text, mention] : cases) {
    dlc_test::write_text(path, text);
    const std::string e = config_error(path);
    INFO("server.yaml: " << text << "error: " << e);
    CHECK_THAT(e, Contains(mention));
    if (e.rfind("config ", 0) == 0) CHECK_THAT(e, Contains(path));
    CHECK(e.find("not a ConfigError") == std::string::npos);
  }
  CHECK_THAT(config_error(dir.file("missing.yaml")), Contains("cannot open file"));
  // dlc_server says so and exits 2 before it binds or creates a key.
  dlc_test::write_text(path, "port: seventy\n");
  const auto r = dlc_test::run_tool(dir, "dlc_server", "--config '" + path + "'");
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains(path) && Contains("key 'port'"));
}
