// dlc_library: builds, merges, verifies and describes pre-motion libraries (format dlc.library/1,
// library_data/README.md).
//   build --motions all|a,b --out DIR [--step 0.05] [--seed S] [--threads N] [--shard i/N]
//         [--resume] [--max-entries N]
//   merge OUT IN1 IN2 ...
//   check [DIR]        re-verifies every entry with the current robot model and planner
//   check [DIR] --sim [--redo] [--replan N] [--threads N] [--keep-plans DIR]
//                      also runs every feasible entry's plan in the simulator and records
//                      landed and landing error in the index (resumable: checked entries are
//                      skipped unless --redo)
//   info [DIR] [--json]
// Exit codes: 0 done, 1 a library or data file is bad (check: any entry failed; with --sim also
// any feasible entry that did not land), 2 invalid input, 130 build or sim check interrupted (the
// library holds every finished entry; continue with --resume, or run check --sim again).
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "dlc/file_io.hpp"
#include "dlc/library_build.hpp"
#include "dlc/library_grid.hpp"
#include "dlc/optim/random.hpp"
#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#ifdef DLC_HAVE_SIM
#include "dlc_sim/jump_run.hpp"
#endif

namespace {

constexpr double kCheckpointSeconds = 2.0;  // the library is rewritten at least this often
constexpr double kProgressSeconds = 1.0;    // progress line period

volatile std::sig_atomic_t g_stop_requested = 0;

// The first Ctrl-C lets the entries in flight finish and be saved; a second one kills at once
// (the last checkpoint is still a valid library).
extern "C" void request_stop(int signal) {
  g_stop_requested = 1;
  std::signal(signal, SIG_DFL);
}

// A path as printed: relative to the working directory when it lies below it.
std::string display_path(const std::string& path) {
  std::error_code ec;
  const std::filesystem::path rel = std::filesystem::proximate(path, ec);
  if (ec || rel.empty() || *rel.begin() == "..") return path;
  return rel.string();
}

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds)) return "-";
  const long s = std::lround(seconds);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%ld:%02ld", s / 60, s % 60);
  return buf;
}

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

struct BuildOptions {
  std::vector<std::string> motions{"all"};
  std::string out;
  double step = dlc::kDefaultLibraryStep;
  std::uint64_t seed = 1;
  std::size_t threads = 0;
  std::string shard = "1/1";
  bool resume = false;
  std::size_t max_entries = 0;  // 0 = no limit
};

std::pair<std::size_t, std::size_t> parse_shard(const std::string& s) {
  // Strict decimal on both sides: sscanf's %zu would read "1/-1" as shard 1 of 2^64 - 1.
  const std::size_t slash = s.find('/');
  const auto i = dlc::cli::parse_unsigned(s.substr(0, slash));
  const auto n =
      slash == std::string::npos ? std::nullopt : dlc::cli::parse_unsigned(s.substr(slash + 1));
  if (!i || !n || *n == 0 || *i == 0 || *i > *n || *n > 100000)
    throw UsageError("--shard must be i/N with 1 <= i <= N <= 100000 (got '" + s + "')");
  return {*i, *n};
}

// Empty when dir may receive a library: refused when it is no directory or cannot be written,
// and when it already holds one that neither --resume nor --force was given for.
std::string check_library_out(const std::string& option, const std::string& dir, bool keep_allowed,
                              bool force) {
  if (!keep_allowed && !force && std::filesystem::exists(dlc::PremotionLibrary::index_path(dir)))
    return option + " " + dir + " already holds a library; pass --force to replace it" +
           (option == "--out" ? " or --resume to continue it" : "");
  return dlc::cli::prepare_output_dir(option, dir);
}

