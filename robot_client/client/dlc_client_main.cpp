// dlc_client: asks a dlc_server for a jump plan over UDP, verifies it and writes the plan file.
//   dlc_client plan --server HOST:PORT --motion NAME [target flags] [--heading H]
//                   [--ground-land Z --edge U] [--obstacles FILE] [--no-library] [--beyond-range]
//                   [--out plan.json] [--record FILE] [--execute sim|dry-run]
//   dlc_client status --server HOST:PORT
// Exit codes: 0 feasible plan (or status answered), 3 best-effort plan only (infeasible or
// deadline; written when it passes the robot's checks), 2 invalid input or bad request, 4 no
// complete answer (timeout or busy), 1 verification, key, file or simulator error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_client/obstacle_file.hpp"
#include "dlc_client/plan_client.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_client/request_log.hpp"
#include "dlc_protocol/host_port.hpp"
#include "dlc_protocol/key_file.hpp"
#include "dlc_robot/controller.hpp"
#ifdef DLC_HAVE_SIM
#include <utility>

#include "dlc_robot/plan_file.hpp"
#include "dlc_sim/jump_run.hpp"
#endif

namespace {

// An hour: far beyond any deadline the server grants (10 s by default), a bound for typos.
constexpr std::uint64_t kMaxTimeoutMs = 3600000;

// Plays the plan through the robot controller with perfect tracking (sensors = the reference):
// checks the controller accepts the plan and runs it to landing without a fault.
int dry_run(const std::shared_ptr<dlc::robot::JointTrajectory>& plan) {
  dlc::robot::ControllerParameters params;
  dlc::robot::JumpController controller(params);
  controller.publish(plan);
  dlc::robot::SensorData s;
  s.q = plan->samples.front().q;
  if (!controller.start(s)) {
    std::printf("dry run         refused: %s\n", controller.fault().c_str());
    return 1;
  }
  const double period = 0.002;
  int ticks = 0;
  for (double t = period; t <= plan->duration() + 0.1; t += period, ++ticks) {
    const auto ref = plan->at(t);
    s.time = t;
    s.q = ref.q;
    s.qd = ref.qd;
    const auto cmd = controller.update(s);
    if (cmd.mode == dlc::robot::ControllerMode::safe_damping) {
      std::printf("dry run         fault at t = %.3f s: %s\n", t, controller.fault().c_str());
      return 1;
    }
  }
  std::printf("dry run         %d control ticks at 500 Hz, ended in %s, no fault\n", ticks,
              dlc::robot::to_string(controller.mode()));
  return 0;
}

void print_histogram(const char* name, const dlc::v1::Histogram& h) {
  std::printf("%-16s n=%llu mean=%.1f ms max=%.1f ms |", name,
              static_cast<unsigned long long>(h.total()), h.total() ? h.sum_ms() / h.total() : 0.0,
              h.max_ms());
  for (int i = 0; i < h.upper_ms_size() && i < h.count_size(); ++i)
    if (h.count(i) > 0) {
      if (std::isinf(h.upper_ms(i)))
        std::printf(" >%g: %llu", i > 0 ? h.upper_ms(i - 1) : 0.0,
                    static_cast<unsigned long long>(h.count(i)));
      else
        std::printf(" <=%g: %llu", h.upper_ms(i), static_cast<unsigned long long>(h.count(i)));
    }
  std::printf("\n");
}

void print_status(const dlc::v1::StatusResponse& s) {
  std::printf("server           %s, up %.1f s\n", s.server_version().c_str(), s.uptime_s());
  std::printf(
      "datagrams        %llu received (%llu B), %llu sent (%llu B); %llu B refused before "
      "reassembly\n",
      static_cast<unsigned long long>(s.datagrams_received()),
      static_cast<unsigned long long>(s.bytes_received()),
      static_cast<unsigned long long>(s.datagrams_sent()),
      static_cast<unsigned long long>(s.bytes_sent()),
      static_cast<unsigned long long>(s.bytes_dropped()));
  std::printf(
      "requests         %llu: %llu solves, %llu cache hits, %llu retries in progress, %llu "
      "busy, %llu bad, %llu deadline exceeded; %llu chunks re-sent\n",
      static_cast<unsigned long long>(s.requests()), static_cast<unsigned long long>(s.solves()),
      static_cast<unsigned long long>(s.cache_hits()),
      static_cast<unsigned long long>(s.in_progress_retries()),
      static_cast<unsigned long long>(s.busy()), static_cast<unsigned long long>(s.bad_requests()),
      static_cast<unsigned long long>(s.deadline_exceeded()),
      static_cast<unsigned long long>(s.retransmitted_chunks()));
  std::printf("queue            %u / %u, %u solver threads, %u cached responses\n", s.queue_depth(),
              s.queue_capacity(), s.solver_threads(), s.cache_entries());
  std::map<std::string, std::uint64_t> drops(s.drops().begin(), s.drops().end());
  std::printf("drops           ");
  for (const auto& [k, v] : drops)
    std::printf(" %s=%llu", k.c_str(), static_cast<unsigned long long>(v));
  std::printf("\n");
  print_histogram("solve ms", s.solve_ms());
  print_histogram("service ms", s.service_ms());
  const std::map<std::string, dlc::v1::RobotCounters> robots(s.robots().begin(), s.robots().end());
  for (const auto& [name, r] : robots) {
    std::printf(
        "robot %-10s key id %08x: %llu datagrams in, %llu out; %llu requests, %llu solves, %llu "
        "cache hits, %llu busy, %llu bad, %u in progress; refused:",
        name.c_str(), r.key_id(), static_cast<unsigned long long>(r.datagrams_received()),
        static_cast<unsigned long long>(r.datagrams_sent()),
        static_cast<unsigned long long>(r.requests()), static_cast<unsigned long long>(r.solves()),
        static_cast<unsigned long long>(r.cache_hits()), static_cast<unsigned long long>(r.busy()),
        static_cast<unsigned long long>(r.bad_requests()), r.solves_in_progress());
    const std::map<std::string, std::uint64_t> refused(r.refused().begin(), r.refused().end());
    if (refused.empty()) std::printf(" none");
    for (const auto& [k, v] : refused)
      std::printf(" %s=%llu", k.c_str(), static_cast<unsigned long long>(v));
    std::printf("\n");
  }
}

// The command line of dlc_client, as parsed.
struct ClientArgs {
  bool status = false;  // the status subcommand (otherwise plan)
  std::string server, key_file, motion, out, record, execute, encoding = "compact";
  dlc::types::TargetRequest target;
  std::optional<std::uint64_t> seed;
  std::uint32_t deadline_ms = 0;
  std::uint32_t timeout_ms = 0;
  bool use_library = false, no_library = false, beyond_range = false, force = false;
  std::optional<double> heading, ground_land, edge;
  std::string obstacles_file;
  dlc::client::ClientOptions options;
};

// The options both subcommands take: the server, the key and the transport's.
void add_connection_options(CLI::App* cmd, ClientArgs& a) {
  cmd->add_option("--server", a.server, "HOST:PORT of dlc_server")->required();
  cmd->add_option(
      "--key-file", a.key_file,
      "this robot's key (dlc_keys add ROBOT on the server; default $XDG_CONFIG_HOME/dlc/psk.key "
      "or ~/.config/dlc/psk.key)");
  cmd->add_option("--max-datagram", a.options.max_datagram,
                  "largest datagram sent and accepted (bytes; as the server's)")
      ->transform(dlc::cli::unsigned_in(132, 65507));
  cmd->add_option("--timeout-ms", a.timeout_ms,
                  "give up after this long (0: deadline + 5000 ms, status 3000 ms)")
      ->transform(dlc::cli::unsigned_in(0, kMaxTimeoutMs));
  cmd->add_option("--realtime-priority", a.options.realtime_priority,
                  "SCHED_FIFO priority (1-99) while waiting for and receiving the answer "
                  "(needs CAP_SYS_NICE; 0 = normal scheduling)")
      ->transform(dlc::cli::signed_in(0, 99));
}

// The plan subcommand's options: the target, the terrain, the request's flags and the outputs.
void add_plan_options(CLI::App* plan_cmd, ClientArgs& a) {
  plan_cmd->add_option("--motion", a.motion, "front_jump, rear_jump, vertical_jump, backflip, ...")
      ->required();
  plan_cmd->add_option("--x", a.target.x, "landing CoM x (m)")->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--y", a.target.y, "landing CoM y (m)")->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--z", a.target.z, "landing CoM height (m)")
      ->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--roll", a.target.roll, "landing roll (rad)")
      ->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--pitch", a.target.pitch, "landing pitch (rad, positive nose-down)")
      ->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--yaw", a.target.yaw, "landing yaw (rad)")
      ->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--apex", a.target.apex, "apex CoM height (m), vertical_jump")
      ->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--seed", a.seed, "planner seed (default 1)")->transform(dlc::cli::seed());
  plan_cmd->add_option("--deadline-ms", a.deadline_ms, "planning deadline (0 = server default)")
      ->transform(dlc::cli::unsigned_in(0, kMaxTimeoutMs));
  plan_cmd
      ->add_option("--heading", a.heading,
                   "yaw of the jump plane (rad); default: the motion's plane, turned through "
                   "the target when (x, y) is off it")
      ->transform(dlc::cli::finite_real());
  plan_cmd
      ->add_option(
          "--ground-land", a.ground_land,
          "landing ground height relative to the start ground (m); negative jumps down. Without "
          "--ground-land and --edge a platform motion (desk_jump, platform_backflip) gets its own")
      ->transform(dlc::cli::finite_real());
  plan_cmd
      ->add_option("--edge", a.edge,
                   "where the landing ground begins, along the jump plane from the start CoM (m)")
      ->transform(dlc::cli::finite_real());
  plan_cmd->add_option("--obstacles", a.obstacles_file,
                       "JSON file of rectangles {u: [min, max], z: [min, max]} in the jump plane");
  auto* no_lib = plan_cmd->add_flag("--no-library", a.no_library,
                                    "ask for a cold start (default: warm-start from the server's "
                                    "pre-motion library when it has one)");
  plan_cmd->add_flag("--use-library", a.use_library, "the default; kept for old scripts")
      ->excludes(no_lib);
  plan_cmd->add_flag("--beyond-range", a.beyond_range,
                     "plan a target outside the motion's documented range (answered infeasible, "
                     "with the violated group, when the robot cannot do it) instead of having it "
                     "refused");
  plan_cmd
      ->add_option("--encoding", a.encoding,
                   "trajectory encoding asked for: compact (fixed-point, about 7 times fewer "
                   "datagrams; the default) or samples (float32, as clients before it)")
      ->check(CLI::IsMember({"compact", "samples"}));
  plan_cmd->add_option("--out", a.out, "write the verified plan (dlc.plan/2 JSON)");
  plan_cmd->add_flag("--force", a.force, "replace an existing --out plan file");
  plan_cmd->add_option("--record", a.record,
                       "append the request to this request log (for dlc_replay); an existing "
                       "file must be such a log");
  plan_cmd->add_option("--execute", a.execute, "after verifying: sim (MuJoCo) or dry-run")
      ->check(CLI::IsMember({"sim", "dry-run"}));
}

