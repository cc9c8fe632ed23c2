// dlc_onboard: the program for the robot computer. Stands the robot up, then runs jump commands
// (a script file, or stdin one per line), each planned by a dlc_server for where the robot stands,
// at 500 Hz against a RobotIO backend; writes DIR/session.json (docs/onboard.md).
//   dlc_onboard --robot sim:127.0.0.1:7700 --server 127.0.0.1:7600 --key-file K
//               (--script FILE | --stdin) --out DIR
// Exit: 0 every command ran (landed or not), 2 bad input, 1 a fault it could not recover from
// (or no robot / no server).
#include <chrono>
#include <csignal>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_onboard/jump_script.hpp"
#include "dlc_onboard/loop_timing.hpp"
#include "dlc_onboard/plan_source.hpp"
#include "dlc_onboard/session.hpp"
#include "dlc_onboard/session_report.hpp"
#include "dlc_protocol/host_port.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_robot/robot_io.hpp"
#include "dlc_robot/sim_robot_io.hpp"

namespace {

volatile std::sig_atomic_t g_stop = 0;
extern "C" void on_stop(int sig) {
  g_stop = sig;
}

struct Options {
  std::string robot, server = "127.0.0.1:7600", key_file, script, out;
  bool from_stdin = false, force = false;
  int realtime_priority = 80;
  double plan_timeout = 3.0, max_time = 600, robot_timeout = 1.0;
  unsigned deadline_ms = 0;
};

// Jump commands typed or piped on stdin, handed to the control loop between periods.
class StdinCommands {
 public:
  StdinCommands() : reader_([this] { run(); }) { reader_.detach(); }
  // Moves what came in into the session; true once stdin has ended.
  bool drain(dlc::onboard::Session& session) {
    std::lock_guard<std::mutex> lock(mutex_);
    for (const auto& c : pending_) session.add_command(c);
    pending_.clear();
    return ended_;
  }