int build(const dlc::PlannerContext& ctx, const BuildOptions& o) {
  if (o.out.empty()) throw UsageError("build needs --out DIR");
  dlc::LibraryBuildOptions options;
  options.motions = o.motions;
  options.out = o.out;
  options.step = o.step;
  options.seed = o.seed;
  std::tie(options.shard_index, options.shard_count) = parse_shard(o.shard);
  options.resume = o.resume;
  options.max_entries = o.max_entries;
  options.checkpoint_seconds = kCheckpointSeconds;
  options.progress_seconds = kProgressSeconds;
  auto progress = [](const dlc::LibraryBuildProgress& p) {
    const double rate = p.elapsed_s > 0 ? static_cast<double>(p.solved) / p.elapsed_s : 0;
    const double eta = rate > 0 ? static_cast<double>(p.to_solve - p.solved) / rate : std::nan("");
    std::fprintf(stderr,
                 "dlc_library: %zu/%zu done (%zu infeasible), %.1f entries/s, elapsed %s, ETA %s\n",
                 p.already_done + p.solved, p.slice, p.infeasible, rate,
                 format_duration(p.elapsed_s).c_str(), format_duration(eta).c_str());
  };
  const std::string index = dlc::PremotionLibrary::index_path(o.out);
  // What this build will do, before the first entry is solved.
  auto announce = [&](const dlc::LibraryBuildPlan& plan) {
    if (o.resume && !plan.resumed)
      std::cerr << "dlc_library: no library at " << o.out << ", starting fresh\n";
    if (plan.resumed)
      std::cerr << "dlc_library: resuming " << index << " (" << plan.entries_before
                << " entries)\n";
    std::cerr << "dlc_library: " << plan.slice << " grid targets in this build (shard "
              << options.shard_index << "/" << options.shard_count << ", step " << o.step << " m), "
              << plan.already_done << " already done, " << plan.missing << " to solve";
    if (plan.to_solve < plan.missing)
      std::cerr << " (" << plan.to_solve << " in this run: --max-entries)";
    std::cerr << "\n";
  };
  dlc::optim::ThreadPool pool(o.threads);
  const dlc::LibraryBuildResult r = dlc::build_library(
      ctx, options, pool, [] { return g_stop_requested != 0; }, progress, announce);
  const dlc::PremotionLibrary& lib = r.library;
  if (r.interrupted || r.limited) {
    std::cerr << "dlc_library: " << (r.interrupted ? "interrupted" : "stopped (--max-entries)")
              << "; " << lib.size() << " finished entries are in " << index
              << " (continue with --resume)\n";
    return 130;
  }
  std::size_t lib_infeasible = 0;
  for (const dlc::LibraryEntry& e : lib.entries()) lib_infeasible += e.feasible ? 0 : 1;
  std::printf("library      %s\n", display_path(index).c_str());
  std::printf("entries      %zu (%zu infeasible after %zu attempts each), grid %zu, %s\n",
              lib.size(), lib_infeasible, dlc::kLibraryAttempts, lib.header().grid_entries,
              lib.header().complete ? "complete" : "partial");
  for (const auto& [m, n] : lib.count_per_motion()) std::printf("  %-14s %zu\n", m.c_str(), n);
  std::printf("solved now   %zu in %.1f s on %zu threads\n", r.progress.solved,
              r.progress.elapsed_s, r.threads);
  return 0;
}

int merge(const dlc::PlannerContext& ctx, const std::string& out,
          const std::vector<std::string>& inputs) {
  if (inputs.empty()) throw UsageError("merge needs OUT and at least one input library");
  std::vector<dlc::PremotionLibrary> libs;
  std::vector<std::string> names;
  for (const std::string& in : inputs) {
    libs.push_back(dlc::PremotionLibrary::load(in, ""));
    names.push_back(dlc::PremotionLibrary::index_path(in));
  }
  dlc::LibraryMergeReport report;
  dlc::PremotionLibrary merged = dlc::merge_libraries(ctx, libs, names, &report);
  merged.save(out);
  std::printf(
      "merged       %zu libraries into %s: %zu entries (%zu duplicate ids, %zu with "
      "different solutions: the better kept), grid %zu, %s\n",
      libs.size(), display_path(dlc::PremotionLibrary::index_path(out)).c_str(), merged.size(),
      report.duplicates, report.conflicts, merged.header().grid_entries,
      merged.header().complete ? "complete" : "partial");
  return 0;
}

std::uintmax_t dir_size(const std::string& dir) {
  std::uintmax_t total = 0;
  std::error_code ec;
  for (const auto& f : std::filesystem::recursive_directory_iterator(dir, ec))
    if (f.is_regular_file(ec)) total += f.file_size(ec);
  return total;
}