// Parses the command line into *a; an exit code when the program ends here (--help, --version,
// a bad option).
std::optional<int> parse_args(int argc, char** argv, ClientArgs* a) {
  CLI::App app{"DLC robot client: request a jump plan from dlc_server"};
  dlc::cli::setup(app, "dlc_client",
                  "3 best-effort plan only (infeasible or deadline), 4 no complete answer (timeout "
                  "or busy)");
  app.require_subcommand(1);
  auto* plan_cmd = app.add_subcommand("plan", "request, verify and write a plan");
  auto* status_cmd = app.add_subcommand("status", "print the server's status and metrics");
  for (auto* cmd : {plan_cmd, status_cmd}) add_connection_options(cmd, *a);
  add_plan_options(plan_cmd, *a);
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return rc;
  a->status = status_cmd->parsed();
  return std::nullopt;
}

// The checks before anything is sent: the server address, and every output, so an answer is
// never lost to a path. An exit code (2) when one fails.
std::optional<int> check_args(ClientArgs* a) {
  if (!dlc::protocol::parse_host_port(a->server, &a->options.host, &a->options.port))
    return dlc::cli::bad_input("dlc_client", "--server must be HOST:PORT, got '" + a->server + "'");
  if (!a->out.empty())
    if (const std::string err = dlc::cli::check_output_file("--out", a->out, a->force);
        !err.empty())
      return dlc::cli::bad_input("dlc_client", err);
#ifndef DLC_HAVE_SIM
  if (a->execute == "sim")
    return dlc::cli::bad_input("dlc_client",
                               "built without the simulator (MuJoCo missing or "
                               "DLC_CLIENT_SIM=OFF); use --execute dry-run");
#endif
  if (!a->record.empty()) {
    std::string err = dlc::cli::check_output_file("--record", a->record, /*overwrite=*/true);
    if (err.empty()) err = dlc::client::check_appendable_log("--record", a->record);
    if (!err.empty()) return dlc::cli::bad_input("dlc_client", err);
  }
  return std::nullopt;
}

