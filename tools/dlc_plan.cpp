// dlc_plan: plans one jump offline and writes the plan file.
// Exit codes: 0 feasible plan, 3 only a best-effort infeasible plan (still written),
// 2 invalid input, 1 internal error (e.g. missing data files).
#include <CLI/CLI.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc/request_fields.hpp"
#include "plan/sequence.hpp"

namespace {
std::string fmt_opt(const std::optional<double>& v) {
  return v ? std::to_string(*v) : std::string("-");
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan a quadruped jump with DLC (DE + LHS + C-space)"};
  std::string motion;
  std::optional<double> x, y, z, roll, pitch, yaw, apex;
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  std::string out, data_dir = dlc::default_data_dir();
  dlc::PlannerParameters params;
  app.add_option("--motion", motion, "catalogue motion (library_data/motions.yaml)");
  app.add_option("--x", x, "landing CoM x (m)");
  app.add_option("--y", y, "landing CoM y (m)");
  app.add_option("--z", z, "landing CoM height (m)");
  app.add_option("--roll", roll, "landing roll (rad)");
  app.add_option("--pitch", pitch, "landing pitch (rad, positive nose-down)");
  app.add_option("--yaw", yaw, "landing yaw (rad)");
  app.add_option("--apex", apex, "apex CoM height (m), vertical_jump");
  std::optional<double> heading, ground_land, edge;
  std::string obstacles_file;
  app.add_option("--heading", heading,
                 "yaw of the jump plane (rad); default: the motion's plane, turned through the "
                 "target when (x, y) is off it");
  app.add_option("--ground-land", ground_land,
                 "landing ground height relative to the start ground (m); negative jumps down");
  app.add_option("--edge", edge,
                 "where the landing ground begins, along the jump plane from the start CoM (m)");
  std::optional<std::uint64_t> random_target;
  app.add_option("--random-target", random_target,
                 "draw the target (and a platform motion's landing height) uniformly from the "
                 "motion's documented range with this seed; target flags given override it");
  std::string sequence_file;
  app.add_option("--sequence", sequence_file,
                 "plan the jumps of a JSON sequence file in a row, each from where the previous "
                 "one landed; --out is then a directory");
  bool list_motions = false;
  app.add_flag("--list-motions", list_motions, "print the catalogue's motion names and exit");
  bool beyond_range = false;
  app.add_flag("--beyond-range", beyond_range,
               "plan a target outside the motion's documented range (reported infeasible when "
               "the robot cannot do it) instead of refusing it");
  app.add_option("--obstacles", obstacles_file,
                 "JSON file of rectangles {u: [min, max], z: [min, max]} in the jump plane");
  app.add_option("--seed", seed, "random seed (a fixed seed gives the same plan)");
  app.add_option("--threads", threads, "fitness threads (default: all cores)");
  app.add_option("--population", params.population, "DE population size NP");
  app.add_option("--max-generations", params.de.max_generations, "DE generation budget");
  app.add_option("--restart-generations", params.restart_generations,
                 "redraw the population (keeping the best) after this many generations without a "
                 "feasible plan (0: never)");
  std::string strategy = "current_to_best1bin";
  app.add_option("--strategy", strategy, "DE strategy: rand1bin, best1bin, current_to_best1bin");
  app.add_option("--F", params.de.F, "DE differential weight (initial value with jDE)");
  app.add_option("--CR", params.de.CR, "DE crossover rate (initial value with jDE)");
  bool no_jde = false;
  app.add_flag("--no-jde", no_jde, "fixed F and CR instead of self-adaptive jDE");
  std::optional<double> deadline_ms;
  app.add_option("--deadline-ms", deadline_ms,
                 "stop the search after this long and return the best plan so far (flagged)");
  app.add_option("--out", out, "write the plan file (dlc.plan/2 JSON)");
  app.add_option("--data-dir", data_dir, "library_data directory");
  std::optional<double> dt;
  app.add_option("--dt", dt, "plan file sample period (s); default the robot's control period");
  std::optional<std::string> library_dir;
  bool no_library = false;
  app.add_option("--library", library_dir,
                 "pre-motion library directory for the warm start (default: the shipped "
                 "library_data/premotion, when present)");
  app.add_flag("--no-library", no_library, "cold start: LHS over the whole search space");
  app.add_option("--library-threshold", params.warm_start.threshold,
                 "largest target distance of a usable library entry (default 0.05)");
  app.add_option("--library-radius", params.warm_start.radius,
                 "LHS radius around the entry's D_res*, fraction of each bound (default 0.03)");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : 2;
  }
  dlc::PlannerContext ctx;
  try {
    ctx = dlc::PlannerContext::load(data_dir);
  } catch (const std::exception& e) {
    std::cerr << "dlc_plan: " << e.what() << "\n";
    return 1;
  }
  if (list_motions) {
    for (const std::string& name : ctx.catalogue.names()) std::printf("%s\n", name.c_str());
    return 0;
  }
  if (motion.empty() && sequence_file.empty()) {
    std::cerr << "dlc_plan: --motion (or --sequence) is required\n";
    return 2;
  }
  // The library: the one asked for must load; the shipped one is used when it is there.
  dlc::PremotionLibrary library;
  std::string library_used;
  if (no_library && library_dir) {
    std::cerr << "dlc_plan: --library and --no-library exclude each other\n";
    return 2;
  }
  if (!no_library) {
    const std::string dir = library_dir.value_or(data_dir + "/premotion");
    if (library_dir || std::filesystem::exists(dlc::PremotionLibrary::index_path(dir))) {
      try {
        library = dlc::PremotionLibrary::load(dir, ctx.model.hash());
        library_used = library_dir ? dir : "the shipped library";
      } catch (const std::exception& e) {
        std::cerr << "dlc_plan: " << e.what() << "\n";
        return 1;
      }
      params.warm_start.library = &library;
    }
  }
  if (!(params.warm_start.threshold >= 0) ||
      !(params.warm_start.radius > 0 && params.warm_start.radius <= 1)) {
    std::cerr << "dlc_plan: --library-threshold must be >= 0 and --library-radius in (0, 1]\n";
    return 2;
  }
  if (dt && !(*dt >= 1e-4 && *dt <= 0.02)) {
    std::cerr << "dlc_plan: --dt must be within [0.0001, 0.02] s\n";
    return 2;
  }
  if (params.population < 4) {
    std::cerr << "dlc_plan: --population must be at least 4\n";
    return 2;
  }
  params.seed = seed;
  params.de.self_adaptive = !no_jde;
  using Strategy = dlc::optim::DeParameters::Strategy;
  if (strategy == "rand1bin")
    params.de.strategy = Strategy::rand1bin;
  else if (strategy == "best1bin")
    params.de.strategy = Strategy::best1bin;
  else if (strategy == "current_to_best1bin")
    params.de.strategy = Strategy::current_to_best1bin;
  else {
    std::cerr << "dlc_plan: unknown --strategy '" << strategy << "'\n";
    return 2;
  }
  if (!(params.de.F > 0 && params.de.F <= 2) || !(params.de.CR >= 0 && params.de.CR <= 1)) {
    std::cerr << "dlc_plan: --F must be in (0, 2] and --CR in [0, 1]\n";
    return 2;
  }
  if (deadline_ms) {
    if (!(*deadline_ms > 0 && *deadline_ms < 3.6e6)) {
      std::cerr << "dlc_plan: --deadline-ms must be a positive number of milliseconds\n";
      return 2;
    }
    params.de.deadline = std::chrono::steady_clock::now() +
                         std::chrono::microseconds(static_cast<long long>(*deadline_ms * 1000));
  }
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  dlc::optim::ThreadPool pool(threads);
  if (!sequence_file.empty()) {
    if (!out.empty()) std::filesystem::create_directories(out);
    return dlc::plan_tool::run_sequence(ctx, params, pool, sequence_file, out,
                                        dt.value_or(1.0 / ctx.model.control_rate_hz), deadline_ms);
  }
  if (!ctx.catalogue.contains(motion)) {
    try {
      ctx.catalogue.get(motion);
    } catch (const std::exception& e) {
      std::cerr << "dlc_plan: " << e.what() << "\n";
    }
    return 2;
  }
  const dlc::MotionSpec& spec = ctx.catalogue.get(motion);
  dlc::RequestFields fields;
  fields.x = x, fields.y = y, fields.z = z, fields.roll = roll, fields.pitch = pitch;
  fields.yaw = yaw, fields.apex = apex, fields.heading = heading;
  fields.ground_land = ground_land, fields.edge = edge;
  fields.beyond_range = beyond_range;
  fields.random_target = random_target;
  if (!obstacles_file.empty()) {
    try {
      fields.obstacles = dlc::load_obstacles_json(obstacles_file);
    } catch (const std::exception& e) {
      std::cerr << "dlc_plan: " << e.what() << "\n";
      return 2;
    }
  }
  dlc::JumpRequest request;
  if (const std::string err = dlc::build_request(ctx.model, spec, fields, &request); !err.empty()) {
    std::cerr << "dlc_plan: invalid request for " << motion << ": " << err << "\n";
    return 2;
  }
  const dlc::Target& target = request.target;
  const dlc::Plan plan = dlc::plan_jump(ctx, motion, request, params, &pool);

