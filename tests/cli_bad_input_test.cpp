// The command-line conventions of every program (dlc_cli): strict number parsing, --version and
// --help, bad options refused with exit 2 and one line naming the option before any work, output
// paths checked before the work (an existing file left untouched), the server's key file, the
// client's timeout message, and the replay of the shipped recording with each refusal's reason.
#include <sys/stat.h>

#include <boost/asio.hpp>
#include <catch2/catch.hpp>
#include <filesystem>
#include <regex>

#include "dlc/premotion_library.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_client/request_log.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_server/planner_solver.hpp"
#include "loopback_support.hpp"
#include "test_support.hpp"

using Catch::Contains;

namespace {

const std::vector<std::string>& all_programs() {
  static const std::vector<std::string> programs = {
      "dlc_plan",        "dlc_server",         "dlc_client",         "dlc_replay",
      "dlc_bench",       "dlc_library",        "dlc_demo",           "dlc_cspace",
      "dlc_keys",        "dlc_model",          "dlc_wire_example",   "dlc_transport_bench",
      "dlc_fault_proxy", "dlc_fault_campaign", "dlc_security_probe",
#ifdef DLC_HAVE_FUZZ_SEEDS
      "dlc_fuzz_seeds",
#endif
#ifdef DLC_HAVE_SIM
      "dlc_sim",
#endif
  };
  return programs;
}

std::size_t lines(const std::string& text) {
  return static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
}

std::string write_key(const dlc_test::TempDir& dir) {
  std::string key = dir.file("psk.key");
  dlc_test::write_text(key, dlc::protocol::key_to_hex(dlc_test::key_a()) + "\n");
  ::chmod(key.c_str(), 0600);
  return key;
}

// A loopback server planning with the shipped pre-motion library, as dlc_server starts by default.
struct ServerWithLibrary {
  ServerWithLibrary()
      : library(dlc::PremotionLibrary::load(dlc::PremotionLibrary::default_dir(),
                                            dlc_test::context().model.hash())),
        server(dlc_test::loopback_config(), dlc_test::key_a(),
               dlc::server::make_planner_solver(dlc_test::context(), 2, &library),
               dlc::server::make_request_preparer(dlc_test::context())) {
    server.start();
  }
  std::string address() const { return "127.0.0.1:" + std::to_string(server.port()); }
  dlc::PremotionLibrary library;
  dlc::server::PlanServer server;
};

}  // namespace

TEST_CASE("cli: numbers are parsed strictly, in decimal, without NaN, infinity or trailing text",
          "[cli][bad_input]") {
  using dlc::cli::parse_finite;
  using dlc::cli::parse_signed;
  using dlc::cli::parse_unsigned;
  CHECK(parse_unsigned("0") == 0u);
  CHECK(parse_unsigned("010") == 10u);  // decimal, not octal
  CHECK(parse_unsigned("18446744073709551615") == UINT64_MAX);
  for (const char* bad :
       {"", "-1", "+1", " 1", "1 ", "0x10", "1.0", "1e3", "12abc", "18446744073709551616"})
    CHECK_FALSE(parse_unsigned(bad).has_value());
  CHECK(parse_signed("-5") == -5);
  CHECK_FALSE(parse_signed("--5").has_value());
  CHECK_FALSE(parse_signed("9223372036854775808").has_value());
  CHECK(parse_finite("-2.5") == -2.5);
  CHECK(parse_finite(".5") == 0.5);
  CHECK(parse_finite("1e-3") == 1e-3);
  for (const char* bad :
       {"", "nan", "NaN", "inf", "-inf", "infinity", "1e400", "0x10", "+1", "1.5m", " 1", "1,5"})
    CHECK_FALSE(parse_finite(bad).has_value());
}

