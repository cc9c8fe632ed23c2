// dlc_bench: benchmarks the planner on random targets of every motion: solve time and success of
// DLC cold starts, the ablation plain DE → + LHS → + C-space (the paper's Fig. 5b), one thread
// against all, and DE convergence histories. Writes bench.md, bench.json and convergence.csv to
// --out-dir; finished runs go to a checkpoint there so --resume can continue an interrupted run.
// Exit codes: 0 done, 1 internal error, 2 invalid input, 130 interrupted (resume with --resume).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "bench/checkpoint.hpp"
#include "bench/report.hpp"
#include "bench/results.hpp"
#include "bench/table1.hpp"
#include "dlc/library_grid.hpp"
#include "dlc/optim/random.hpp"
#include "dlc/optim/thread_pool.hpp"
#include "dlc/planner.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc/target_sampling.hpp"
#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"

namespace {

using dlc::bench::BenchConfig;
using dlc::bench::RunRecord;

constexpr std::size_t kDefaultTargets = 20;
constexpr std::size_t kQuickTargets = 5;
// Random streams below a motion's seed: 0 draws the targets, 1 + i seeds the planner on target i,
// and this one (beyond any target count) seeds the convergence runs.
constexpr std::uint64_t kTargetStream = 0;
constexpr std::uint64_t kConvergenceStream = std::uint64_t{1} << 32;

volatile std::sig_atomic_t g_stop_requested = 0;

// The first Ctrl-C lets the run in progress finish and checkpoint; a second one kills at once.
extern "C" void request_stop(int signal) {
  g_stop_requested = 1;
  std::signal(signal, SIG_DFL);
}

struct BenchOptions {
  std::vector<std::string> motions{"all"};
  std::size_t targets = kDefaultTargets;
  std::uint64_t seed = 1;
  std::size_t threads = 0;  // 0 = all cores
  bool ablation = true;
  bool quick = false;
  bool resume = false;
  std::string out_dir = "build/bench";
  std::string data_dir = dlc::default_data_dir();
  bool table1 = false;
  std::string library;  // empty = <data_dir>/premotion
  double perturbation = 0.05;
  std::optional<double> radius;  // --table1: WarmStart::radius (default PlannerParameters')
  // --table1: WarmStart::time_scale_steps (default PlannerParameters')
  std::optional<std::size_t> time_scale_steps;
};

struct BenchPaths {
  std::string markdown, json, convergence, checkpoint;
  explicit BenchPaths(const std::string& dir)
      : markdown(dir + "/bench.md"),
        json(dir + "/bench.json"),
        convergence(dir + "/convergence.csv"),
        checkpoint(dir + "/checkpoint.jsonl") {}
};

// One planner call still to be made (or found in the checkpoint).
struct PendingRun {
  std::size_t motion = 0;  // index into BenchResults::motions
  std::size_t config = 0;  // index into MotionResult::configs
  std::size_t target = 0;
};

// Seeds follow a motion's name, not its position in --motions, so a motion gets the same targets
// whatever else is selected.
std::uint64_t stable_name_hash(const std::string& name) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a 64
  for (const unsigned char c : name) h = (h ^ c) * 1099511628211ull;
  return h;
}

std::uint64_t motion_seed(std::uint64_t bench_seed, const std::string& motion) {
  return dlc::optim::Rng::derive_seed(bench_seed, stable_name_hash(motion));
}

std::uint64_t planner_seed(std::uint64_t bench_seed, const std::string& motion,
                           std::size_t target) {
  return dlc::optim::Rng::derive_seed(motion_seed(bench_seed, motion), 1 + target);
}

std::vector<dlc::JumpRequest> draw_targets(const dlc::MotionSpec& spec, std::uint64_t bench_seed,
                                           std::size_t n) {
  dlc::optim::Rng rng(
      dlc::optim::Rng::derive_seed(motion_seed(bench_seed, spec.name), kTargetStream));
  std::vector<dlc::JumpRequest> targets;
  for (std::size_t i = 0; i < n; ++i) targets.push_back(dlc::draw_request(spec, rng));
  return targets;
}