struct SimCheckOptions {
  bool enabled = false;
  bool redo = false;  // re-run entries that already carry a result
  unsigned threads = 0;
  std::string keep_plans;  // directory for the plan files run (empty: a temporary one, removed)
  std::size_t replan = 0;  // planner seeds tried for an entry that does not land
};

struct CheckFailure {
  std::string id, what;
};

#ifdef DLC_HAVE_SIM
// Runs a plan in the simulator (through a plan file in work_dir named after the entry).
dlc::LibrarySimCheck simulate_plan(const dlc::PlannerContext& ctx, const dlc::Plan& plan,
                                   const std::string& id, const std::string& work_dir) {
  std::string name = id;
  std::replace(name.begin(), name.end(), '/', '_');
  const std::string path = work_dir + "/" + name + ".json";
  dlc::write_json_file(path, dlc::plan_to_json(ctx.model, plan, 1.0 / ctx.model.control_rate_hz));
  const dlc::sim::SimResult r = dlc::sim::run_plan_file(path, dlc::sim::RunOptions{});
  return {r.landed, r.landing_error};
}

// The entry's D_res planned at its target (no search) and run in the simulator. When it does not
// land and replan > 0: up to replan further planner seeds (the build's attempt numbers after its
// own, cold), and the first feasible plan that lands replaces the entry.
dlc::LibraryEntry simulate_entry(const dlc::PlannerContext& ctx, const dlc::LibraryEntry& e,
                                 std::uint64_t build_seed, std::size_t replan,
                                 const std::string& work_dir) {
  dlc::JumpRequest request;
  request.target = e.target;
  const dlc::Plan plan =
      dlc::plan_from_waypoints(ctx, e.motion, request, e.d_res, dlc::PlannerParameters{});
  dlc::LibraryEntry out = e;
  out.sim = simulate_plan(ctx, plan, e.id, work_dir);
  for (std::size_t k = 0; k < replan && !out.sim->landed && !g_stop_requested; ++k) {
    dlc::PlannerParameters params;
    const std::size_t attempt = std::max(e.stats.attempts, dlc::kLibraryAttempts) + k;
    params.seed = dlc::library_entry_seed(build_seed, e.id, attempt);
    const dlc::Plan candidate = dlc::plan_jump(ctx, e.motion, e.target, params, nullptr);
    if (!candidate.feasible) continue;
    const dlc::LibrarySimCheck sim = simulate_plan(ctx, candidate, e.id, work_dir);
    if (!sim.landed) continue;
    out = dlc::library_entry_of_plan(e.id, candidate);
    out.stats.attempts = attempt + 1;
    out.sim = sim;
  }
  return out;
}

