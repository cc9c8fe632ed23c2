// dlc_demo: the main job end to end on the shipped defaults — plans the demo set of jumps, writes
// each plan file under the output directory and prints one results table.
//   dlc_demo [--out DIR] [--seed S] [--threads N]
#include <CLI/CLI.hpp>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <thread>

#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"

namespace {

struct DemoJump {
  const char* motion;
  const char* label;
  dlc::Target (*target)(const dlc::MotionSpec&);
};

dlc::Target default_target(const dlc::MotionSpec& m) {
  return m.default_target;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan the demo set of jumps with DLC and print a results table"};
  std::string out_dir = "out";
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  app.add_option("--out", out_dir, "directory for the plan files");
  app.add_option("--seed", seed, "random seed");
  app.add_option("--threads", threads, "fitness threads (default: all cores)");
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
    const DemoJump jumps[] = {
        {"front_jump", "front jump 0.6 m", default_target},
        {"vertical_jump", "four-leg vertical jump, apex 0.6 m", default_target},
        {"backflip", "back-flip", default_target},
        {"two_leg_jump", "two-leg jump onto the hind legs", default_target},
    };
    std::printf(
        "| motion | target (x, z, pitch, apex) | feasible | solve ms | generations | "
        "take-off v (m/s) | energy J | plan file |\n");
    std::printf("|---|---|---|---|---|---|---|---|\n");
    int feasible = 0, total = 0;
    for (const DemoJump& j : jumps) {
      const dlc::MotionSpec& spec = ctx.catalogue.get(j.motion);
      const dlc::Target target = j.target(spec);
      dlc::PlannerParameters params;
      params.seed = seed;
      const dlc::Plan plan = dlc::plan_jump(ctx, j.motion, target, params, &pool);
      const std::string path = out_dir + "/plans/" + j.motion + ".json";
      dlc::write_json_file(path,
                           dlc::plan_to_json(ctx.model, plan, 1.0 / ctx.model.control_rate_hz));
      char apex[32] = "-";
      if (target.apex) std::snprintf(apex, sizeof apex, "%.2f", *target.apex);
      std::printf("| %s | %.2f, %.2f, %.3f, %s | %s | %.1f | %zu | (%.2f, %.2f) | %.1f | %s |\n",
                  j.motion, target.x, target.z, target.pitch, apex,
                  plan.feasible
                      ? "yes"
                      : dlc::to_string(static_cast<dlc::ConstraintGroup>(plan.violated_group)),
                  plan.stats.solve_ms, plan.stats.generations, plan.profile.takeoff.vx,
                  plan.profile.takeoff.vz, plan.evaluation.energy, path.c_str());
      feasible += plan.feasible;
      ++total;
    }
    std::printf("\n%d of %d jumps planned feasible (seed %llu, %zu threads)\n", feasible, total,
                static_cast<unsigned long long>(seed), threads);
    return feasible == total ? 0 : 3;
  } catch (const std::exception& e) {
    std::cerr << "dlc_demo: " << e.what() << "\n";
    return 1;
  }
}