// Throws std::invalid_argument naming the unknown motion and the known ones.
std::vector<std::string> resolve_motions(const dlc::MotionCatalogue& catalogue,
                                         const std::vector<std::string>& requested) {
  if (requested.size() == 1 && requested[0] == "all") return catalogue.names();
  for (const std::string& m : requested) {
    if (catalogue.contains(m)) continue;
    std::string known;
    for (const std::string& n : catalogue.names()) known += " " + n;
    throw std::invalid_argument("unknown motion '" + m + "' (known:" + known + ")");
  }
  return requested;
}

// --quick keeps one ablation step (plain DE vs DLC) so the ablation path is still exercised.
// One thread vs all is pointless when the benchmark itself runs on one thread.
std::vector<BenchConfig> select_configs(const BenchOptions& options, std::size_t threads) {
  using namespace dlc::bench;
  std::vector<BenchConfig> configs{kDlcCold};
  if (!options.ablation) return configs;
  configs.push_back(kPlainDe);
  if (options.quick) return configs;
  configs.push_back(kLhsBox);
  if (threads > 1) configs.push_back(kDlcColdSingleThread);
  return configs;
}

dlc::PlannerParameters planner_parameters(const BenchConfig& config, std::uint64_t seed) {
  dlc::PlannerParameters params;  // defaults: the planner as shipped
  params.latin_hypercube = config.latin_hypercube;
  params.problem.use_cspace = config.use_cspace;
  params.seed = seed;
  return params;
}

RunRecord record_of(const dlc::bench::RunKey& key, const dlc::Plan& plan) {
  RunRecord r;
  r.key = key;
  r.seed = plan.stats.seed;
  r.solve_ms = plan.stats.solve_ms;
  r.feasible = plan.feasible;
  r.generations = plan.stats.generations;
  r.evaluations = plan.stats.evaluations;
  r.fitness = plan.fitness;
  r.violated_group = plan.violated_group;
  r.stop_reason = plan.stats.stop_reason;
  return r;
}

std::string utc_now() {
  const std::time_t now = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&now));
  return buf;
}

// The "model name" of /proc/cpuinfo; empty where there is none (non-Linux, some ARM boards).
std::string cpu_model() {
  std::ifstream cpuinfo("/proc/cpuinfo");
  std::string line;
  while (std::getline(cpuinfo, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos && colon + 2 <= line.size()) return line.substr(colon + 2);
  }
  return {};
}

std::optional<double> load_average() {
  double load = 0;
  if (getloadavg(&load, 1) != 1) return std::nullopt;
  return load;
}

std::string format_duration(double seconds) {
  const long s = std::lround(seconds);
  return dlc::bench::format("%ld:%02ld", s / 60, s % 60);
}

// One stderr line per finished run with a running ETA, so a long benchmark is visibly alive.
class Progress {
 public:
  explicit Progress(std::size_t pending) : pending_(pending) {}

  void report(const RunRecord& r, std::size_t targets) {
    ++done_;
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    const double eta = elapsed / static_cast<double>(done_) * static_cast<double>(pending_ - done_);
    std::cerr << dlc::bench::format(
        "[%4zu/%zu] %-14s %-12s %3zu/%zu %8.1f ms %-10s elapsed %s  ETA %s\n", done_, pending_,
        r.key.motion.c_str(), r.key.config.c_str(), r.key.target + 1, targets, r.solve_ms,
        r.feasible ? "feasible" : "failed", format_duration(elapsed).c_str(),
        format_duration(eta).c_str());
  }