 private:
  void run() {
    std::string line;
    for (int n = 1; std::getline(std::cin, line); ++n) {
      try {
        if (auto c = dlc::onboard::parse_command_line(line, "stdin line " + std::to_string(n))) {
          std::lock_guard<std::mutex> lock(mutex_);
          pending_.push_back(*c);
        }
      } catch (const std::exception& e) {
        std::fprintf(stderr, "dlc_onboard: %s (line ignored)\n", e.what());
      }
    }
    std::lock_guard<std::mutex> lock(mutex_);
    ended_ = true;
  }
  std::mutex mutex_;
  std::vector<dlc::onboard::JumpCommand> pending_;
  bool ended_ = false;
  std::thread reader_;
};

nlohmann::ordered_json io_json(const dlc::robot::RobotIO& io) {
  const dlc::robot::RobotIOStats s = io.stats();
  return {{"backend", io.describe()},
          {"samples", s.samples},
          {"skipped_samples", s.skipped_samples},
          {"read_timeouts", s.read_timeouts},
          {"commands", s.commands},
          {"send_errors", s.send_errors},
          {"malformed", s.malformed},
          {"unexpected", s.unexpected}};
}

void print_jump(const dlc::onboard::JumpRecord& r, std::size_t index) {
  const auto j = dlc::onboard::jump_json(r);
  char error[32] = "-";
  if (j["landing_error"].is_number())
    std::snprintf(error, sizeof error, "%.3f m", j["landing_error"].get<double>());
  std::printf("jump %zu %-14s %-6s landing error %-8s peak torque %4.1f N·m%s%s\n", index,
              r.command.motion.c_str(), r.landed ? "landed" : "not", error, r.peak_tau,
              r.fault.empty() ? "" : "  ", r.fault.c_str());
  std::fflush(stdout);
}

// The control loop: one read, one step, one write per control period until the session ends.
dlc::onboard::SessionOutcome run_loop(dlc::robot::RobotIO& io, dlc::onboard::Session& session,
                                      StdinCommands* input, const Options& opt,
                                      const std::string& scheduling) {
  dlc::onboard::SessionOutcome out;
  dlc::onboard::LoopTiming timing(dlc::robot::kControlPeriod);
  auto* sim = dynamic_cast<dlc::robot::SimRobotIO*>(&io);
  dlc::robot::SensorData s;
  double first_time = -1, silent = 0;
  std::size_t reported = 0;
  bool lockstep = false, pacing = false;
  std::chrono::steady_clock::time_point pace_wall{};
  double pace_robot = 0;
  std::uint64_t skipped_before = 0;
  while (!session.finished()) {
    if (g_stop) {
      out.end_reason = g_stop == SIGINT ? "stopped by SIGINT" : "stopped by SIGTERM";
      out.exit_code = 1;
      break;
    }
    if (input && input->drain(session)) session.close_commands();
    const dlc::robot::ReadStatus st = io.read(&s, 0.1);
    if (st != dlc::robot::ReadStatus::ok) {
      silent += 0.1;
      if (st == dlc::robot::ReadStatus::error || silent >= opt.robot_timeout) {
        out.end_reason =
            "no sensor data from " + io.describe() + " for " + std::to_string(silent) + " s";
        out.exit_code = 1;
        break;
      }
      continue;
    }
    silent = 0;
    timing.sample_read();
    if (first_time < 0) first_time = s.time;
    if (sim) lockstep = sim->lockstep();
    dlc::onboard::TruthSample truth;
    dlc::robot::lowlevel::TruthMessage tm;
    const bool have_truth = sim && sim->ground_truth(&tm);
    if (have_truth) {
      truth.time = tm.time;
      truth.pos = tm.pos;
      truth.vel = tm.vel;
      truth.rpy = tm.rpy;
    }
    const dlc::robot::MotorCommand cmd = session.step(s, have_truth ? &truth : nullptr);
    // In lock-step the robot's clock runs as fast as the loop; while a plan is awaited it is held
    // to the wall clock's pace, so that the plan's timeout means the same in robot time and the
    // loop leaves the computer to the server.
    if (lockstep && session.phase() == dlc::onboard::Phase::wait_plan) {
      const auto now = std::chrono::steady_clock::now();
      if (!pacing) {
        pacing = true;
        pace_wall = now;
        pace_robot = s.time;
      }
      const double ahead =
          (s.time - pace_robot) - std::chrono::duration<double>(now - pace_wall).count();
      if (ahead > 0) std::this_thread::sleep_for(std::chrono::duration<double>(ahead));
    } else {
      pacing = false;
    }
    io.write(cmd);
    timing.command_written();
    const std::uint64_t skipped = io.stats().skipped_samples;
    timing.add_skipped(skipped - skipped_before);
    skipped_before = skipped;
    // A jump is reported once it is judged (the next one is asked, or the session ends).
    const auto& jumps = session.jumps();
    const std::size_t judged =
        jumps.size() -
        (session.phase() == dlc::onboard::Phase::stand || session.finished() ? 0 : 1);
    for (; reported < judged && reported < jumps.size(); ++reported)
      print_jump(jumps[reported], reported + 1);
    if (s.time - first_time > opt.max_time) {
      out.end_reason = "--max-time reached";
      out.exit_code = 1;
      break;
    }
  }
  for (; reported < session.jumps().size(); ++reported)
    print_jump(session.jumps()[reported], reported + 1);
  if (session.finished()) {
    out.exit_code = session.unrecoverable() ? 1 : 0;
    out.end_reason = session.unrecoverable() ? session.unrecoverable_reason() : "commands done";
  }
  out.robot_time = first_time < 0 ? 0 : s.time - first_time;
  out.loop = timing.to_json(lockstep ? "lockstep" : "realtime", scheduling);
  out.robot_io = io_json(io);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "The robot computer's program: stands up, then plans (via dlc_server) and runs "
      "each jump command at 500 Hz; writes DIR/session.json"};
  dlc::cli::setup(app, "dlc_onboard",
                  "  1  a fault it could not recover from, or no robot or server\n");
  Options opt;
  app.add_option("--robot", opt.robot, "the robot: sim:HOST:PORT (dlc_sim serve) or loopback")
      ->required();
  app.add_option("--server", opt.server, "the planning server HOST:PORT (default 127.0.0.1:7600)");
  app.add_option("--key-file", opt.key_file, "this robot's key (as dlc_client's)");
  auto* script = app.add_option("--script", opt.script,
                                "jump script {\"jumps\": [{\"motion\", \"target\", ...}]}");
  auto* in = app.add_flag("--stdin", opt.from_stdin, "read jump commands from stdin, one per line");
  script->excludes(in);
  app.add_option("--out", opt.out, "directory for session.json")->required();
  app.add_flag("--force", opt.force, "replace an existing session.json");
  app.add_option("--realtime-priority", opt.realtime_priority,
                 "SCHED_FIFO priority of the control loop (1-99; 0: normal scheduling). Without "
                 "the right to it the loop runs normally and session.json says so")
      ->transform(dlc::cli::signed_in(0, 99));
  app.add_option("--plan-timeout", opt.plan_timeout,
                 "s to wait for a plan; without one the robot stays standing (default 3)")
      ->transform(dlc::cli::finite_real());
  app.add_option("--deadline-ms", opt.deadline_ms, "planning deadline asked for (0: server's)")
      ->transform(dlc::cli::unsigned_in(0, 10000));
  app.add_option("--max-time", opt.max_time, "s of robot time before the session is cut off")
      ->transform(dlc::cli::finite_real());
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (opt.script.empty() && !opt.from_stdin)
    return dlc::cli::bad_input("dlc_onboard", "give --script FILE or --stdin");
  if (!(opt.plan_timeout > 0) || !(opt.max_time > 0))
    return dlc::cli::bad_input("dlc_onboard", "--plan-timeout and --max-time must be positive");
  if (std::string e = dlc::cli::prepare_output_dir("--out", opt.out); !e.empty())
    return dlc::cli::bad_input("dlc_onboard", e);
  const std::string report_path = opt.out + "/session.json";
  if (std::string e = dlc::cli::check_output_file("--out", report_path, opt.force); !e.empty())
    return dlc::cli::bad_input("dlc_onboard", e);
  std::vector<dlc::onboard::JumpCommand> commands;
  if (!opt.script.empty()) {
    try {
      commands = dlc::onboard::read_script_file(opt.script);
    } catch (const std::exception& e) {
      return dlc::cli::bad_input("dlc_onboard", e.what());
    }
  }
  dlc::client::ClientOptions client;
  if (!dlc::protocol::parse_host_port(opt.server, &client.host, &client.port))
    return dlc::cli::bad_input("dlc_onboard",
                               "--server must be HOST:PORT, got '" + opt.server + "'");
  try {
    client.key = dlc::protocol::read_key_file(
        opt.key_file.empty() ? dlc::protocol::default_key_path() : opt.key_file);
  } catch (const std::exception& e) {
    return dlc::cli::bad_input("dlc_onboard", e.what());
  }
  client.timeout = std::chrono::milliseconds(static_cast<long>(opt.plan_timeout * 1000));

