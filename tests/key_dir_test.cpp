// Robot key files: dlc_keys makes, lists and revokes them as proto/README.md ("Key file") says, and
// dlc_server --key-dir refuses what it cannot serve (no key, two robots with the same key,
// --key-dir with --key-file) with exit 1 or 2 and a message naming the problem.
#include "dlc_protocol/key_dir.hpp"

#include <sys/stat.h>

#include <catch2/catch.hpp>
#include <cstdio>
#include <string>

#include "test_support.hpp"

TEST_CASE("dlc_keys add, list and revoke robot keys", "[protocol][cli]") {
  dlc_test::TempDir dir("dlc_keys");
  const std::string keys = dir.file("keys");
  auto added = dlc_test::run_tool(dir, "dlc_keys", "add alpha --key-dir '" + keys + "'");
  REQUIRE(added.exit_code == 0);
  struct stat st {};
  REQUIRE(::stat((keys + "/alpha.key").c_str(), &st) == 0);
  CHECK((st.st_mode & 0777) == 0600);
  const std::string first = dlc_test::read_text(keys + "/alpha.key");
  // Never overwritten.
  const auto again = dlc_test::run_tool(dir, "dlc_keys", "add alpha --key-dir '" + keys + "'");
  CHECK(again.exit_code == 1);
  CHECK(again.err.find("refusing to replace") != std::string::npos);
  CHECK(dlc_test::read_text(keys + "/alpha.key") == first);
  REQUIRE(dlc_test::run_tool(dir, "dlc_keys", "add beta --key-dir '" + keys + "'").exit_code == 0);
  const auto list = dlc_test::run_tool(dir, "dlc_keys", "list --key-dir '" + keys + "'");
  REQUIRE(list.exit_code == 0);
  const auto ring = dlc::protocol::load_key_ring(keys);
  REQUIRE(ring.size() == 2);
  char id[16];
  std::snprintf(id, sizeof id, "%08x", ring.at(0).id());
  CHECK(list.out.find("alpha") != std::string::npos);
  CHECK(list.out.find(id) != std::string::npos);
  // Bad names and usage: exit 2 with one line.
  const auto bad = dlc_test::run_tool(dir, "dlc_keys", "add ../x --key-dir '" + keys + "'");
  CHECK(bad.exit_code == 2);
  CHECK(bad.err.find("robot name") != std::string::npos);
  CHECK(dlc_test::run_tool(dir, "dlc_keys", "").exit_code == 2);
  CHECK(dlc_test::run_tool(dir, "dlc_keys", "add gamma").exit_code == 2);
  REQUIRE(dlc_test::run_tool(dir, "dlc_keys", "revoke beta --key-dir '" + keys + "'").exit_code ==
          0);
  CHECK(dlc::protocol::load_key_ring(keys).size() == 1);
  CHECK(dlc_test::run_tool(dir, "dlc_keys", "revoke beta --key-dir '" + keys + "'").exit_code == 1);
}

TEST_CASE("dlc_server --key-dir refuses an empty directory, a shared key and --key-file with it",
          "[protocol][cli]") {
  dlc_test::TempDir dir("server_key_dir");
  const std::string keys = dir.file("keys");
  std::filesystem::create_directories(keys);
  auto run = dlc_test::run_tool(dir, "dlc_server", "--port 0 --key-dir '" + keys + "'");
  CHECK(run.exit_code == 1);
  CHECK(run.err.find("holds no ROBOT.key file") != std::string::npos);
  REQUIRE(dlc_test::run_tool(dir, "dlc_keys", "add alpha --key-dir '" + keys + "'").exit_code == 0);
  dlc_test::write_text(keys + "/beta.key", dlc_test::read_text(keys + "/alpha.key"));
  ::chmod((keys + "/beta.key").c_str(), 0600);
  run = dlc_test::run_tool(dir, "dlc_server", "--port 0 --key-dir '" + keys + "'");
  CHECK(run.exit_code == 1);
  CHECK(run.err.find("hold the same key") != std::string::npos);
  run = dlc_test::run_tool(dir, "dlc_server",
                           "--port 0 --key-dir '" + keys + "' --key-file '" + keys + "/alpha.key'");
  CHECK(run.exit_code == 2);
  CHECK(run.err.find("exclude each other") != std::string::npos);
}
