#pragma once
// Building, merging and verifying pre-motion libraries (dlc.library/1): the grid of targets, one
// seeded planner run per entry, the merge policy and the re-evaluation of stored entries. The
// dlc_library tool is a command line around these.
#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc/library_grid.hpp"
#include "dlc/optim/thread_pool.hpp"
#include "dlc/planner.hpp"
#include "dlc/premotion_library.hpp"

namespace dlc {

// A build or merge that cannot go on as asked (an unknown motion, a resumed library made with
// other settings): the message says what to change.
struct LibraryBuildError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Planner runs per entry before it is stored as infeasible (the lowest fitness of them).
constexpr std::size_t kLibraryAttempts = 3;

struct LibraryGridTarget {
  std::string motion, id;
  Target target;
};

// The motions a build covers: "all" (or none given) is every flat-ground motion of the catalogue;
// otherwise the named ones, each once. Throws LibraryBuildError for an unknown motion or one with
// its own terrain (entries are flat-ground).
std::vector<std::string> library_motions(const MotionCatalogue& catalogue,
                                         const std::vector<std::string>& requested);
// Every grid target of the motions, motion by motion, in grid order.
std::vector<LibraryGridTarget> library_grid_targets(const MotionCatalogue& catalogue,
                                                    const std::vector<std::string>& motions,
                                                    double step);
// The header's grid_entries and complete, from its motions and step.
void update_library_coverage(PremotionLibrary& library, const MotionCatalogue& catalogue);

// The planner seed of an entry's attempt: from the build seed and the entry id, so an entry's
// plan does not depend on which shard or thread built it.
std::uint64_t library_entry_seed(std::uint64_t build_seed, const std::string& id,
                                 std::size_t attempt);
// The library entry of a planner run (stats.attempts 1).
LibraryEntry library_entry_of_plan(const std::string& id, const Plan& plan);
// Up to kLibraryAttempts seeded cold runs, the first feasible one kept (else the lowest fitness).
// Serial planner: builds parallelise over entries.
LibraryEntry solve_library_entry(const PlannerContext& ctx, const LibraryGridTarget& target,
                                 std::uint64_t build_seed);

struct LibraryBuildOptions {
  std::vector<std::string> motions{"all"};
  std::string out;  // the library directory, written every checkpoint_seconds
  double step = kDefaultLibraryStep;
  std::uint64_t seed = 1;
  std::size_t shard_index = 1, shard_count = 1;  // this build's share of the grid: k % N == i - 1
  bool resume = false;                           // keep the entries already in out
  std::size_t max_entries = 0;                   // stop after this many new entries (0: all)
  double checkpoint_seconds = 2.0;
  double progress_seconds = 1.0;
};

struct LibraryBuildProgress {
  std::size_t slice = 0;         // grid targets of this shard
  std::size_t already_done = 0;  // of them, in the library before this run
  std::size_t to_solve = 0;      // in this run
  std::size_t solved = 0, infeasible = 0;
  double elapsed_s = 0;
};

// What a build is about to do, reported once before the first entry is solved.
struct LibraryBuildPlan {
  bool resumed = false;            // the library in out was loaded
  std::size_t entries_before = 0;  // its entries
  std::size_t slice = 0, already_done = 0, missing = 0, to_solve = 0;  // as in the progress
};

struct LibraryBuildResult {
  LibraryBuildProgress progress;  // the final counts
  bool resumed = false;
  bool interrupted = false;  // stop() said so before every entry was solved
  bool limited = false;      // max_entries left targets for another run
  std::size_t missing = 0;   // targets of the shard not in the library before this run
  std::size_t threads = 0;
  PremotionLibrary library;  // as saved
};

// Builds (or resumes) the library in options.out with the pool's threads, one entry per task.
// stop() is polled before each entry: the entries in flight finish and are saved. progress() is
// called about every progress_seconds and at the end, on_plan (when given) once before the first
// entry. Throws LibraryBuildError when a resumed library was made with another generator, step or
// seed.
LibraryBuildResult build_library(const PlannerContext& ctx, const LibraryBuildOptions& options,
                                 optim::ThreadPool& pool, const std::function<bool()>& stop,
                                 const std::function<void(const LibraryBuildProgress&)>& progress,
                                 const std::function<void(const LibraryBuildPlan&)>& on_plan = {});

// The merge of libraries of one robot model, generator and step: every entry of every input;
// for an id in several, the feasible one, then the lower fitness. Throws LibraryError naming
// the inputs when they do not fit together or not the loaded robot model.
struct LibraryMergeReport {
  std::size_t duplicates = 0;  // ids present in more than one input
  std::size_t conflicts = 0;   // of them, with different solutions
};
PremotionLibrary merge_libraries(const PlannerContext& ctx,
                                 const std::vector<PremotionLibrary>& inputs,
                                 const std::vector<std::string>& input_names,
                                 LibraryMergeReport* report);

// Re-evaluates a stored entry with the current robot model and planner: nothing when it
// reproduces (feasibility, fitness and energy within 1e-9 relative), else what differs.
std::optional<std::string> check_library_entry(const PlannerContext& ctx,
                                               const LibraryEntry& entry);

}  // namespace dlc