// dlc_client status: prints the server's status; 0, or 4 without a complete answer.
int run_status(dlc::client::PlanClient& client) {
  const auto st = client.status();
  if (!st.complete) {
    std::cerr << "dlc_client: " << st.error << "\n";
    return 4;
  }
  print_status(st.response);
  return 0;
}

// The plan request of the flags. Throws std::runtime_error naming the obstacle file when it is
// bad.
dlc::v1::PlanRequest build_request(const ClientArgs& a) {
  dlc::v1::PlanRequest request;
  request.set_request_id(dlc::protocol::random_request_id());
  request.set_motion(a.motion);
  dlc::client::target_to_proto(a.target, request.mutable_target());
  if (a.heading || a.ground_land || a.edge || !a.obstacles_file.empty()) {
    // The start ground is z = 0, so the landing height relative to it is its world height.
    auto* terrain = request.mutable_terrain();
    if (a.heading) terrain->set_heading(*a.heading);
    if (a.ground_land) terrain->set_ground_land(*a.ground_land);
    if (a.edge) terrain->set_edge(*a.edge);
    if (!a.obstacles_file.empty()) dlc::client::read_obstacle_file(a.obstacles_file, terrain);
  }
  if (a.seed) request.set_seed(*a.seed);
  request.set_deadline_ms(a.deadline_ms);
  request.set_use_library(!a.no_library);
  request.set_beyond_range(a.beyond_range);
  request.set_trajectory_encoding(a.encoding == "samples"
                                      ? dlc::v1::TRAJECTORY_ENCODING_SAMPLES
                                      : dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
  return request;
}

// The answer's status and transport lines.
void print_transport(const dlc::client::PlanExchange& ex) {
  const auto& r = ex.response;
  std::printf("status          %s%s%s\n", dlc::client::status_name(r.status()),
              r.error().empty() ? "" : ": ", r.error().c_str());
  std::printf(
      "transport       %.1f ms round trip, %zu chunks (%zu bytes%s), %d request datagram(s), %d "
      "chunk re-request(s) for %zu chunks, %d busy answer(s)\n",
      ex.latency_ms, ex.chunks, ex.bytes,
      ex.compact ? ", compact" : (r.trajectory().samples_size() > 0 ? ", samples" : ""),
      ex.attempts, ex.ack_requests, ex.chunks_requested, ex.busy_answers);
}

// The planned jump: motion, target, terrain, feasibility, solve time and warm start.
void print_plan_summary(const dlc::v1::PlanResponse& r, bool no_library) {
  const auto& s = r.summary();
  std::printf("motion          %s\n", r.motion().c_str());
  std::printf("target          x=%.3f z=%.3f pitch=%.4f apex=%s\n", r.target().x(), r.target().z(),
              r.target().pitch(),
              r.target().has_apex() ? std::to_string(r.target().apex()).c_str() : "-");
  if (r.has_terrain() && (r.terrain().ground_land() != r.terrain().ground_start() ||
                          r.terrain().obstacles_size() > 0 || r.terrain().heading() != 0)) {
    const auto& g = r.terrain();
    char edge_text[32] = "-";
    if (g.has_edge()) std::snprintf(edge_text, sizeof edge_text, "%.3f", g.edge());
    std::printf("terrain         ground %.3f -> %.3f m, edge %s, heading %.4f rad, %d obstacles\n",
                g.ground_start(), g.ground_land(), edge_text, g.heading(), g.obstacles_size());
  }
  std::printf("feasible        %s\n", s.feasible() ? "yes" : "NO");
  std::printf("fitness         %.6g\n", s.fitness());
  std::printf("violated group  %s\n",
              s.violated_group().empty() ? "none" : s.violated_group().c_str());
  std::printf(
      "solve time      %.1f ms (%u generations, %s), queued %.1f ms, server total %.1f ms\n",
      s.solve_ms(), s.generations(), s.stop_reason().empty() ? "-" : s.stop_reason().c_str(),
      s.queue_ms(), s.server_ms());
  if (s.warm_start())
    std::printf("warm start      %s (server's pre-motion library)\n", s.library_entry_id().c_str());
  else
    std::printf("warm start      none (%s)\n",
                no_library ? "--no-library" : "no library entry within reach, or no library");
}

// Writes the verified plan to out and reads it back as the robot would; false (after the
// message) on a file error.
bool write_plan_file(const dlc::v1::PlanResponse& r, const std::string& out) {
  try {
    dlc::cli::write_file_atomically(out, dlc::client::response_to_plan_json(r).dump(1) + "\n");
    dlc::robot::JointTrajectory check;
    if (const std::string err = dlc::robot::load_plan_file(out, &check); !err.empty())
      throw std::runtime_error(err);
  } catch (const std::exception& e) {
    std::cerr << "dlc_client: " << e.what() << "\n";
    return false;
  }
  std::printf("plan file       %s\n", out.c_str());
  return true;
}

// --execute: the plan played by the controller (dry-run) or in the simulator (the answer's plan
// document read in memory, no file); 0 when it ran without a fault and landed, 1 otherwise.
int execute_plan(const std::string& execute, const dlc::v1::PlanResponse& response,
                 const std::shared_ptr<dlc::robot::JointTrajectory>& traj) {
  if (execute == "dry-run") return dry_run(traj) == 0 ? 0 : 1;
  if (execute != "sim") return 0;
#ifdef DLC_HAVE_SIM
  try {
    const char* const what = "the server's plan";
    dlc::robot::PlanFile plan;
    if (const std::string err = dlc::robot::read_plan_document(
            nlohmann::json(dlc::client::response_to_plan_json(response)), what, &plan);
        !err.empty())
      throw std::runtime_error(err);
    const auto res = dlc::sim::run_plan(std::move(plan), what, dlc::sim::RunOptions{});
    std::printf("simulator       %s (%s), landing error %.3f m\n",
                res.landed ? "landed" : "NOT landed", res.verdict.c_str(), res.landing_error);
    return res.landed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "dlc_client: simulator: " << e.what() << "\n";
    return 1;
  }
#else
  (void)response;
  std::cerr << "dlc_client: built without the simulator (MuJoCo missing or DLC_CLIENT_SIM=OFF); "
               "use --execute dry-run\n";
  return 1;
#endif
}

// dlc_client plan: sends the request (recorded first with --record), verifies the answer, writes
// and executes the plan. The exit code of the file's header.
int run_plan(dlc::client::PlanClient& client, const ClientArgs& a) {
  dlc::v1::PlanRequest request;
  try {
    request = build_request(a);
  } catch (const std::exception& e) {
    std::cerr << "dlc_client: " << e.what() << "\n";
    return 2;
  }
  if (!a.record.empty()) {
    dlc::v1::RecordedRequest rec;
    rec.set_send_time_us(dlc::client::unix_time_us());
    *rec.mutable_request() = request;
    try {
      dlc::client::append_record(a.record, rec);
    } catch (const std::exception& e) {
      std::cerr << "dlc_client: " << e.what() << "\n";
      return 1;
    }
  }
  const auto ex = client.plan(request);
  if (!client.realtime_error().empty())
    std::cerr << "dlc_client: normal scheduling: " << client.realtime_error() << "\n";
  std::printf("server          %s:%u\n", a.options.host.c_str(), a.options.port);
  std::printf("request id      %016llx\n", static_cast<unsigned long long>(request.request_id()));
  if (!ex.complete) {
    std::printf("answer          none (%s)\n", ex.error.c_str());
    std::cerr << "dlc_client: " << ex.error << "\n";
    return 4;
  }
  const auto& r = ex.response;
  print_transport(ex);
  if (r.status() == dlc::v1::STATUS_BAD_REQUEST) return 2;
  if (r.status() == dlc::v1::STATUS_BUSY) return 4;
  print_plan_summary(r, a.no_library);
  const bool feasible = r.summary().feasible();
  auto traj = std::make_shared<dlc::robot::JointTrajectory>();
  if (const std::string err = dlc::client::verify_response(r, traj.get()); !err.empty()) {
    if (!feasible) {
      // A best-effort plan may break the very limits the robot checks: not played, not written.
      std::printf("verification    refused for the robot (best-effort plan): %s\n", err.c_str());
      return 3;
    }
    std::printf("verification    FAILED: %s\n", err.c_str());
    std::cerr << "dlc_client: plan refused: " << err << "\n";
    return 1;
  }
  std::printf(
      "trajectory      %zu samples, dt %.3f s, touchdown at %.3f s; verified (limits, "
      "finite, time grid)\n",
      traj->samples.size(), traj->dt, traj->duration());
  if (!a.out.empty() && !write_plan_file(r, a.out)) return 1;
  if (execute_plan(a.execute, r, traj) != 0) return 1;
  return feasible ? 0 : 3;
}

}  // namespace

int main(int argc, char** argv) {
  ClientArgs a;
  if (const auto rc = parse_args(argc, argv, &a)) return *rc;
  if (const auto rc = check_args(&a)) return *rc;
  try {
    a.options.key = dlc::protocol::read_key_file(
        a.key_file.empty() ? dlc::protocol::default_key_path() : a.key_file);
  } catch (const std::exception& e) {
    std::cerr << "dlc_client: " << e.what() << "\n";
    return 1;
  }
  a.options.timeout = std::chrono::milliseconds(
      a.timeout_ms ? a.timeout_ms
                   : (a.status ? 3000 : (a.deadline_ms ? a.deadline_ms : 2000) + 5000));
  std::unique_ptr<dlc::client::PlanClient> client;
  try {
    client = std::make_unique<dlc::client::PlanClient>(a.options);
  } catch (const std::exception& e) {
    std::cerr << "dlc_client: " << e.what() << "\n";
    return 2;
  }
  return a.status ? run_status(*client) : run_plan(*client, a);
}