 private:
  std::size_t pending_;
  std::size_t done_ = 0;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// Targets and empty run lists for every (motion, configuration), in the order runs are reported.
dlc::bench::BenchResults prepare_results(const dlc::PlannerContext& ctx,
                                         const std::vector<std::string>& motions,
                                         const std::vector<BenchConfig>& configs,
                                         const dlc::bench::BenchSettings& settings) {
  dlc::bench::BenchResults results;
  results.settings = settings;
  for (const std::string& name : motions) {
    dlc::bench::MotionResult m;
    m.motion = name;
    m.targets = draw_targets(ctx.catalogue.get(name), settings.seed, settings.targets);
    for (const BenchConfig& c : configs) {
      dlc::bench::ConfigResult cr;
      cr.config = c;
      cr.threads = c.single_thread ? 1 : settings.threads;
      m.configs.push_back(cr);
    }
    results.motions.push_back(std::move(m));
  }
  return results;
}

// Target-major inside a motion, so configurations interleave: the running ETA sees every
// configuration's cost early, and an interrupted run has comparable partial samples.
std::vector<PendingRun> schedule_runs(const dlc::bench::BenchResults& results) {
  std::vector<PendingRun> runs;
  for (std::size_t m = 0; m < results.motions.size(); ++m)
    for (std::size_t t = 0; t < results.settings.targets; ++t)
      for (std::size_t c = 0; c < results.motions[m].configs.size(); ++c) runs.push_back({m, c, t});
  return runs;
}

dlc::bench::RunKey key_of(const dlc::bench::BenchResults& results, const PendingRun& run) {
  const dlc::bench::MotionResult& m = results.motions[run.motion];
  const dlc::bench::ConfigResult& c = m.configs[run.config];
  return {m.motion, c.config.name, run.target, c.threads};
}

// Plans every scheduled run not already in the checkpoint, appending each to it. Returns false
// when interrupted; results then hold only what finished.
bool run_benchmark(const dlc::PlannerContext& ctx, dlc::bench::BenchResults& results,
                   dlc::bench::Checkpoint& checkpoint, dlc::optim::ThreadPool& all_threads,
                   dlc::optim::ThreadPool& one_thread) {
  const std::vector<PendingRun> runs = schedule_runs(results);
  std::size_t pending = 0;
  for (const PendingRun& run : runs) pending += checkpoint.find(key_of(results, run)) ? 0 : 1;
  if (pending < runs.size())
    std::cerr << "dlc_bench: " << runs.size() - pending << " of " << runs.size()
              << " runs taken from the checkpoint\n";
  Progress progress(pending);
  for (const PendingRun& run : runs) {
    dlc::bench::MotionResult& m = results.motions[run.motion];
    dlc::bench::ConfigResult& c = m.configs[run.config];
    const dlc::bench::RunKey key = key_of(results, run);
    if (const RunRecord* done = checkpoint.find(key)) {
      c.runs.push_back(*done);
      continue;
    }
    if (g_stop_requested) return false;
    const auto params =
        planner_parameters(c.config, planner_seed(results.settings.seed, m.motion, run.target));
    dlc::optim::ThreadPool& pool = c.config.single_thread ? one_thread : all_threads;
    const RunRecord record =
        record_of(key, dlc::plan_jump(ctx, m.motion, m.targets[run.target], params, &pool));
    checkpoint.append(record);
    c.runs.push_back(record);
    progress.report(record, results.settings.targets);
  }
  return !g_stop_requested;
}

void summarize_all(dlc::bench::BenchResults& results) {
  for (auto& m : results.motions)
    for (auto& c : m.configs) c.summary = dlc::bench::summarize(c.runs);
}

// Best fitness per generation on each motion's default target, without LHS (plain DE), with it
// (LHS, box bounds) and full DLC. Deterministic, so they are recomputed rather than checkpointed.
// Returns an empty string when interrupted.
std::string convergence_csv(const dlc::PlannerContext& ctx, const std::vector<std::string>& motions,
                            std::uint64_t bench_seed, dlc::optim::ThreadPool& pool) {
  using namespace dlc::bench;
  std::string csv = "motion,config,generation,best_fitness\n";
  for (const std::string& motion : motions) {
    const dlc::JumpRequest target = dlc::default_request(ctx.catalogue.get(motion));
    const std::uint64_t seed =
        dlc::optim::Rng::derive_seed(motion_seed(bench_seed, motion), kConvergenceStream);
    for (const BenchConfig* config : {&kPlainDe, &kLhsBox, &kDlcCold}) {
      if (g_stop_requested) return {};
      std::cerr << "dlc_bench: convergence " << motion << " " << config->name << "\n";
      dlc::PlannerParameters params = planner_parameters(*config, seed);
      params.de.record_history = true;
      const dlc::Plan plan = dlc::plan_jump(ctx, motion, target, params, &pool);
      for (std::size_t g = 0; g < plan.history.size(); ++g)
        csv += format("%s,%s,%zu,%.9g\n", motion.c_str(), config->name.c_str(), g, plan.history[g]);
    }
  }
  return csv;
}

int interrupted(const BenchPaths& paths, std::size_t checkpointed) {
  std::cerr << "dlc_bench: interrupted; " << checkpointed << " finished runs are in "
            << paths.checkpoint << " (rerun with --resume to continue)\n";
  return 130;
}

// Random stream of the Table I targets, beyond any target index of the main benchmark.
constexpr std::uint64_t kTable1Stream = std::uint64_t{3} << 32;

// A feasible entry of the motion at random, each varying length field moved by a uniform offset in
// ±perturbation (clipped to the range); angle fields keep the entry's value.
dlc::Target perturbed_target(const dlc::MotionSpec& spec, const dlc::LibraryEntry& entry,
                             double perturbation, double step, dlc::optim::Rng& rng) {
  dlc::Target t = entry.target;
  for (const dlc::GridField& f : dlc::library_grid_fields(spec, step)) {
    if (f.name == "pitch" || f.name == "roll" || f.name == "yaw") continue;
    const double v = dlc::target_field(t, f.name) + rng.uniform(-perturbation, perturbation);
    dlc::set_target_field(t, f.name, std::clamp(v, f.range.min, f.range.max));
  }
  return t;
}

int run_table1(const BenchOptions& options) {
  using namespace dlc::bench;
  const dlc::PlannerContext ctx = dlc::PlannerContext::load(options.data_dir);
  const std::string library_dir =
      options.library.empty() ? options.data_dir + "/premotion" : options.library;
  const auto t_load = std::chrono::steady_clock::now();
  const dlc::PremotionLibrary library = dlc::PremotionLibrary::load(library_dir, ctx.model.hash());
  Table1Results r;
  r.library_load_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t_load).count();
  r.library = options.library.empty() ? "library_data/premotion (shipped)" : library_dir;
  r.library_entries = library.size();
  r.date = utc_now();
  r.cores = std::max(1u, std::thread::hardware_concurrency());
  r.cpu_model = cpu_model();
  r.load_before = load_average();
  r.threads = options.threads == 0 ? r.cores : options.threads;
  r.seed = options.seed;
  r.targets = options.targets;
  r.perturbation = options.perturbation;
  const dlc::PlannerParameters defaults;
  r.threshold = defaults.warm_start.threshold;
  r.radius = options.radius.value_or(defaults.warm_start.radius);
  r.time_scale_steps = options.time_scale_steps.value_or(defaults.warm_start.time_scale_steps);
  dlc::optim::ThreadPool pool(r.threads);