TEST_CASE("cli: a validated option stores exactly the checked value and names its range",
          "[cli][bad_input]") {
  CLI::App app;
  std::size_t threads = 7;
  double gain = 1;
  app.add_option("--threads", threads)->transform(dlc::cli::unsigned_in(0, 256));
  app.add_option("--gain", gain)->transform(dlc::cli::real_above(0, 10));
  // CLI11 alone reads 010 as octal 8 and -1 as 2^64 - 1 for an unsigned option.
  app.parse(std::vector<std::string>{"3.25", "--gain", "010", "--threads"});
  CHECK(threads == 10);
  CHECK(gain == 3.25);
  try {
    app.parse(std::vector<std::string>{"-1", "--threads"});
    FAIL("--threads -1 was accepted");
  } catch (const CLI::ValidationError& e) {
    CHECK_THAT(e.what(), Contains("--threads") && Contains("[0, 256]") && Contains("'-1'"));
  }
  CHECK_THROWS_WITH(app.parse(std::vector<std::string>{"0", "--gain"}), Contains("(0, 10]"));
  CHECK_THROWS_WITH(app.parse(std::vector<std::string>{"nan", "--gain"}), Contains("'nan'"));
}

TEST_CASE("cli: output paths are checked before the work", "[cli][bad_input]") {
  dlc_test::TempDir dir("cli_paths");
  const std::string file = dir.file("result.txt");
  dlc_test::write_text(file, "earlier results\n");
  CHECK_THAT(dlc::cli::check_output_file("--out", file, false),
             Contains("--out " + file + " already exists") && Contains("--force"));
  CHECK(dlc::cli::check_output_file("--out", file, true).empty());
  CHECK_THAT(dlc::cli::check_output_file("--out", dir.file("none/x.json"), false),
             Contains("does not exist"));
  CHECK_THAT(dlc::cli::check_output_file("--out", file + "/x.json", false),
             Contains("is not a directory"));
  CHECK_THAT(dlc::cli::check_output_file("--out", dir.path().string(), true),
             Contains("is a directory"));
  CHECK(dlc::cli::check_output_file("--out", dir.file("new.json"), false).empty());
  CHECK_FALSE(std::filesystem::exists(dir.file("new.json")));  // the probe leaves nothing
  CHECK_THAT(dlc::cli::prepare_output_dir("--out", file), Contains("is not a directory"));
  CHECK_THAT(dlc::cli::prepare_output_dir("--out", file + "/sub"),
             Contains("cannot create the directory"));
  CHECK(dlc::cli::prepare_output_dir("--out", dir.file("a/b")).empty());
  CHECK(std::filesystem::is_directory(dir.file("a/b")));
  CHECK(std::filesystem::is_empty(dir.file("a/b")));
  CHECK(dlc_test::read_text(file) == "earlier results\n");
}

TEST_CASE("cli: every program answers --version and --help with exit 0", "[cli]") {
  dlc_test::TempDir dir("cli_version");
  const std::regex version("^dlc_[a-z_]+ [0-9]+\\.[0-9]+\\.[0-9]+( \\(commit [0-9a-f]+.*\\))?\n$");
  for (const std::string& program : all_programs()) {
    INFO(program);
    auto run = dlc_test::run_tool(dir, program, "--version");
    CHECK(run.exit_code == 0);
    CHECK(std::regex_match(run.out, version));
    CHECK(run.out.rfind(program + " ", 0) == 0);
    run = dlc_test::run_tool(dir, program, "--help");
    CHECK(run.exit_code == 0);
    CHECK_THAT(run.out, Contains("Exit codes: 0 ok, 1 failure, 2 bad input"));
  }
  // Defaults are shown.
  auto run = dlc_test::run_tool(dir, "dlc_plan", "--help");
  CHECK_THAT(run.out, Contains("--population UINT:[4, 100000]=32"));
  // The entry script too.
  const std::string script = std::string("'") + DLC_SOURCE_DIR + "/dlc' ";
  CHECK(std::system((script + "--help >/dev/null").c_str()) == 0);
  const int status = std::system((script + "no-such-command 2>/dev/null").c_str());
  CHECK((WIFEXITED(status) && WEXITSTATUS(status) == 2));
}

