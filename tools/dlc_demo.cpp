// dlc_demo: the main job end to end on the shipped defaults — plans the demo set of jumps, runs
// each in the MuJoCo simulator with the robot's controller (when the simulator is built), writes
// plan files, results and filmstrips under the output directory and prints one table.
//   dlc_demo [--out DIR] [--seed S] [--threads N] [--no-sim]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#ifdef DLC_HAVE_SIM
#include "dlc_sim/jump_run.hpp"
#endif

namespace {

const char* kDemoMotions[] = {"front_jump", "rear_jump",    "vertical_jump",
                              "backflip",   "two_leg_jump", "side_jump",
                              "side_flip",  "desk_jump",    "platform_backflip"};

std::string describe_target(const dlc::Target& t) {
  char buf[96];
  if (t.apex)
    std::snprintf(buf, sizeof buf, "x %.2f, z %.2f, apex %.2f", t.x, t.z, *t.apex);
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
  {
    std::ofstream f(dir + "/result.json.tmp");
    f << dlc::sim::to_json(r).dump(1) << "\n";
  }
  std::filesystem::rename(dir + "/result.json.tmp", dir + "/result.json");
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

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan the demo jumps with DLC, simulate them and print a results table"};
  std::string out_dir = "out";
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  bool no_sim = false;
  app.add_option("--out", out_dir, "output directory (plans/, sim/<motion>/)");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--threads", threads, "fitness threads (default: all cores)");
  app.add_flag("--no-sim", no_sim, "plan only");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    const dlc::PlannerContext ctx = dlc::PlannerContext::load(dlc::default_data_dir());
    if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
    dlc::optim::ThreadPool pool(threads);
    std::filesystem::create_directories(out_dir + "/plans");
    std::printf(
        "| motion | target | feasible | solve ms | landed | landing error m | peak torque N·m | "
        "simulator verdict |\n|---|---|---|---|---|---|---|---|\n");
    int feasible = 0, landed = 0, total = 0;
    for (const char* motion : kDemoMotions) {
      const dlc::JumpRequest request = dlc::default_request(ctx.catalogue.get(motion));
      const dlc::Target& target = request.target;
      dlc::PlannerParameters params;
      params.seed = seed;
      const dlc::Plan plan = dlc::plan_jump(ctx, motion, request, params, &pool);
      const std::string plan_path = out_dir + "/plans/" + motion + ".json";
      dlc::write_json_file(plan_path,
                           dlc::plan_to_json(ctx.model, plan, 1.0 / ctx.model.control_rate_hz));
      const SimColumns sim = simulate(plan_path, out_dir + "/sim/" + motion, !no_sim);
      std::printf(
          "| %s | %s | %s | %.1f | %s | %s | %s | %s |\n", motion, describe_target(target).c_str(),
          plan.feasible ? "yes"
                        : dlc::to_string(static_cast<dlc::ConstraintGroup>(plan.violated_group)),
          plan.stats.solve_ms, sim.landed.c_str(), sim.error.c_str(), sim.peak.c_str(),
          sim.verdict.c_str());
      std::fflush(stdout);
      feasible += plan.feasible;
      landed += sim.landed == "yes";
      ++total;
    }
    std::printf(
        "\n%d of %d jumps planned feasible, %d landed in the simulator (seed %llu, %zu "
        "threads); plans in %s/plans, simulator results and filmstrips in %s/sim\n",
        feasible, total, landed, static_cast<unsigned long long>(seed), threads, out_dir.c_str(),
        out_dir.c_str());
    return feasible == total ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "dlc_demo: " << e.what() << "\n";
    return 1;
  }
}