  std::size_t total = 0, done = 0;
  for (const PaperTable1Column& column : paper_table1())
    if (ctx.catalogue.contains(column.motion)) total += 2 * options.targets;
  const auto start = std::chrono::steady_clock::now();
  for (const PaperTable1Column& column : paper_table1()) {
    if (!ctx.catalogue.contains(column.motion)) continue;
    const dlc::MotionSpec& spec = ctx.catalogue.get(column.motion);
    std::vector<const dlc::LibraryEntry*> candidates;
    for (const dlc::LibraryEntry& e : library.entries())
      if (e.motion == column.motion && e.feasible) candidates.push_back(&e);
    if (candidates.empty())
      throw std::runtime_error("the library has no feasible " + column.motion + " entry");
    dlc::optim::Rng rng(
        dlc::optim::Rng::derive_seed(motion_seed(options.seed, column.motion), kTable1Stream));
    Table1Motion m;
    m.paper = column;
    std::vector<RunRecord> warm, cold;
    for (std::size_t i = 0; i < options.targets; ++i) {
      if (g_stop_requested) {
        std::cerr << "dlc_bench: interrupted; --table1 writes nothing until it has finished\n";
        return 130;
      }
      Table1Run run;
      const dlc::LibraryEntry& origin = *candidates[rng.index(candidates.size())];
      run.entry = origin.id;
      run.target = perturbed_target(spec, origin, options.perturbation, library.header().step, rng);
      run.seed = planner_seed(options.seed, column.motion, kTable1Stream + i);
      dlc::PlannerParameters params;
      params.seed = run.seed;
      const dlc::Plan cold_plan = dlc::plan_jump(ctx, column.motion, run.target, params, &pool);
      params.warm_start.library = &library;
      params.warm_start.radius = r.radius;
      params.warm_start.time_scale_steps = r.time_scale_steps;
      const dlc::Plan warm_plan = dlc::plan_jump(ctx, column.motion, run.target, params, &pool);
      run.cold = record_of({column.motion, "cold", i, r.threads}, cold_plan);
      run.warm = record_of({column.motion, "warm", i, r.threads}, warm_plan);
      run.warm_started = warm_plan.stats.warm_start;
      run.used_entry = warm_plan.stats.library_entry;
      warm.push_back(run.warm);
      cold.push_back(run.cold);
      done += 2;
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      std::cerr << format(
          "[%4zu/%zu] %-14s %3zu/%zu warm %7.1f ms %3zu gens %-8s cold %7.1f ms "
          "%3zu gens %-8s ETA %s\n",
          done, total, column.motion.c_str(), i + 1, options.targets, run.warm.solve_ms,
          run.warm.generations, run.warm.feasible ? "feasible" : "FAILED", run.cold.solve_ms,
          run.cold.generations, run.cold.feasible ? "feasible" : "FAILED",
          format_duration(elapsed / done * (total - done)).c_str());
      m.runs.push_back(std::move(run));
    }
    m.warm = summarize(warm);
    m.cold = summarize(cold);
    r.motions.push_back(std::move(m));
  }
  r.load_after = load_average();
  std::filesystem::create_directories(options.out_dir);
  const std::string md = options.out_dir + "/table1.md", json = options.out_dir + "/table1.json";
  dlc::cli::write_file_atomically(json, table1_json(r).dump(2) + "\n");
  dlc::cli::write_file_atomically(md, table1_document(r));
  std::cout << table1_markdown(r);
  std::cerr << "dlc_bench: wrote " << md << ", " << json << "\n";
  return 0;
}