// Runs the feasible entries without a result (all with --redo; with --replan also those that did
// not land) in the simulator, saving the
// index every kCheckpointSeconds. Returns the number of feasible entries that did not land, or
// -1 when interrupted.
long sim_check(const dlc::PlannerContext& ctx, const std::string& dir, dlc::PremotionLibrary* lib,
               const SimCheckOptions& options) {
  // The entries to run, copied: saving the index re-sorts the library's entries.
  std::vector<dlc::LibraryEntry> pending;
  std::size_t already = 0;
  for (const dlc::LibraryEntry& e : lib->entries()) {
    if (!e.feasible) continue;
    if (options.redo || !e.sim || (options.replan > 0 && !e.sim->landed))
      pending.push_back(e);
    else
      ++already;
  }
  const std::string work = options.keep_plans.empty()
                               ? (std::filesystem::temp_directory_path() /
                                  ("dlc_library_sim_" + std::to_string(::getpid())))
                                     .string()
                               : options.keep_plans;
  std::filesystem::create_directories(work);
  std::printf("sim check    %zu feasible entries to run in the simulator (%zu checked before)\n",
              pending.size(), already);
  std::fflush(stdout);
  std::mutex mutex;
  std::vector<dlc::LibraryEntry> results;
  const std::uint64_t build_seed = lib->header().seeds.empty() ? 1 : lib->header().seeds.front();
  std::string first_error;
  std::size_t done = 0;
  const auto start = std::chrono::steady_clock::now();
  auto last_save = start, last_progress = start;
  auto save = [&] {               // under mutex
    if (results.empty()) return;  // nothing new: the index stays as it is, timestamp included
    for (dlc::LibraryEntry& e : results) lib->put(std::move(e));
    results.clear();
    lib->save(dir);
    last_save = std::chrono::steady_clock::now();
  };
  dlc::optim::ThreadPool pool(options.threads);
  pool.parallel_for(pending.size(), [&](std::size_t i) {
    if (g_stop_requested) return;
    const dlc::LibraryEntry& entry = pending[i];
    dlc::LibraryEntry checked;
    std::string error;
    try {
      checked = simulate_entry(ctx, entry, build_seed, options.replan, work);
    } catch (const std::exception& ex) {
      error = entry.id + ": " + ex.what();
    }
    const std::lock_guard<std::mutex> lock(mutex);
    if (!error.empty()) {
      if (first_error.empty()) first_error = error;
      g_stop_requested = 1;
      return;
    }
    results.push_back(std::move(checked));
    const std::size_t n = ++done;
    const auto now = std::chrono::steady_clock::now();
    if (std::chrono::duration<double>(now - last_progress).count() >= kProgressSeconds ||
        n == pending.size()) {
      const double elapsed = std::chrono::duration<double>(now - start).count();
      std::fprintf(stderr, "dlc_library: sim %zu/%zu, %.1f entries/s, ETA %.0f s\n", n,
                   pending.size(), n / elapsed, (pending.size() - n) * elapsed / n);
      last_progress = now;
    }
    if (std::chrono::duration<double>(now - last_save).count() >= kCheckpointSeconds) save();
  });
  save();
  if (options.keep_plans.empty()) std::filesystem::remove_all(work);
  if (!first_error.empty()) throw std::runtime_error("sim check: " + first_error);
  if (g_stop_requested) return -1;
  // Per motion: checked, landed, median and largest landing error.
  std::map<std::string, std::vector<const dlc::LibraryEntry*>> per_motion;
  for (const dlc::LibraryEntry& e : lib->entries())
    if (e.feasible && e.sim) per_motion[e.motion].push_back(&e);
  long not_landed = 0;
  std::printf("%-18s %8s %7s %10s %10s\n", "motion", "checked", "landed", "median m", "max m");
  for (auto& [m, list] : per_motion) {
    std::vector<double> err;
    std::size_t landed = 0;
    for (const dlc::LibraryEntry* e : list) {
      err.push_back(e->sim->landing_error);
      landed += e->sim->landed ? 1 : 0;
    }
    std::sort(err.begin(), err.end());
    const double median = err.size() % 2 ? err[err.size() / 2]
                                         : 0.5 * (err[err.size() / 2 - 1] + err[err.size() / 2]);
    std::printf("%-18s %8zu %7zu %10.3f %10.3f\n", m.c_str(), list.size(), landed, median,
                err.back());
    not_landed += static_cast<long>(list.size() - landed);
  }
  for (const dlc::LibraryEntry& e : lib->entries())
    if (e.feasible && e.sim && !e.sim->landed)
      std::printf("NOT LANDED  entry '%s' (landing error %.3f m)\n", e.id.c_str(),
                  e.sim->landing_error);
  return not_landed;
}
#endif

