// dlc_plan: plans one jump offline and writes the plan file.
// Exit codes: 0 feasible plan, 3 only a best-effort infeasible plan (still written),
// 2 invalid input, 1 internal error (e.g. missing data files).
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <thread>

#include "dlc/motion_kind.hpp"
#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc/request_fields.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "plan/sequence.hpp"

namespace {
// Far beyond any useful setting, but small enough that a typo cannot exhaust threads or memory.
constexpr std::uint64_t kMaxThreads = 256;
constexpr std::uint64_t kMaxPopulation = 100000;
constexpr std::uint64_t kMaxGenerations = 1000000;

std::string fmt_opt(const std::optional<double>& v) {
  return v ? std::to_string(*v) : std::string("-");
}
// The DE's knobs (PlannerParameters), the strategy by name, the self-adaptation and a deadline.
void add_search_options(CLI::App& app, dlc::PlannerParameters& params, std::string& strategy,
                        bool& no_jde, std::optional<double>& deadline_ms) {
  app.add_option("--population", params.population, "DE population size NP")
      ->transform(dlc::cli::unsigned_in(4, kMaxPopulation));
  app.add_option("--max-generations", params.de.max_generations,
                 "DE generation budget (0: the initial population only)")
      ->transform(dlc::cli::unsigned_in(0, kMaxGenerations));
  app.add_option("--restart-generations", params.restart_generations,
                 "redraw the population (keeping the best) after this many generations without a "
                 "feasible plan (0: the motion's catalogue value, else never)")
      ->transform(dlc::cli::unsigned_in(0, kMaxGenerations));
  app.add_option("--strategy", strategy, "DE strategy")
      ->check(CLI::IsMember({"rand1bin", "best1bin", "current_to_best1bin"}));
  app.add_option("--F", params.de.F, "DE differential weight (initial value with jDE)")
      ->transform(dlc::cli::real_above(0, 2));
  app.add_option("--CR", params.de.CR, "DE crossover rate (initial value with jDE)")
      ->transform(dlc::cli::real_in(0, 1));
  app.add_flag("--no-jde", no_jde, "fixed F and CR instead of self-adaptive jDE");
  app.add_option("--deadline-ms", deadline_ms,
                 "stop the search after this long and return the best plan so far (flagged)")
      ->transform(dlc::cli::real_above(0, 3.6e6));
}

// The DE as the options ask: strategy, self-adaptation, deadline from now.
void apply_search_options(dlc::PlannerParameters& params, const std::string& strategy, bool no_jde,
                          const std::optional<double>& deadline_ms) {
  params.de.self_adaptive = !no_jde;
  using Strategy = dlc::optim::DeParameters::Strategy;
  if (strategy == "rand1bin")
    params.de.strategy = Strategy::rand1bin;
  else if (strategy == "best1bin")
    params.de.strategy = Strategy::best1bin;
  else
    params.de.strategy = Strategy::current_to_best1bin;
  if (deadline_ms) {
    params.de.deadline = std::chrono::steady_clock::now() +
                         std::chrono::microseconds(static_cast<long long>(*deadline_ms * 1000));
  }
}

// The plan's summary on stdout (the example outputs in docs/planning.md).
void print_plan(const dlc::Plan& plan, const std::string& motion, const std::string& library_used,
                std::uint64_t seed) {
  const dlc::Target& target = plan.target;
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
  const std::string terms = plan.evaluation.violated_terms();
  if (!terms.empty()) std::printf("violated terms  %s\n", terms.c_str());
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
  std::printf("energy          %.1f J\n", plan.evaluation.energy());
}

// The warm-start library: the one asked for, else the shipped one when it is there. Returns how
// the output names it (empty: none); throws when it does not load.
std::string load_library(const dlc::PlannerContext& ctx, const std::optional<std::string>& asked,
                         const std::string& data_dir, dlc::PremotionLibrary* library) {
  const std::string dir = asked.value_or(data_dir + "/premotion");
  if (!asked && !std::filesystem::exists(dlc::PremotionLibrary::index_path(dir))) return "";
  *library = dlc::PremotionLibrary::load(dir, ctx.model.hash());
  return asked ? dir : "the shipped library";
}

// The target and terrain flags, straight into the request's fields (in --help order).
void add_target_options(CLI::App& app, dlc::RequestFields& f) {
  app.add_option("--x", f.target.x, "landing CoM x (m)")->transform(dlc::cli::finite_real());
  app.add_option("--y", f.target.y, "landing CoM y (m)")->transform(dlc::cli::finite_real());
  app.add_option("--z", f.target.z, "landing CoM height (m)")->transform(dlc::cli::finite_real());
  app.add_option("--roll", f.target.roll, "landing roll (rad)")->transform(dlc::cli::finite_real());
  app.add_option("--pitch", f.target.pitch, "landing pitch (rad, positive nose-down)")
      ->transform(dlc::cli::finite_real());
  app.add_option("--yaw", f.target.yaw, "landing yaw (rad)")->transform(dlc::cli::finite_real());
  app.add_option("--apex", f.target.apex, "apex CoM height (m), vertical_jump")
      ->transform(dlc::cli::finite_real());
  app.add_option("--heading", f.heading,
                 "yaw of the jump plane (rad); default: the motion's plane, turned through the "
                 "target when (x, y) is off it")
      ->transform(dlc::cli::finite_real());
  app.add_option("--ground-land", f.ground_land,
                 "landing ground height relative to the start ground (m); negative jumps down")
      ->transform(dlc::cli::finite_real());
  app.add_option("--edge", f.edge,
                 "where the landing ground begins, along the jump plane from the start CoM (m)")
      ->transform(dlc::cli::finite_real());
  app.add_option("--random-target", f.random_target,
                 "draw the target (and a platform motion's landing height) uniformly from the "
                 "motion's documented range with this seed; target flags given override it")
      ->transform(dlc::cli::seed());
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Plan a quadruped jump with DLC (DE + LHS + C-space)"};
  dlc::cli::setup(app, "dlc_plan", "3 best-effort infeasible plan only (still written)");
  std::string motion;
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  std::string out, data_dir = dlc::default_data_dir();
  dlc::PlannerParameters params;
  app.add_option("--motion", motion, "catalogue motion (library_data/motions.yaml)");
  dlc::RequestFields fields;
  add_target_options(app, fields);
  std::string obstacles_file;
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
  app.add_option("--seed", seed, "random seed (a fixed seed gives the same plan)")
      ->transform(dlc::cli::seed());
  app.add_option("--threads", threads, "fitness threads (0: all cores)")
      ->transform(dlc::cli::unsigned_in(0, kMaxThreads));
  std::string strategy = "current_to_best1bin";
  bool no_jde = false;
  std::optional<double> deadline_ms;
  add_search_options(app, params, strategy, no_jde, deadline_ms);
  app.add_option("--out", out,
                 "write the plan file (dlc.plan/2 JSON); with --sequence a directory (its files "
                 "are replaced atomically)");
  bool force = false;
  app.add_flag("--force", force, "replace an existing --out plan file");
  app.add_option("--data-dir", data_dir, "library_data directory");
  std::optional<double> dt;
  app.add_option("--dt", dt, "plan file sample period (s); default the robot's control period")
      ->transform(dlc::cli::real_in(1e-4, 0.02));
  std::optional<std::string> library_dir;
  bool no_library = false;
  app.add_option("--library", library_dir,
                 "pre-motion library directory for the warm start (default: the shipped "
                 "library_data/premotion, when present)");
  app.add_flag("--no-library", no_library, "cold start: LHS over the whole search space");
  app.add_option("--library-threshold", params.warm_start.threshold,
                 "largest target distance of a usable library entry")
      ->transform(dlc::cli::real_in(0, 10));
  app.add_option("--library-radius", params.warm_start.radius,
                 "LHS radius around the entry's D_res*, fraction of each bound")
      ->transform(dlc::cli::real_above(0, 1));
  app.add_option("--time-scale-steps", params.warm_start.time_scale_steps,
                 "time-scaled tries of the library seeds (1 % steps, slower and faster) before a "
                 "population is drawn; 0 = none")
      ->transform(dlc::cli::unsigned_in(0, 100));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (no_library && library_dir)
    return dlc::cli::bad_input("dlc_plan", "--library and --no-library exclude each other");
  if (!list_motions && motion.empty() && sequence_file.empty())
    return dlc::cli::bad_input("dlc_plan", "--motion (or --sequence) is required");
  if (!std::filesystem::is_directory(data_dir))
    return dlc::cli::bad_input("dlc_plan", "--data-dir " + data_dir + " is not a directory");
  if (library_dir && !std::filesystem::is_directory(*library_dir))
    return dlc::cli::bad_input("dlc_plan", "--library " + *library_dir + " is not a directory");
  if (!sequence_file.empty() && !std::filesystem::is_regular_file(sequence_file))
    return dlc::cli::bad_input("dlc_plan", "--sequence " + sequence_file + ": no such file");
  // The output is checked now, not after the search.
  if (!out.empty()) {
    const std::string err = sequence_file.empty() ? dlc::cli::check_output_file("--out", out, force)
                                                  : dlc::cli::prepare_output_dir("--out", out);
    if (!err.empty()) return dlc::cli::bad_input("dlc_plan", err);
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
  // The library: the one asked for must load; the shipped one is used when it is there.
  dlc::PremotionLibrary library;
  std::string library_used;
  if (!no_library) {
    try {
      library_used = load_library(ctx, library_dir, data_dir, &library);
    } catch (const std::exception& e) {
      std::cerr << "dlc_plan: " << e.what() << "\n";
      return 1;
    }
    if (!library_used.empty()) params.warm_start.library = &library;
  }
  params.seed = seed;
  apply_search_options(params, strategy, no_jde, deadline_ms);
  if (threads == 0) threads = std::max(1u, std::thread::hardware_concurrency());
  dlc::optim::ThreadPool pool(threads);
  if (!sequence_file.empty()) {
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
  fields.beyond_range = beyond_range;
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
  const dlc::Plan plan = dlc::plan_jump(ctx, motion, request, params, &pool);

  print_plan(plan, motion, library_used, seed);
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