TEST_CASE("cli: bad options are refused with exit 2 and one line naming the option and range",
          "[cli][bad_input]") {
  dlc_test::TempDir dir("cli_bad_options");
  const std::string log = std::string(DLC_SOURCE_DIR) + "/library_data/recordings/sample.dlcrec";
  const std::string replay = "--server 127.0.0.1:9 --key-file '" + write_key(dir) + "' --log '" +
                             log + "' --out '" + dir.file("replay") + "' ";
  struct Case {
    std::string program, args;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {"dlc_plan", "--motion front_jump --threads -1", {"--threads", "[0, 256]", "'-1'"}},
      {"dlc_plan", "--motion front_jump --threads 100000", {"--threads", "'100000'"}},
      {"dlc_plan", "--motion front_jump --seed -1", {"--seed", "wrap"}},
      {"dlc_plan", "--motion front_jump --population 32abc", {"--population", "[4, 100000]"}},
      {"dlc_plan", "--motion front_jump --x 0x10", {"--x", "finite"}},
      {"dlc_plan", "--motion front_jump --max-generations 2000000", {"--max-generations"}},
      {"dlc_plan", "--motion front_jump --data-dir /nonexistent", {"--data-dir", "not a dir"}},
      {"dlc_server", "--queue 0", {"--queue", "[1, 100000]"}},
      {"dlc_server", "--threads 100000", {"--threads", "[1, 256]"}},
      {"dlc_server", "--port 65536", {"--port", "[0, 65535]"}},
      {"dlc_client", "plan --server 127.0.0.1:9 --motion front_jump --seed -1", {"--seed"}},
      {"dlc_client", "plan --server 127.0.0.1:9 --motion front_jump --x nan", {"--x", "finite"}},
      {"dlc_client", "status --server 127.0.0.1:9 --timeout-ms -5", {"--timeout-ms"}},
      {"dlc_client", "status --server nonsense", {"--server", "HOST:PORT"}},
      {"dlc_replay", replay + "--rate 1e-9", {"--rate", "[0.001, 1000000]"}},
      {"dlc_replay", replay + "--rate nan", {"--rate"}},
      {"dlc_replay", replay + "--concurrency 0", {"--concurrency", "[1, 256]"}},
      {"dlc_replay", replay + "--repeat 1000000", {"--repeat", "at most 1000000"}},
      {"dlc_bench", "--threads -1", {"--threads"}},
      {"dlc_bench", "--quick --seed -1", {"--seed"}},
      {"dlc_library", "build --out '" + dir.file("lib") + "' --step 0", {"--step", "[0.01, 1]"}},
      {"dlc_library", "build --out '" + dir.file("lib") + "' --shard 1/-1", {"--shard"}},
      {"dlc_demo", "--threads 100000", {"--threads"}},
      {"dlc_transport_bench", "--runs 0", {"--runs", "[1, 100000]"}},
      {"dlc_fault_proxy", "--listen 0 --server 127.0.0.1:9 --loss nan", {"--loss", "[0, 1]"}},
      {"dlc_fault_campaign", "--server 127.0.0.1:9 --requests 0", {"--requests"}},
      {"dlc_security_probe", "--server 127.0.0.1:9 --garbage -1", {"--garbage"}},
      {"dlc_keys", "add 'a/b' --key-dir '" + dir.file("keys") + "'", {"robot name"}},
#ifdef DLC_HAVE_SIM
      {"dlc_sim", "run plan.json --kp-track nan", {"--kp-track", "[0, 10000]"}},
      {"dlc_sim", "run plan.json --kp-track -100", {"--kp-track", "'-100'"}},
      {"dlc_sim", "run plan.json --frames -1", {"--frames"}},
#endif
  };
  for (const Case& c : cases) {
    const auto run = dlc_test::run_tool(dir, c.program, c.args);
    INFO(c.program << " " << c.args << "\nstderr: " << run.err << "\nstdout: " << run.out);
    CHECK(run.exit_code == 2);
    CHECK(lines(run.err) == 1);
    CHECK(run.err.rfind(c.program + ": ", 0) == 0);
    for (const std::string& m : c.mentions) CHECK_THAT(run.err, Contains(m));
  }
  // Nothing was started: no library directory appeared for the refused builds.
  CHECK_FALSE(std::filesystem::exists(dir.file("lib")));
  CHECK_FALSE(std::filesystem::exists(dir.file("keys")));
}