  std::printf("motion          %s\n", motion.c_str());
  std::printf("target          x=%.3f y=%.3f z=%.3f roll=%.4f pitch=%.4f yaw=%.4f apex=%s\n",
              target.x, target.y, target.z, target.roll, target.pitch, target.yaw,
              fmt_opt(target.apex).c_str());
  const dlc::Terrain& terrain = plan.setup.terrain;
  std::printf("plane           %s, heading %.4f rad%s\n", dlc::to_string(plan.setup.base_plane),
              plan.setup.plane.heading, plan.setup.mirrored ? " (mirrored)" : "");
  if (!terrain.flat())
    std::printf("terrain         ground %.3f -> %.3f m, edge %s, %zu obstacles\n",
                terrain.ground_start, terrain.ground_land, fmt_opt(terrain.edge).c_str(),
                terrain.obstacles.size());
  std::printf("feasible        %s\n", plan.feasible ? "yes" : "NO");
  std::printf("fitness         %.6g\n", plan.fitness);
  std::printf("violated group  %s\n",
              plan.feasible
                  ? "none"
                  : dlc::to_string(static_cast<dlc::ConstraintGroup>(plan.violated_group)));
  std::printf("violations     ");
  for (int g = 1; g <= dlc::kConstraintGroups; ++g)
    std::printf(" %d:%.3g", g, plan.evaluation.violation[g - 1]);
  std::printf("\n");
  if (!plan.evaluation.transformed)
    std::printf("                (transformation failed: %s)\n", plan.evaluation.failure.c_str());
  if (plan.stats.warm_start)
    std::printf("warm start      %s (target distance %.3f) from %s\n",
                plan.stats.library_entry.c_str(), plan.stats.library_distance,
                library_used.c_str());
  else
    std::printf("warm start      none (%s)\n",
                library_used.empty() ? "no library" : "no library entry within the threshold");
  std::printf("generations     %zu (%s)\n", plan.stats.generations, plan.stats.stop_reason.c_str());
  std::printf("evaluations     %zu\n", plan.stats.evaluations);
  std::printf("solve time      %.1f ms on %zu threads, seed %llu\n", plan.stats.solve_ms,
              plan.stats.threads, static_cast<unsigned long long>(seed));
  const auto& d = plan.d_res;
  std::printf("phases          T1=%.3f T2=%.3f T3=%.3f s, touchdown at %.3f s\n", d.T1, d.T2, d.T3,
              d.T1 + d.T2 + d.T3);
  std::printf("take-off        u=%.3f z=%.3f theta=%.3f  v=(%.2f, %.2f) m/s  omega=%.2f rad/s\n",
              d.s2.x, d.s2.z, d.s2.theta, plan.profile.takeoff.vx, plan.profile.takeoff.vz,
              plan.profile.takeoff.omega);
  std::printf("energy          %.1f J\n", plan.evaluation.energy);
  if (!out.empty()) {
    try {
      const double period = dt.value_or(1.0 / ctx.model.control_rate_hz);
      dlc::write_json_file(out, dlc::plan_to_json(ctx.model, plan, period));
      std::printf("plan file       %s\n", out.c_str());
    } catch (const std::exception& e) {
      std::cerr << "dlc_plan: " << e.what() << "\n";
      return 1;
    }
  }
  return plan.feasible ? 0 : 3;
}