int check(const dlc::PlannerContext& ctx, const std::string& dir, const SimCheckOptions& sim) {
  const std::string index = dlc::PremotionLibrary::index_path(dir);
  const auto t0 = std::chrono::steady_clock::now();
  dlc::PremotionLibrary lib;
  try {
    lib = dlc::PremotionLibrary::load(dir, ctx.model.hash());
  } catch (const dlc::LibraryError& e) {
    std::printf("FAIL  %s\n", e.what());
    std::printf("check: the library does not load; 0 entries verified\n");
    return 1;
  }
  const double load_ms = seconds_since(t0) * 1e3;
  std::printf("library      %s: format %s, checksums ok, robot-model hash %s (matches)\n",
              display_path(index).c_str(), lib.header().format.c_str(),
              lib.header().robot_model_hash.c_str());
  const auto t1 = std::chrono::steady_clock::now();
  std::vector<std::optional<std::string>> verdicts(lib.size());
  dlc::optim::ThreadPool pool(0);
  pool.parallel_for(lib.size(), [&](std::size_t k) {
    verdicts[k] = dlc::check_library_entry(ctx, lib.entries()[k]);
  });
  std::map<std::string, std::array<std::size_t, 3>> per_motion;  // entries, feasible, failed
  std::vector<CheckFailure> failures;
  for (std::size_t k = 0; k < lib.size(); ++k) {
    const dlc::LibraryEntry& e = lib.entries()[k];
    auto& row = per_motion[e.motion];
    ++row[0];
    row[1] += e.feasible ? 1 : 0;
    if (verdicts[k]) {
      ++row[2];
      failures.push_back({e.id, *verdicts[k]});
    }
  }
  std::printf("%-14s %8s %9s %8s\n", "motion", "entries", "feasible", "failed");
  for (const auto& [m, row] : per_motion)
    std::printf("%-14s %8zu %9zu %8zu\n", m.c_str(), row[0], row[1], row[2]);
  for (const CheckFailure& f : failures)
    std::printf("FAIL  entry '%s': %s\n", f.id.c_str(), f.what.c_str());
  std::printf("check: %zu entries re-evaluated in %.0f ms (load %.0f ms): %zu ok, %zu failed\n",
              lib.size(), seconds_since(t1) * 1e3, load_ms, lib.size() - failures.size(),
              failures.size());
  if (!sim.enabled) return failures.empty() ? 0 : 1;
  if (!failures.empty()) {
    std::printf("sim check: not run, the entries above do not reproduce (rebuild the library)\n");
    return 1;
  }
#ifdef DLC_HAVE_SIM
  const long not_landed = sim_check(ctx, dir, &lib, sim);
  if (not_landed < 0) {
    std::printf("sim check: interrupted; the results so far are saved (run it again to go on)\n");
    return 130;
  }
  std::printf("sim check: results recorded in %s; %ld feasible entries did not land\n",
              display_path(index).c_str(), not_landed);
  return not_landed == 0 ? 0 : 1;
#else
  throw UsageError("--sim needs the simulator, and this build has none (MuJoCo missing)");
#endif
}