TEST_CASE("cli: an existing output file is refused before the work and left untouched",
          "[cli][bad_input]") {
  dlc_test::TempDir dir("cli_existing_out");
  const std::string key = write_key(dir);
  const std::string kept = dir.file("kept.txt");
  const std::string text = "results of an earlier run\n";
  dlc_test::write_text(kept, text);
  const std::string log = std::string(DLC_SOURCE_DIR) + "/library_data/recordings/sample.dlcrec";
  const std::string remote = "--server 127.0.0.1:9 --key-file '" + key + "' ";
  struct Case {
    std::string program, args, mention;
  };
  const std::vector<Case> cases = {
      {"dlc_plan", "--motion vertical_jump --out '" + kept + "'", "already exists"},
      {"dlc_client", "plan " + remote + "--motion vertical_jump --out '" + kept + "'",
       "already exists"},
      {"dlc_client", "plan " + remote + "--motion vertical_jump --record '" + kept + "'",
       "is not a request log"},
      {"dlc_replay", remote + "--log '" + log + "' --out '" + kept + "'", "is not a directory"},
      {"dlc_transport_bench", "--out '" + kept + "'", "is not a directory"},
      {"dlc_fault_campaign", remote + "--out '" + kept + "'", "is not a directory"},
      {"dlc_security_probe", remote + "--out '" + kept + "'", "is not a directory"},
      {"dlc_bench", "--quick --out-dir '" + kept + "'", "is not a directory"},
      {"dlc_bench", "--table1 --out-dir '" + kept + "'", "is not a directory"},
      {"dlc_library", "build --motions front_jump --out '" + kept + "'", "is not a directory"},
      {"dlc_demo", "--no-sim --out '" + kept + "'", "cannot create the directory"},
      {"dlc_model", "mjcf --out '" + kept + "/x.xml'", "is not a directory"},
#ifdef DLC_HAVE_SIM
      {"dlc_sim", "run '" + log + "' --out '" + kept + "'", "is not a directory"},
#endif
  };
  for (const Case& c : cases) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto run = dlc_test::run_tool(dir, c.program, c.args);
    const double seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    INFO(c.program << " " << c.args << "\nstderr: " << run.err);
    CHECK(run.exit_code == 2);
    CHECK(lines(run.err) == 1);
    CHECK_THAT(run.err, Contains(c.mention));
    CHECK(seconds < 10);  // refused before planning, replaying or benchmarking
    CHECK(dlc_test::read_text(kept) == text);
  }
  // An existing library is kept unless --force (or continued with --resume).
  std::filesystem::create_directories(dir.file("lib"));
  dlc_test::write_text(dir.file("lib/index.yaml"), text);
  const auto run = dlc_test::run_tool(dir, "dlc_library",
                                      "build --motions front_jump --out '" + dir.file("lib") + "'");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("already holds a library") && Contains("--force"));
  CHECK(dlc_test::read_text(dir.file("lib/index.yaml")) == text);
}

