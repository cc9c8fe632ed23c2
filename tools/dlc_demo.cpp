// dlc_demo: the main job end to end on the shipped defaults — plans the demo set of jumps, runs
// each in the MuJoCo simulator with the robot's controller (when the simulator is built), writes
// plan files, results and filmstrips under the output directory and prints one table.
//   dlc_demo [--out DIR] [--seed S] [--threads N] [--no-sim]
//   dlc_demo --server HOST:PORT --key-file F [--no-library] [--deadline-ms MS] [--out DIR] ...
// With --server the jumps are asked of a running dlc_server through the robot client library
// (each at the motion's default target on its default terrain, resolved by the server), the plan
// files are the ones the client writes, and the table also gives each request's round trip.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>
#include <optional>
#include <thread>

#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_client/plan_client.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_protocol/host_port.hpp"
#include "dlc_protocol/key_file.hpp"
#ifdef DLC_HAVE_SIM
#include "dlc_sim/jump_run.hpp"
#endif

namespace {

// Every catalogue motion at its default target, the sagittal ones first, in this order; a motion
// added to the catalogue later joins at the end.
const char* kDemoOrder[] = {"front_jump",        "rear_jump",   "vertical_jump", "backflip",
                            "two_leg_jump",      "side_jump",   "side_flip",     "desk_jump",
                            "platform_backflip", "window_jump", "yaw_spin"};

std::vector<std::string> demo_motions(const dlc::MotionCatalogue& catalogue) {
  std::vector<std::string> out;
  for (const char* m : kDemoOrder)
    if (catalogue.contains(m)) out.push_back(m);
  for (const std::string& m : catalogue.names())
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  return out;
}

std::string describe_target(const dlc::Target& t) {
  char buf[96];
  if (t.apex)
    std::snprintf(buf, sizeof buf, "x %.2f, z %.2f, apex %.2f", t.x, t.z, *t.apex);
  else if (t.yaw != 0)
    std::snprintf(buf, sizeof buf, "x %.2f, z %.2f, yaw %.2f", t.x, t.z, t.yaw);
  else if (t.roll != 0 || t.y != 0)
    std::snprintf(buf, sizeof buf, "y %.2f, z %.2f, roll %.2f", t.y, t.z, t.roll);
  else
    std::snprintf(buf, sizeof buf, "x %.2f, z %.2f, pitch %.2f", t.x, t.z, t.pitch);
  return buf;
}

struct SimColumns {
  std::string landed = "-", error = "-", peak = "-", verdict;
  bool ok = true;
};

SimColumns simulate(const std::string& plan_path, const std::string& dir, bool enabled) {
  SimColumns c;
#ifdef DLC_HAVE_SIM
  if (!enabled) return c;
  std::filesystem::create_directories(dir);
  dlc::sim::RunOptions options;
  options.filmstrip_frames = 8;
  options.filmstrip_path = dir + "/filmstrip.png";
  const dlc::sim::SimResult r = dlc::sim::run_plan_file(plan_path, options);
  dlc::cli::write_file_atomically(dir + "/result.json", dlc::sim::to_json(r).dump(1) + "\n");
  char buf[64];
  c.landed = r.landed ? "yes" : "NO";
  std::snprintf(buf, sizeof buf, "%.3f", r.landing_error);
  c.error = buf;
  const double peak = *std::max_element(r.peak_tau.begin(), r.peak_tau.end());
  std::snprintf(buf, sizeof buf, "%.1f%s", peak, r.torque_saturated ? " (sat)" : "");
  c.peak = buf;
  c.verdict = r.verdict;
  c.ok = r.landed;
#else
  (void)plan_path;
  (void)dir;
  (void)enabled;
  c.verdict = "simulator not built (MuJoCo missing)";
#endif
  return c;
}

// One row of the table: what the planner (local or the server) said about a motion.
struct Row {
  dlc::Target target;
  bool feasible = false;
  std::string verdict;  // "yes" or the violated group / the server's error
  double solve_ms = 0;
  std::optional<double> round_trip_ms;
  std::size_t threads = 0;
  bool planned = false;  // a plan file was written
};

std::string fmt_ms(const std::optional<double>& ms) {
  if (!ms) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f", *ms);
  return buf;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan the demo jumps with DLC, simulate them and print a results table"};
  dlc::cli::setup(app, "dlc_demo", "3 not every jump planned feasible");
  std::string out_dir = "out";
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  bool no_sim = false, no_library = false;
  std::string server, key_file;
  std::uint32_t deadline_ms = 10000;
  app.add_option("--out", out_dir,
                 "output directory (plans/, sim/<motion>/), created when missing; its files are "
                 "replaced");
  app.add_option("--seed", seed, "random seed")->transform(dlc::cli::seed());
  app.add_option("--threads", threads, "fitness threads (0: all cores; local planning)")
      ->transform(dlc::cli::unsigned_in(0, 256));
  app.add_flag("--no-sim", no_sim, "plan only");
  app.add_option("--server", server, "ask this dlc_server (HOST:PORT) instead of planning here");
  app.add_option("--key-file", key_file, "the server's pre-shared key (with --server)");
  app.add_flag("--no-library", no_library,
               "with --server: cold starts (default: warm starts from the server's library)");
  app.add_option("--deadline-ms", deadline_ms,
                 "with --server: planning deadline per jump (the server caps it)")
      ->transform(dlc::cli::unsigned_in(1, 3600000));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  const bool remote = !server.empty();
  dlc::client::ClientOptions options;
  if (remote) {
    if (!dlc::protocol::parse_host_port(server, &options.host, &options.port))
      return dlc::cli::bad_input("dlc_demo", "--server must be HOST:PORT, got '" + server + "'");
    if (key_file.empty())
      return dlc::cli::bad_input("dlc_demo", "--server needs --key-file (the server's key)");
    options.timeout = std::chrono::milliseconds(deadline_ms + 5000);
  }
  if (const std::string err = dlc::cli::prepare_output_dir("--out", out_dir + "/plans");
      !err.empty())
    return dlc::cli::bad_input("dlc_demo", err);
  try {
    const dlc::PlannerContext ctx = dlc::PlannerContext::load(dlc::default_data_dir());
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    std::unique_ptr<dlc::optim::ThreadPool> pool;
    std::unique_ptr<dlc::client::PlanClient> client;
    if (remote) {
      options.key = dlc::protocol::read_key_file(key_file);
      client = std::make_unique<dlc::client::PlanClient>(options);
    } else {
      pool = std::make_unique<dlc::optim::ThreadPool>(threads);
    }
    std::printf(
        "| motion | target | feasible | solve ms | round trip ms | landed | landing error m | "
        "peak torque N·m | simulator verdict |\n|---|---|---|---|---|---|---|---|---|\n");
    int feasible = 0, landed = 0, total = 0, warm = 0;
    for (const std::string& motion : demo_motions(ctx.catalogue)) {
      const std::string plan_path = out_dir + "/plans/" + motion + ".json";
      Row row;
      if (remote) {
        // Only the motion: the server fills in its default target and terrain.
        dlc::v1::PlanRequest request;
        request.set_motion(motion);
        request.set_seed(seed);
        request.set_use_library(!no_library);
        request.set_deadline_ms(deadline_ms);
        const dlc::client::PlanExchange ex = client->plan(request);
        if (!ex.complete)
          throw std::runtime_error(std::string("no answer from dlc_server ") + server + " for " +
                                   motion + ": " + ex.error);
        const dlc::v1::PlanResponse& r = ex.response;
        const auto& t = r.target();
        row.target = {t.x(), t.y(), t.z(), t.roll(), t.pitch(), t.yaw(), std::nullopt};
        if (t.has_apex()) row.target.apex = t.apex();
        row.round_trip_ms = ex.latency_ms;
        row.solve_ms = r.summary().solve_ms();
        row.threads = r.summary().threads();
        row.feasible = r.summary().feasible();
        warm += r.summary().warm_start();
        if (const std::string err = dlc::client::verify_response(r, nullptr); !err.empty()) {
          row.verdict = std::string(dlc::client::status_name(r.status())) + ": " +
                        (r.error().empty() ? err : r.error());
        } else {
          row.verdict = row.feasible ? "yes" : r.summary().violated_group();
          dlc::write_json_file(plan_path, dlc::client::response_to_plan_json(r));
          row.planned = true;
        }
      } else {
        const dlc::JumpRequest request = dlc::default_request(ctx.catalogue.get(motion));
        dlc::PlannerParameters params;
        params.seed = seed;
        const dlc::Plan plan = dlc::plan_jump(ctx, motion, request, params, pool.get());
        dlc::write_json_file(plan_path,
                             dlc::plan_to_json(ctx.model, plan, 1.0 / ctx.model.control_rate_hz));
        row.target = request.target;
        row.solve_ms = plan.stats.solve_ms;
        row.threads = plan.stats.threads;
        row.feasible = plan.feasible;
        row.verdict = plan.feasible
                          ? "yes"
                          : dlc::to_string(static_cast<dlc::ConstraintGroup>(plan.violated_group));
        row.planned = true;
      }
      const SimColumns sim =
          simulate(plan_path, out_dir + "/sim/" + motion, !no_sim && row.planned);
      std::printf("| %s | %s | %s | %.1f | %s | %s | %s | %s | %s |\n", motion.c_str(),
                  describe_target(row.target).c_str(), row.verdict.c_str(), row.solve_ms,
                  fmt_ms(row.round_trip_ms).c_str(), sim.landed.c_str(), sim.error.c_str(),
                  sim.peak.c_str(), sim.verdict.c_str());
      std::fflush(stdout);
      feasible += row.feasible;
      landed += sim.landed == "yes";
      threads = row.threads ? row.threads : threads;
      ++total;
    }
    std::string how = std::to_string(threads) + " threads";
    if (remote)
      how = "through dlc_server " + server + ", " + std::to_string(threads) + " planner threads, " +
            (no_library ? std::string("no library")
                        : std::to_string(warm) + " warm-started from its library");
    std::printf(
        "\n%d of %d jumps planned feasible, %d landed in the simulator (seed %llu, %s); plans in "
        "%s/plans, simulator results and filmstrips in %s/sim\n",
        feasible, total, landed, static_cast<unsigned long long>(seed), how.c_str(),
        out_dir.c_str(), out_dir.c_str());
    return feasible == total ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "dlc_demo: " << e.what() << "\n";
    return 1;
  }
}
