// Key file handling: what read_key_file refuses (group or others may access it, not a regular
// file, empty, wrong length, half a hex key, all zeros), that dlc_server creates a missing key
// with mode 0600 in a 0700 directory, and that the server, dlc_client and dlc_replay refuse the
// same files with a clear message and exit 1 (and the client never creates a key).
#include "dlc_protocol/key_file.hpp"

#include <sys/stat.h>
#include <sys/types.h>

#include <catch2/catch.hpp>
#include <cstdlib>
#include <filesystem>

#include "loopback_support.hpp"
#include "test_support.hpp"

namespace {

using dlc::protocol::key_to_hex;
using dlc::protocol::KeyFileError;
using dlc::protocol::read_key_file;

void write_key(const std::string& path, const std::string& content, mode_t mode) {
  dlc_test::write_text(path, content);
  ::chmod(path.c_str(), mode);
}

std::string hex_key() {
  return key_to_hex(dlc_test::key_a()) + "\n";
}

// The files every program must refuse, with a word of the message each one must carry.
std::vector<std::pair<std::string, std::string>> refused_files(const dlc_test::TempDir& dir) {
  std::vector<std::pair<std::string, std::string>> files;
  auto add = [&](const std::string& name, const std::string& content, mode_t mode,
                 const std::string& mention) {
    write_key(dir.file(name), content, mode);
    files.emplace_back(dir.file(name), mention);
  };
  add("world.key", hex_key(), 0604, "lets group or others access the key");
  add("group.key", hex_key(), 0640, "lets group or others access the key");
  add("group_write.key", hex_key(), 0620, "chmod 600");
  add("empty.key", "", 0600, "is empty");
  add("short.key", hex_key().substr(0, 40), 0600, "expected 64 hex digits");
  add("long.key", hex_key() + "00", 0600, "expected 64 hex digits");
  add("half.key", hex_key().substr(0, 32), 0600, "half of a 64-digit key");
  add("zero.key", std::string(64, '0'), 0600, "all-zero key");
  return files;
}

}  // namespace

TEST_CASE("key file: refused unless private, of the right length and not a placeholder",
          "[security][key]") {
  dlc_test::TempDir dir("key_refusals");
  for (const auto& [path, mention] : refused_files(dir)) {
    INFO(path);
    CHECK_THROWS_WITH(read_key_file(path), Catch::Contains(mention) && Catch::Contains(path));
  }
  // Accepted: 0600 and 0400, hex in either case with surrounding whitespace, 32 raw bytes.
  write_key(dir.file("ok.key"), hex_key(), 0600);
  CHECK(read_key_file(dir.file("ok.key")) == dlc_test::key_a());
  std::string upper = key_to_hex(dlc_test::key_a());
  for (auto& c : upper) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  write_key(dir.file("upper.key"), "  " + upper + "\r\n", 0400);
  CHECK(read_key_file(dir.file("upper.key")) == dlc_test::key_a());
  const auto k = dlc_test::key_a();
  write_key(dir.file("raw.key"), std::string(k.begin(), k.end()), 0600);
  CHECK(read_key_file(dir.file("raw.key")) == dlc_test::key_a());
  // Not a regular file: a directory, and a FIFO (refused without blocking on it).
  std::filesystem::create_directories(dir.file("dir.key"));
  ::chmod(dir.file("dir.key").c_str(), 0700);
  CHECK_THROWS_WITH(read_key_file(dir.file("dir.key")), Catch::Contains("not a regular file"));
  REQUIRE(::mkfifo(dir.file("fifo.key").c_str(), 0600) == 0);
  CHECK_THROWS_WITH(read_key_file(dir.file("fifo.key")), Catch::Contains("not a regular file"));
  // A symbolic link is judged by the file it points to.
  std::filesystem::create_symlink(dir.file("world.key"), dir.file("link.key"));
  CHECK_THROWS_WITH(read_key_file(dir.file("link.key")), Catch::Contains("chmod 600"));
}

namespace {

// Starts dlc_server with args, stops it once key exists (it creates the key before it loads
// anything) and returns its stderr.
std::string start_until_key_exists(const dlc_test::TempDir& dir, const std::string& args,
                                   const std::string& key) {
  const std::string err = dir.file("server.err");
  const std::string cmd = std::string("'") + DLC_BIN_DIR + "/dlc_server' --port 0 --no-library " +
                          args + " 2>'" + err + "' </dev/null & pid=$!; for i in $(seq 100); do " +
                          "[ -e '" + key + "' ] && break; sleep 0.05; done; sleep 0.1; " +
                          "kill -TERM $pid; { wait $pid; } 2>/dev/null";
  REQUIRE(std::system(cmd.c_str()) != -1);
  return dlc_test::read_text(err);
}

}  // namespace

TEST_CASE("key file: dlc_server --create-key creates a missing key 0600 in a 0700 directory",
          "[security][key][cli]") {
  dlc_test::TempDir dir("key_create");
  // Without --create-key a key file in a missing directory is refused (cli_bad_input_test.cpp).
  const std::string key = dir.file("config/dlc/psk.key");
  const std::string err = start_until_key_exists(dir, "--create-key --key-file '" + key + "'", key);
  INFO(err);
  CHECK_THAT(err, Catch::Contains("created new key file " + key));
  struct stat st {};
  REQUIRE(::stat(key.c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0600);
  REQUIRE(::stat(dir.file("config/dlc").c_str(), &st) == 0);
  CHECK((st.st_mode & 07777) == 0700);
  const auto created = read_key_file(key);  // a key the programs accept ...
  CHECK(created != dlc::protocol::Key{});
  CHECK(dlc_test::read_text(key).size() == 65);  // ... as 64 hex digits and a newline
}

TEST_CASE("key file: dlc_server creates a missing key in an existing directory on first start",
          "[security][key][cli]") {
  // The scripts' and the documentation's flow: a fresh key file in a directory made for it.
  dlc_test::TempDir dir("key_first_start");
  const std::string key = dir.file("psk.key");
  const std::string err = start_until_key_exists(dir, "--key-file '" + key + "'", key);
  INFO(err);
  CHECK_THAT(err, Catch::Contains("created new key file " + key));
  CHECK(read_key_file(key) != dlc::protocol::Key{});
}

TEST_CASE("key file: server, client and replay refuse the same files, exit 1",
          "[security][key][cli]") {
  dlc_test::TempDir dir("key_programs");
  const std::string log = dir.file("empty.log");
  dlc_test::write_text(log, "");
  for (const auto& [path, mention] : refused_files(dir)) {
    INFO(path);
    auto run = dlc_test::run_tool(dir, "dlc_server", "--port 0 --key-file '" + path + "'");
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Contains(mention));
    run = dlc_test::run_tool(
        dir, "dlc_client",
        "plan --server 127.0.0.1:9 --motion front_jump --key-file '" + path + "'");
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Contains(mention));
    run = dlc_test::run_tool(dir, "dlc_replay",
                             "--server 127.0.0.1:9 --log '" + log + "' --key-file '" + path + "'");
    CHECK(run.exit_code == 1);
    CHECK_THAT(run.err, Catch::Contains(mention));
  }
  // The client never creates a key.
  const std::string missing = dir.file("missing/psk.key");
  const auto run = dlc_test::run_tool(dir, "dlc_client",
                                      "status --server 127.0.0.1:9 --key-file '" + missing + "'");
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.err, Catch::Contains("No such file"));
  CHECK_FALSE(std::filesystem::exists(missing));
}