TEST_CASE("cli: dlc_plan --force replaces an existing plan file", "[cli]") {
  dlc_test::TempDir dir("cli_force");
  const std::string out = dir.file("plan.json");
  dlc_test::write_text(out, "old\n");
  const auto run =
      dlc_test::run_tool(dir, "dlc_plan", "--motion vertical_jump --out '" + out + "' --force");
  INFO(run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(dlc_test::read_text(out), Contains("dlc.plan/2"));
}

TEST_CASE("cli: dlc_transport_bench refuses an empty or foreign request log with exit 2",
          "[cli][bad_input]") {
  dlc_test::TempDir dir("cli_transport_log");
  dlc_test::write_text(dir.file("empty.log"), "");
  dlc_test::write_text(dir.file("text.log"), "not a request log\n");
  for (const auto& [log, mention] :
       {std::pair<std::string, std::string>{"empty.log", "holds no requests"},
        {"text.log", "truncated"}}) {
    const auto run = dlc_test::run_tool(
        dir, "dlc_transport_bench",
        "--log '" + dir.file(log) + "' --out '" + dir.file("out") + "' --runs 1");
    INFO(run.err);
    CHECK(run.exit_code == 2);  // the empty log crashed with SIGSEGV
    CHECK_THAT(run.err, Contains(mention));
  }
}

TEST_CASE("cli: dlc_server refuses a --key-file in a missing directory unless --create-key",
          "[cli][security][key]") {
  dlc_test::TempDir dir("cli_key_dir");
  const std::string key = dir.file("no/such/dir/psk.key");
  const auto run = dlc_test::run_tool(dir, "dlc_server", "--port 0 --key-file '" + key + "'");
  CHECK(run.exit_code == 2);
  CHECK(lines(run.err) == 1);
  CHECK_THAT(run.err, Contains("does not exist") && Contains("--create-key"));
  CHECK_FALSE(std::filesystem::exists(dir.file("no")));  // no directory, no new key
  const auto with_dir = dlc_test::run_tool(
      dir, "dlc_server", "--create-key --key-dir '" + dir.file("keys") + "' --port 0");
  CHECK(with_dir.exit_code == 2);
  CHECK_THAT(with_dir.err, Contains("dlc_keys add"));
}

TEST_CASE("cli: a client whose request times out names the usual causes", "[cli][udp]") {
  dlc_test::TempDir dir("cli_timeout");
  const std::string key = write_key(dir);
  // A socket that receives and never answers, as a server without this key or no server at all.
  boost::asio::io_context io;
  boost::asio::ip::udp::socket silent(
      io, {boost::asio::ip::make_address("127.0.0.1"), static_cast<unsigned short>(0)});
  const auto run = dlc_test::run_tool(
      dir, "dlc_client",
      "status --server 127.0.0.1:" + std::to_string(silent.local_endpoint().port()) +
          " --key-file '" + key + "' --timeout-ms 300");
  INFO(run.err);
  CHECK(run.exit_code == 4);
  CHECK(lines(run.err) == 1);
  for (const char* cause : {"nothing listening", "bound to loopback", "--key-file",
                            "freshness window", "--max-datagram"})
    CHECK_THAT(run.err, Contains(cause));
}

TEST_CASE("cli: the shipped recording replays against a loopback server without a refusal",
          "[cli][server][udp]") {
  ServerWithLibrary s;
  dlc_test::TempDir dir("cli_replay_sample");
  const std::string key = write_key(dir);
  const std::string log = std::string(DLC_SOURCE_DIR) + "/library_data/recordings/sample.dlcrec";
  const std::size_t requests = dlc::client::read_records(log).size();
  REQUIRE(requests > 0);
  const auto run =
      dlc_test::run_tool(dir, "dlc_replay",
                         "--server " + s.address() + " --key-file '" + key + "' --log '" + log +
                             "' --rate max --no-plot --out '" + dir.file("replay") + "'");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains(", 0 bad request; 0 timeouts"));
  CHECK_THAT(run.out, !Contains("refused  "));
  const std::string csv = dlc_test::read_text(dir.file("replay/replay.csv"));
  CHECK(csv.rfind("index,", 0) == 0);
  CHECK_THAT(csv.substr(0, csv.find('\n')), Contains(",robot,reason"));
  CHECK(lines(csv) == requests + 1);
  CHECK_THAT(csv, !Contains("STATUS_BAD_REQUEST"));
}

TEST_CASE("cli: a refused replayed request gives its reason in the summary and the CSV, exit 3",
          "[cli][server][udp]") {
  dlc_test::LoopbackServer s;
  dlc_test::TempDir dir("cli_replay_refused");
  const std::string key = write_key(dir);
  const std::string log = dir.file("requests.log");
  dlc::v1::RecordedRequest rec;
  rec.set_send_time_us(1);
  rec.mutable_request()->set_motion("window_jump");
  rec.mutable_request()->mutable_target()->set_x(0.89);  // outside the motion's landing range
  dlc::client::append_record(log, rec);
  const auto run = dlc_test::run_tool(
      dir, "dlc_replay",
      "--server 127.0.0.1:" + std::to_string(s.server.port()) + " --key-file '" + key +
          "' --log '" + log + "' --rate max --no-plot --out '" + dir.file("replay") + "'");
  INFO(run.out << run.err);
  CHECK(run.exit_code == 3);
  CHECK_THAT(run.out, Contains("refused         1 x window_jump: invalid request for window_jump: "
                               "x = 0.89 is outside the range"));
  CHECK_THAT(run.err, Contains("1 of 1 requests refused"));
  CHECK_THAT(dlc_test::read_text(dir.file("replay/summary.txt")), Contains("x = 0.89"));
  // The reason holds commas, so it is one quoted CSV field.
  CHECK_THAT(dlc_test::read_text(dir.file("replay/replay.csv")),
             Contains(",STATUS_BAD_REQUEST,") &&
                 Contains(",\"invalid request for window_jump: x = 0.89 is outside the range"));
}
