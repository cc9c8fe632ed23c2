#include "dlc/library_build.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <set>

#include "dlc/file_io.hpp"
#include "dlc/library_grid.hpp"
#include "dlc/optim/random.hpp"

namespace dlc {
namespace {

constexpr double kCheckTolerance = 1e-9;  // relative, on fitness and energy

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

// A library's motions in catalogue order (motions the catalogue no longer has go last).
std::vector<std::string> catalogue_order(const MotionCatalogue& catalogue,
                                         const std::set<std::string>& motions) {
  std::vector<std::string> out;
  for (const std::string& n : catalogue.names())
    if (motions.count(n)) out.push_back(n);
  for (const std::string& m : motions)
    if (!catalogue.contains(m)) out.push_back(m);
  return out;
}

// The library to build into: the one in out when resuming (checked against the options), else a
// new one for the robot.
PremotionLibrary start_library(const PlannerContext& ctx, const LibraryBuildOptions& o,
                               bool* resumed) {
  const std::string index = PremotionLibrary::index_path(o.out);
  *resumed = o.resume && std::filesystem::exists(index);
  if (*resumed) {
    PremotionLibrary lib = PremotionLibrary::load(o.out, ctx.model.hash());
    const LibraryHeader& h = lib.header();
    if (h.generator != kLibraryGenerator)
      throw LibraryBuildError(index + " was made by generator '" + h.generator +
                              "'; this one is '" + kLibraryGenerator +
                              "': rebuild without --resume");
    if (std::fabs(h.step - o.step) > 1e-12)
      throw LibraryBuildError(index + " has grid step " + std::to_string(h.step) +
                              "; resume with that --step or rebuild without --resume");
    if (h.seeds != std::vector<std::uint64_t>{o.seed})
      throw LibraryBuildError(index + " was built with another --seed; resume with it");
    return lib;
  }
  LibraryHeader h;
  h.robot_model = ctx.model.name;
  h.robot_model_hash = ctx.model.hash();
  h.seeds = {o.seed};
  h.step = o.step;
  return PremotionLibrary(h);
}

}  // namespace

std::vector<std::string> library_motions(const MotionCatalogue& catalogue,
                                         const std::vector<std::string>& requested) {
  if (requested.empty() || (requested.size() == 1 && requested[0] == "all")) {
    // Entries record no terrain, so platform and window motions are not in "all".
    std::vector<std::string> flat;
    for (const std::string& n : catalogue.names())
      if (!catalogue.get(n).has_own_terrain()) flat.push_back(n);
    return flat;
  }
  std::vector<std::string> out;
  for (const std::string& m : requested) {
    if (!catalogue.contains(m)) {
      std::string known;
      for (const std::string& n : catalogue.names()) known += " " + n;
      throw LibraryBuildError("unknown motion '" + m + "' (known:" + known + ")");
    }
    if (catalogue.get(m).has_own_terrain())
      throw LibraryBuildError(
          "motion '" + m + "' has its own terrain or obstacles; library entries are flat-ground");
    if (std::find(out.begin(), out.end(), m) == out.end()) out.push_back(m);
  }
  return out;
}

std::vector<LibraryGridTarget> library_grid_targets(const MotionCatalogue& catalogue,
                                                    const std::vector<std::string>& motions,
                                                    double step) {
  std::vector<LibraryGridTarget> out;
  for (const std::string& m : motions) {
    if (!catalogue.contains(m)) continue;
    const MotionSpec& spec = catalogue.get(m);
    for (const Target& t : library_grid(spec, step))
      out.push_back({m, library_entry_id(spec, t), t});
  }
  return out;
}

void update_library_coverage(PremotionLibrary& lib, const MotionCatalogue& catalogue) {
  const std::vector<LibraryGridTarget> grid =
      library_grid_targets(catalogue, lib.header().motions, lib.header().step);
  std::size_t present = 0;
  for (const LibraryGridTarget& g : grid) present += lib.find(g.id) ? 1 : 0;
  lib.header().grid_entries = grid.size();
  lib.header().complete = present == grid.size();
}

std::uint64_t library_entry_seed(std::uint64_t build_seed, const std::string& id,
                                 std::size_t attempt) {
  const std::uint64_t per_entry = optim::Rng::derive_seed(
      build_seed, std::stoull(fnv1a64_hex(id.data(), id.size()), nullptr, 16));
  return optim::Rng::derive_seed(per_entry, attempt);
}

LibraryEntry library_entry_of_plan(const std::string& id, const Plan& plan) {
  LibraryEntry e;
  e.id = id;
  e.motion = plan.motion;
  e.target = plan.target;
  e.d_res = plan.d_res.to_array();
  e.fitness = plan.fitness;
  e.feasible = plan.feasible;
  e.violated_group = plan.violated_group;
  e.energy = plan.evaluation.energy();
  e.stats.solve_ms = plan.stats.solve_ms;
  e.stats.generations = plan.stats.generations;
  e.stats.evaluations = plan.stats.evaluations;
  e.stats.seed = plan.stats.seed;
  e.stats.stop_reason = plan.stats.stop_reason;
  return e;
}

LibraryEntry solve_library_entry(const PlannerContext& ctx, const LibraryGridTarget& g,
                                 std::uint64_t build_seed) {
  LibraryEntry best;
  for (std::size_t attempt = 0; attempt < kLibraryAttempts; ++attempt) {
    PlannerParameters params;  // the planner as shipped, cold
    params.seed = library_entry_seed(build_seed, g.id, attempt);
    const Plan plan = plan_jump(ctx, g.motion, g.target, params, nullptr);
    if (attempt == 0 || (plan.feasible && !best.feasible) ||
        (plan.feasible == best.feasible && plan.fitness < best.fitness))
      best = library_entry_of_plan(g.id, plan);
    best.stats.attempts = attempt + 1;
    if (best.feasible) break;
  }
  return best;
}

LibraryBuildResult build_library(const PlannerContext& ctx, const LibraryBuildOptions& o,
                                 optim::ThreadPool& pool, const std::function<bool()>& stop,
                                 const std::function<void(const LibraryBuildProgress&)>& progress,
                                 const std::function<void(const LibraryBuildPlan&)>& on_plan) {
  if (o.out.empty()) throw LibraryBuildError("a library build needs an output directory");
  if (o.shard_count == 0 || o.shard_index == 0 || o.shard_index > o.shard_count)
    throw LibraryBuildError("the shard must be i/N with 1 <= i <= N");
  const std::vector<std::string> motions = library_motions(ctx.catalogue, o.motions);
  const std::vector<LibraryGridTarget> grid = library_grid_targets(ctx.catalogue, motions, o.step);

  LibraryBuildResult r;
  r.library = start_library(ctx, o, &r.resumed);
  PremotionLibrary& lib = r.library;
  std::set<std::string> all_motions(lib.header().motions.begin(), lib.header().motions.end());
  all_motions.insert(motions.begin(), motions.end());
  lib.header().motions = catalogue_order(ctx.catalogue, all_motions);

  // This shard's slice of the grid, minus what is already there.
  std::vector<LibraryGridTarget> pending;
  LibraryBuildProgress& p = r.progress;
  for (std::size_t k = 0; k < grid.size(); ++k) {
    if (k % o.shard_count != o.shard_index - 1) continue;
    ++p.slice;
    if (!lib.find(grid[k].id)) pending.push_back(grid[k]);
  }
  r.missing = pending.size();
  p.already_done = p.slice - r.missing;
  r.limited = o.max_entries > 0 && pending.size() > o.max_entries;
  if (r.limited) pending.resize(o.max_entries);
  p.to_solve = pending.size();
  r.threads = pool.size();
  if (on_plan) on_plan({r.resumed, lib.size(), p.slice, p.already_done, r.missing, p.to_solve});

  const auto start = std::chrono::steady_clock::now();
  auto last_save = start, last_progress = start;
  std::size_t unsaved = 0;
  std::mutex mutex;  // guards lib, p and the clocks
  auto checkpoint = [&] {
    update_library_coverage(lib, ctx.catalogue);
    lib.save(o.out);
    unsaved = 0;
    last_save = std::chrono::steady_clock::now();
  };
  checkpoint();  // an empty or resumed library is valid from the start
  pool.parallel_for(pending.size(), [&](std::size_t k) {
    if (stop()) return;
    LibraryEntry e = solve_library_entry(ctx, pending[k], o.seed);
    const std::lock_guard<std::mutex> lock(mutex);
    p.infeasible += e.feasible ? 0 : 1;
    ++p.solved;
    ++unsaved;
    lib.put(std::move(e));
    if (seconds_since(last_save) >= o.checkpoint_seconds) checkpoint();
    if (seconds_since(last_progress) >= o.progress_seconds) {
      p.elapsed_s = seconds_since(start);
      progress(p);
      last_progress = std::chrono::steady_clock::now();
    }
  });
  checkpoint();
  p.elapsed_s = seconds_since(start);
  progress(p);
  r.interrupted = p.solved < pending.size();
  return r;
}

PremotionLibrary merge_libraries(const PlannerContext& ctx,
                                 const std::vector<PremotionLibrary>& libs,
                                 const std::vector<std::string>& names,
                                 LibraryMergeReport* report) {
  if (libs.empty()) throw LibraryBuildError("a merge needs at least one input library");
  const LibraryHeader& first = libs[0].header();
  auto name = [&](std::size_t i) { return i < names.size() ? names[i] : std::to_string(i); };
  for (std::size_t i = 0; i < libs.size(); ++i) {
    const LibraryHeader& h = libs[i].header();
    if (h.robot_model_hash != ctx.model.hash())
      throw LibraryError("merge: " + name(i) + " has robot-model hash " + h.robot_model_hash +
                         ", the loaded robot model " + ctx.model.hash());
    if (h.robot_model_hash != first.robot_model_hash || h.robot_model != first.robot_model)
      throw LibraryError("merge: " + name(i) + " and " + name(0) + " have different robot models");
    if (h.generator != first.generator)
      throw LibraryError("merge: " + name(i) + " was made by generator '" + h.generator + "', " +
                         name(0) + " by '" + first.generator + "'");
    if (std::fabs(h.step - first.step) > 1e-12)
      throw LibraryError("merge: " + name(i) + " has grid step " + std::to_string(h.step) + ", " +
                         name(0) + " " + std::to_string(first.step));
  }
  LibraryHeader h = first;
  std::set<std::string> motions;
  std::set<std::uint64_t> seeds;
  for (const auto& lib : libs) {
    motions.insert(lib.header().motions.begin(), lib.header().motions.end());
    seeds.insert(lib.header().seeds.begin(), lib.header().seeds.end());
  }
  h.motions = catalogue_order(ctx.catalogue, motions);
  h.seeds.assign(seeds.begin(), seeds.end());
  PremotionLibrary merged(h);
  LibraryMergeReport counts;
  for (const PremotionLibrary& lib : libs)
    for (const LibraryEntry& e : lib.entries()) {
      const LibraryEntry* have = merged.find(e.id);
      if (!have) {
        merged.add(e);
        continue;
      }
      ++counts.duplicates;
      if (have->d_res == e.d_res) continue;
      ++counts.conflicts;
      // Different solutions of the same target: keep the feasible one, then the lower fitness.
      if ((e.feasible && !have->feasible) ||
          (e.feasible == have->feasible && e.fitness < have->fitness))
        merged.put(e);
    }
  update_library_coverage(merged, ctx.catalogue);
  if (report) *report = counts;
  return merged;
}

std::optional<std::string> check_library_entry(const PlannerContext& ctx, const LibraryEntry& e) {
  if (!ctx.catalogue.contains(e.motion)) return "motion '" + e.motion + "' is not in the catalogue";
  const MotionSpec& spec = ctx.catalogue.get(e.motion);
  if (const std::string err = spec.validate(e.target); !err.empty())
    return "target invalid for " + e.motion + ": " + err;
  if (library_entry_id(spec, e.target) != e.id)
    return "id does not match its target (expected '" + library_entry_id(spec, e.target) + "')";
  const PlannerParameters defaults;
  JumpRequest request;
  request.target = e.target;
  JumpSetup setup;
  if (const std::string err = make_jump_setup(ctx.model, spec, request, &setup); !err.empty())
    return "target invalid for " + e.motion + ": " + err;
  const JumpProblem problem(ctx.model, spec, setup, &ctx.cspace, defaults.problem);
  EvaluationOptions fine;
  fine.dt = defaults.problem.final_dt;
  const Evaluation ev = problem.evaluate(problem.encode(JumpWaypoints::from_array(e.d_res)), fine);
  const bool feasible = ev.violated_group() == 0;
  const double fitness = ev.fitness(spec.energy_ref);
  auto close = [](double a, double b) {
    return std::fabs(a - b) <= kCheckTolerance * std::max(1.0, std::fabs(b));
  };
  char buf[256];
  if (feasible != e.feasible) {
    std::snprintf(buf, sizeof buf, "stored %s, re-evaluated %s (violated group %d)",
                  e.feasible ? "feasible" : "infeasible", feasible ? "feasible" : "infeasible",
                  ev.violated_group());
    return std::string(buf);
  }
  if (!close(fitness, e.fitness)) {
    std::snprintf(buf, sizeof buf, "fitness stored %.12g, re-evaluated %.12g", e.fitness, fitness);
    return std::string(buf);
  }
  if (!close(ev.energy(), e.energy)) {
    std::snprintf(buf, sizeof buf, "energy stored %.12g J, re-evaluated %.12g J", e.energy,
                  ev.energy());
    return std::string(buf);
  }
  return std::nullopt;
}

}  // namespace dlc