  std::unique_ptr<dlc::onboard::ServerPlanSource> plans;
  try {
    plans = std::make_unique<dlc::onboard::ServerPlanSource>(client);
  } catch (const std::exception& e) {
    return dlc::cli::bad_input("dlc_onboard", e.what());
  }
  dlc::robot::RobotDescription robot;
  std::string error;
  if (!plans->fetch_robot(&robot, &error)) {
    std::fprintf(stderr, "dlc_onboard: %s\n", error.c_str());
    return 1;
  }
  std::unique_ptr<dlc::robot::RobotIO> io = dlc::robot::open_robot_io(opt.robot, &error);
  if (!io) return dlc::cli::bad_input("dlc_onboard", "--robot " + opt.robot + ": " + error);

  dlc::onboard::SessionParameters params;
  params.plan_timeout = opt.plan_timeout;
  params.deadline_ms = opt.deadline_ms;
  dlc::onboard::Session session(robot, params, *plans);
  for (const auto& c : commands) session.add_command(c);
  if (!opt.from_stdin) session.close_commands();
  std::unique_ptr<StdinCommands> input;
  if (opt.from_stdin) input = std::make_unique<StdinCommands>();

  std::signal(SIGINT, on_stop);
  std::signal(SIGTERM, on_stop);
  std::string scheduling = "normal";
  if (opt.realtime_priority > 0) {
    const std::string e = dlc::onboard::make_realtime(opt.realtime_priority);
    scheduling =
        e.empty() ? "SCHED_FIFO " + std::to_string(opt.realtime_priority) : "normal (" + e + ")";
  }
  std::printf("dlc_onboard: robot %s, server %s:%u, %zu command(s)%s, control loop %s\n",
              io->describe().c_str(), client.host.c_str(), client.port, commands.size(),
              opt.from_stdin ? " + stdin" : "", scheduling.c_str());
  std::fflush(stdout);

  dlc::onboard::SessionOutcome outcome = run_loop(*io, session, input.get(), opt, scheduling);
  const auto report = dlc::onboard::session_json(session, outcome);
  try {
    dlc::cli::write_file_atomically(report_path, report.dump(1) + "\n");
  } catch (const std::exception& e) {
    std::fprintf(stderr, "dlc_onboard: %s\n", e.what());
    return 1;
  }
  char end_error[32] = "-";
  if (report["start_to_end_error"].is_number())
    std::snprintf(end_error, sizeof end_error, "%.3f m",
                  report["start_to_end_error"].get<double>());
  std::printf(
      "dlc_onboard: %zu of %zu jump(s) landed, start-to-end error %s, loop period p99 "
      "%.2f ms, %llu missed; %s\n",
      report["landed"].get<std::size_t>(), session.jumps().size(), end_error,
      report["loop"]["period_p99_ms"].get<double>(),
      static_cast<unsigned long long>(report["loop"]["missed"].get<std::uint64_t>()),
      outcome.end_reason.c_str());
  std::printf("session         %s\n", report_path.c_str());
  if (outcome.exit_code != 0) std::fprintf(stderr, "dlc_onboard: %s\n", outcome.end_reason.c_str());
  return outcome.exit_code;
}