int run(const BenchOptions& options) {
  const dlc::PlannerContext ctx = dlc::PlannerContext::load(options.data_dir);
  std::vector<std::string> motions;
  try {
    motions = resolve_motions(ctx.catalogue, options.motions);
  } catch (const std::invalid_argument& e) {
    std::cerr << "dlc_bench: " << e.what() << "\n";
    return 2;
  }
  dlc::bench::BenchSettings settings;
  settings.date = utc_now();
  settings.cores = std::max(1u, std::thread::hardware_concurrency());
  settings.cpu_model = cpu_model();
  settings.load_before = load_average();
  settings.threads = options.threads == 0 ? settings.cores : options.threads;
  settings.seed = options.seed;
  settings.targets = options.targets;
  settings.quick = options.quick;
  settings.ablation = options.ablation;
  const dlc::PlannerParameters defaults;
  settings.population = defaults.population;
  settings.max_generations = defaults.de.max_generations;

  dlc::bench::BenchResults results =
      prepare_results(ctx, motions, select_configs(options, settings.threads), settings);
  std::filesystem::create_directories(options.out_dir);
  const BenchPaths paths(options.out_dir);
  dlc::bench::Checkpoint checkpoint =
      options.resume ? dlc::bench::Checkpoint::resume(paths.checkpoint, settings.seed)
                     : dlc::bench::Checkpoint::start_fresh(paths.checkpoint, settings.seed);
  dlc::optim::ThreadPool all_threads(settings.threads);
  dlc::optim::ThreadPool one_thread(1);

  if (!run_benchmark(ctx, results, checkpoint, all_threads, one_thread))
    return interrupted(paths, checkpoint.size());
  const std::string convergence = convergence_csv(ctx, motions, settings.seed, all_threads);
  if (convergence.empty()) return interrupted(paths, checkpoint.size());

  results.settings.load_after = load_average();
  summarize_all(results);
  dlc::cli::write_file_atomically(paths.json, dlc::bench::results_to_json(results).dump(2) + "\n");
  dlc::cli::write_file_atomically(paths.markdown, dlc::bench::markdown_document(results));
  dlc::cli::write_file_atomically(paths.convergence, convergence);
  std::cout << dlc::bench::markdown_tables(results);
  std::cerr << "dlc_bench: wrote " << paths.markdown << ", " << paths.json << ", "
            << paths.convergence << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Benchmark the DLC jump planner: solve time, success, ablation, threads"};
  dlc::cli::setup(app, "dlc_bench", "130 interrupted (continue with --resume)");
  BenchOptions options;
  app.add_option("--motions", options.motions, "'all' or a comma-separated list of motions")
      ->delimiter(',');
  auto* targets_option =
      app.add_option("--targets", options.targets, "random targets per motion (--quick: 5)")
          ->transform(dlc::cli::unsigned_in(1, 100000));
  app.add_option("--seed", options.seed,
                 "benchmark seed (targets and planner seeds derive from it)")
      ->transform(dlc::cli::seed());
  app.add_option("--threads", options.threads, "planner threads (0: all cores)")
      ->transform(dlc::cli::unsigned_in(0, 256));
  app.add_flag("--ablation,!--no-ablation", options.ablation,
               "also run plain DE, + LHS and DLC on 1 thread (default on)");
  app.add_option("--out-dir", options.out_dir,
                 "output directory, created when missing (its results are replaced)");
  app.add_flag("--quick", options.quick, "smoke run: 5 targets, DLC and plain DE only");
  app.add_flag("--resume", options.resume, "skip runs already in the out dir's checkpoint");
  app.add_option("--data-dir", options.data_dir, "library_data directory");
  app.add_flag("--table1", options.table1,
               "the paper's Table I instead: targets perturbed around library entries, planned "
               "with and without the library (front_jump, backflip, two_leg_jump); writes "
               "table1.md and table1.json");
  app.add_option("--library", options.library,
                 "pre-motion library for --table1 (default: <data-dir>/premotion)");
  app.add_option("--perturbation", options.perturbation,
                 "--table1: largest offset of each length field from the entry's target, m")
      ->transform(dlc::cli::real_in(0.0, 1.0));
  app.add_option("--library-radius", options.radius,
                 "--table1: LHS radius around D_res*, fraction of each bound (default 0.03)")
      ->transform(dlc::cli::real_in(0.001, 1.0));
  app.add_option("--time-scale-steps", options.time_scale_steps,
                 "--table1: time-scaled tries of the library seeds before a population (default "
                 "the planner's, " +
                     std::to_string(dlc::PlannerParameters{}.warm_start.time_scale_steps) +
                     "; 0 = none)")
      ->transform(dlc::cli::unsigned_in(0, 100));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (!std::filesystem::is_directory(options.data_dir))
    return dlc::cli::bad_input("dlc_bench",
                               "--data-dir " + options.data_dir + " is not a directory");
  // Made and tried now: the results of hours of planning must not meet a path error.
  if (const std::string err = dlc::cli::prepare_output_dir("--out-dir", options.out_dir);
      !err.empty())
    return dlc::cli::bad_input("dlc_bench", err);
  if (options.quick && targets_option->count() == 0) options.targets = kQuickTargets;

  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  try {
    if (options.table1) return run_table1(options);
    return run(options);
  } catch (const dlc::bench::CheckpointMismatch& e) {
    std::cerr << "dlc_bench: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dlc_bench: " << e.what() << "\n";
    return 1;
  }
}