int info(const dlc::PlannerContext& ctx, const std::string& dir, bool json) {
  const auto t0 = std::chrono::steady_clock::now();
  const dlc::PremotionLibrary lib = dlc::PremotionLibrary::load(dir, "");
  const double load_ms = seconds_since(t0) * 1e3;
  const dlc::LibraryHeader& h = lib.header();
  const std::uintmax_t size = dir_size(dir);
  const bool hash_ok = h.robot_model_hash == ctx.model.hash();
  std::map<std::string, std::size_t> grid_per_motion;
  for (const std::string& m : h.motions)
    if (ctx.catalogue.contains(m))
      grid_per_motion[m] = dlc::library_grid(ctx.catalogue.get(m), h.step).size();
  struct Row {
    std::size_t entries = 0, feasible = 0;
    std::map<std::string, std::pair<double, double>> span;  // varying field -> min, max
  };
  std::map<std::string, Row> rows;
  for (const dlc::LibraryEntry& e : lib.entries()) {
    Row& r = rows[e.motion];
    ++r.entries;
    r.feasible += e.feasible ? 1 : 0;
    if (!ctx.catalogue.contains(e.motion)) continue;
    for (const dlc::GridField& f : dlc::library_grid_fields(ctx.catalogue.get(e.motion), h.step)) {
      const double v = dlc::target_field(e.target, f.name);
      auto it = r.span.find(f.name);
      if (it == r.span.end())
        r.span[f.name] = {v, v};
      else
        it->second = {std::min(it->second.first, v), std::max(it->second.second, v)};
    }
  }
  std::size_t feasible = 0;
  for (const auto& [m, r] : rows) feasible += r.feasible;
  if (json) {
    nlohmann::ordered_json j;
    j["library"] = display_path(dlc::PremotionLibrary::index_path(dir));
    j["format"] = h.format;
    j["generator"] = h.generator;
    j["created"] = h.created;
    j["robot_model"] = h.robot_model;
    j["robot_model_hash"] = h.robot_model_hash;
    j["robot_model_hash_matches"] = hash_ok;
    j["seeds"] = nlohmann::ordered_json::array();
    for (const auto s : h.seeds) j["seeds"].push_back(std::to_string(s));
    j["step"] = h.step;
    j["entries"] = lib.size();
    j["feasible"] = feasible;
    j["grid_entries"] = h.grid_entries;
    j["complete"] = h.complete;
    j["per_motion"] = nlohmann::ordered_json::object();
    j["per_motion_feasible"] = nlohmann::ordered_json::object();
    j["coverage"] = nlohmann::ordered_json::object();
    for (const auto& [m, r] : rows) {
      j["per_motion"][m] = r.entries;
      j["per_motion_feasible"][m] = r.feasible;
      if (grid_per_motion.count(m) && grid_per_motion[m] > 0)
        j["coverage"][m] = static_cast<double>(r.entries) / grid_per_motion[m];
    }
    j["size_bytes"] = size;
    j["load_ms"] = load_ms;
    std::cout << j.dump(2) << "\n";
    return 0;
  }
  std::printf("library      %s\n", display_path(dlc::PremotionLibrary::index_path(dir)).c_str());
  std::printf("format       %s, generator \"%s\"\n", h.format.c_str(), h.generator.c_str());
  std::printf("created      %s, seeds", h.created.c_str());
  for (const auto s : h.seeds) std::printf(" %llu", static_cast<unsigned long long>(s));
  std::printf("\n");
  std::printf("robot model  %s %s (%s)\n", h.robot_model.c_str(), h.robot_model_hash.c_str(),
              hash_ok ? "matches the loaded robot model" : "DOES NOT match the loaded robot model");
  std::printf("entries      %zu (%zu feasible) of a %zu-target grid, step %.3g m (%s)\n",
              lib.size(), feasible, h.grid_entries, h.step, h.complete ? "complete" : "partial");
  std::printf("size         %.1f kB on disk, loaded in %.1f ms\n", size / 1000.0, load_ms);
  std::printf("%-14s %7s %8s %5s %8s  %s\n", "motion", "entries", "feasible", "grid", "coverage",
              "target span");
  for (const auto& [m, r] : rows) {
    std::string span;
    char buf[96];
    for (const auto& [f, mm] : r.span) {
      std::snprintf(buf, sizeof buf, "%s%s [%.3f, %.3f]", span.empty() ? "" : "  ", f.c_str(),
                    mm.first, mm.second);
      span += buf;
    }
    const std::size_t g = grid_per_motion.count(m) ? grid_per_motion[m] : 0;
    std::printf("%-14s %7zu %8zu %5zu %7.0f%%  %s\n", m.c_str(), r.entries, r.feasible, g,
                g ? 100.0 * r.entries / g : 0.0, span.c_str());
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Build, merge, check and describe pre-motion libraries (dlc.library/1)"};
  dlc::cli::setup(app, "dlc_library",
                  "130 build interrupted (the library keeps every finished entry; continue with "
                  "--resume)");
  app.require_subcommand(1);
  std::string data_dir = dlc::default_data_dir();
  app.add_option("--data-dir", data_dir, "library_data directory (robot, catalogue, C-space)");

  BuildOptions b;
  auto* build_cmd = app.add_subcommand("build", "solve a uniform grid of targets per motion");
  build_cmd->add_option("--motions", b.motions, "'all' or a comma-separated list")->delimiter(',');
  build_cmd->add_option("--out", b.out, "library directory (index.yaml)")->required();
  build_cmd
      ->add_option("--step", b.step, "grid step of the length fields, m (angles: step x 2 rad/m)")
      ->transform(dlc::cli::real_in(0.01, 1.0));
  build_cmd->add_option("--seed", b.seed, "build seed (each entry's planner seed derives from it)")
      ->transform(dlc::cli::seed());
  build_cmd->add_option("--threads", b.threads, "entries solved in parallel (0: all cores)")
      ->transform(dlc::cli::unsigned_in(0, 256));
  build_cmd->add_option("--shard", b.shard,
                        "build slice i of N (1-based): grid targets k with k % N == i-1");
  build_cmd->add_flag("--resume", b.resume, "keep the entries already in --out, solve the rest");
  bool build_force = false;
  build_cmd->add_flag("--force", build_force, "replace a library already in --out")
      ->excludes("--resume");
  build_cmd
      ->add_option("--max-entries", b.max_entries,
                   "solve at most this many new entries, then stop as if interrupted (0: no limit)")
      ->transform(dlc::cli::unsigned_in(0, 100000000));

  std::string merge_out;
  std::vector<std::string> merge_in;
  auto* merge_cmd = app.add_subcommand("merge", "join libraries (e.g. shards) into OUT");
  merge_cmd->add_option("out", merge_out, "output library directory")->required();
  merge_cmd->add_option("inputs", merge_in, "input library directories")->required();
  bool merge_force = false;
  merge_cmd->add_flag("--force", merge_force, "replace a library already in OUT");

  std::string check_dir = dlc::PremotionLibrary::default_dir();
  auto* check_cmd = app.add_subcommand("check", "re-verify every entry with the current model");
  check_cmd->add_option("dir", check_dir, "library directory (default: the shipped library)");
  SimCheckOptions sim_check_options;
  check_cmd->add_flag("--sim", sim_check_options.enabled,
                      "also run every feasible entry's plan in the simulator and record landed "
                      "and landing error in the index");
  check_cmd->add_flag("--redo", sim_check_options.redo,
                      "--sim: run entries that already carry a result again");
  check_cmd
      ->add_option("--replan", sim_check_options.replan,
                   "--sim: for an entry that does not land, try up to this many more planner "
                   "seeds and keep the first feasible plan that lands")
      ->transform(dlc::cli::unsigned_in(0, 100));
  check_cmd->add_option("--keep-plans", sim_check_options.keep_plans,
                        "--sim: keep the plan files run in this directory (dlc_sim run replays "
                        "one)");
  check_cmd
      ->add_option("--threads", sim_check_options.threads,
                   "--sim: simulations in parallel (0: all cores)")
      ->transform(dlc::cli::unsigned_in(0, 256));

  std::string info_dir = dlc::PremotionLibrary::default_dir();
  bool info_json = false;
  auto* info_cmd = app.add_subcommand("info", "entries per motion, size on disk, coverage");
  info_cmd->add_option("dir", info_dir, "library directory (default: the shipped library)");
  info_cmd->add_flag("--json", info_json, "machine-readable summary");

  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (!std::filesystem::is_directory(data_dir))
    return dlc::cli::bad_input("dlc_library", "--data-dir " + data_dir + " is not a directory");
  // Outputs are checked before hours of solving, not at the first checkpoint.
  std::string out_error;
  try {
    if (*build_cmd) {
      parse_shard(b.shard);
      out_error = check_library_out("--out", b.out, b.resume, build_force);
    }
  } catch (const UsageError& e) {
    out_error = e.what();
  }
  if (*merge_cmd) out_error = check_library_out("OUT", merge_out, false, merge_force);
  if (!out_error.empty()) return dlc::cli::bad_input("dlc_library", out_error);
  // Only a build and a sim check stop gracefully; the other commands end at the first Ctrl-C.
  if (*build_cmd || (*check_cmd && sim_check_options.enabled)) {
    std::signal(SIGINT, request_stop);
    std::signal(SIGTERM, request_stop);
  }
  try {
    const dlc::PlannerContext ctx = dlc::PlannerContext::load(data_dir);
    if (*build_cmd) return build(ctx, b);
    if (*merge_cmd) return merge(ctx, merge_out, merge_in);
    if (*check_cmd) return check(ctx, check_dir, sim_check_options);
    if (*info_cmd) return info(ctx, info_dir, info_json);
  } catch (const UsageError& e) {
    std::cerr << "dlc_library: " << e.what() << "\n";
    return 2;
  } catch (const dlc::LibraryBuildError& e) {  // a motion or a resumed library that does not fit
    std::cerr << "dlc_library: " << e.what() << "\n";
    return 2;
  } catch (const std::invalid_argument& e) {
    std::cerr << "dlc_library: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dlc_library: " << e.what() << "\n";
    return 1;
  }
  return 2;
}
