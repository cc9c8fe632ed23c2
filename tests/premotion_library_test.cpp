// The pre-motion library: the shipped library loads and covers the catalogue; damaged, foreign or
// stale files are errors naming the file and the entry; dlc_library build / resume / shards / merge
// give the same entries; the warm start finds the nearest entry, is reproducible and needs fewer
// generations than a cold start on a perturbed target.
#include "dlc/premotion_library.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "dlc/library_build.hpp"
#include "dlc/library_grid.hpp"
#include "dlc/plan_file.hpp"
#include "dlc_types/constants.hpp"
#include "test_support.hpp"

namespace {
using Catch::Matchers::Contains;

const dlc::PremotionLibrary& shipped() {
  static const dlc::PremotionLibrary lib = dlc::PremotionLibrary::load(
      dlc::PremotionLibrary::default_dir(), dlc_test::context().model.hash());
  return lib;
}

// A small library made of the shipped library's first entries, saved into dir.
dlc::PremotionLibrary small_library(const std::string& dir, std::size_t n = 4) {
  dlc::PremotionLibrary lib(shipped().header());
  for (std::size_t i = 0; i < n; ++i) lib.add(shipped().entries()[i]);
  lib.save(dir);
  return lib;
}

std::string load_error(const std::string& dir, const std::string& hash) {
  try {
    dlc::PremotionLibrary::load(dir, hash);
  } catch (const dlc::LibraryError& e) {
    return e.what();
  }
  return "";
}

// The solver's output of two entries (not the timings).
void check_same_entries(const dlc::PremotionLibrary& a, const dlc::PremotionLibrary& b) {
  REQUIRE(a.size() == b.size());
  for (const dlc::LibraryEntry& e : a.entries()) {
    INFO(e.id);
    const dlc::LibraryEntry* f = b.find(e.id);
    REQUIRE(f);
    CHECK(f->d_res == e.d_res);
    CHECK(f->fitness == e.fitness);
    CHECK(f->feasible == e.feasible);
    CHECK(f->energy == e.energy);
    CHECK(f->stats.generations == e.stats.generations);
    CHECK(f->stats.seed == e.stats.seed);
    CHECK(f->stats.attempts == e.stats.attempts);
  }
}

dlc::Plan plan(const std::string& motion, const dlc::Target& t, const dlc::PremotionLibrary* lib,
               dlc::optim::ThreadPool* pool, std::uint64_t seed = 3) {
  dlc::PlannerParameters params;
  params.seed = seed;
  params.warm_start.library = lib;
  return dlc::plan_jump(dlc_test::context(), motion, t, params, pool);
}

}  // namespace

TEST_CASE("The shipped library loads and covers every motion of the catalogue", "[library]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::PremotionLibrary& lib = shipped();
  CHECK(lib.size() >= 567);
  CHECK(lib.header().format == dlc::kLibraryFormat);
  CHECK(lib.header().robot_model_hash == ctx.model.hash());
  CHECK(lib.header().complete);
  const auto per_motion = lib.count_per_motion();
  for (const std::string& m : ctx.catalogue.names()) {
    INFO(m);
    // Entries are planned on flat ground; motions with their own terrain or obstacles are left out.
    if (ctx.catalogue.get(m).has_own_terrain()) {
      CHECK(per_motion.count(m) == 0);
      continue;
    }
    CHECK(per_motion.count(m) == 1);
    CHECK(per_motion.at(m) == dlc::library_grid(ctx.catalogue.get(m), lib.header().step).size());
  }
  std::size_t feasible = 0, landed = 0;
  for (const dlc::LibraryEntry& e : lib.entries()) {
    INFO(e.id);
    REQUIRE(ctx.catalogue.contains(e.motion));
    const dlc::MotionSpec& spec = ctx.catalogue.get(e.motion);
    CHECK(spec.validate(e.target).empty());
    CHECK(dlc::library_entry_id(spec, e.target) == e.id);
    feasible += e.feasible ? 1 : 0;
    // Every feasible entry has been run in the simulator (dlc_library check --sim after a
    // rebuild), so the warm start knows which ones land.
    if (e.feasible) CHECK(e.sim.has_value());
    if (e.feasible && e.sim) landed += e.sim->landed ? 1 : 0;
  }
  CHECK(feasible >= 0.98 * static_cast<double>(lib.size()));
  CHECK(landed >= 0.98 * static_cast<double>(feasible));
}

TEST_CASE("The grid of a motion follows its catalogue range", "[library]") {
  const dlc::MotionSpec& front = dlc_test::context().catalogue.get("front_jump");
  const auto fields = dlc::library_grid_fields(front, 0.05);
  REQUIRE(fields.size() == 2);  // x and z; pitch is pinned
  CHECK(fields[0].name == "x");
  CHECK(fields[0].points == 13);
  CHECK(fields[1].name == "z");
  CHECK(fields[1].points == 4);
  const auto grid = dlc::library_grid(front, 0.05);
  REQUIRE(grid.size() == 52);
  CHECK(grid.front().x == 0.2);
  CHECK(grid.back().x == 0.8);
  CHECK(grid.back().z == 0.35);
  CHECK(dlc::library_entry_id(front, grid.front()) == "front_jump/x0.200_z0.200");
  const dlc::MotionSpec& vertical = dlc_test::context().catalogue.get("vertical_jump");
  const auto vgrid = dlc::library_grid(vertical, 0.05);
  CHECK(vgrid.size() == 4 * 9);
  CHECK(dlc::library_entry_id(vertical, vgrid.front()) == "vertical_jump/z0.200_apex0.400");
}

TEST_CASE("A damaged, foreign or stale library is an error naming the file and entry",
          "[library]") {
  const std::string hash = dlc_test::context().model.hash();
  dlc_test::TempDir dir("library_bad");
  const std::string d = dir.path().string();
  const std::string index = dlc::PremotionLibrary::index_path(d);
  const dlc::PremotionLibrary lib = small_library(d);
  const std::string good = dlc_test::read_text(index);
  REQUIRE(dlc::PremotionLibrary::load(d, hash).size() == 4);

  SECTION("truncated in the middle of an entry") {
    dlc_test::write_text(index, good.substr(0, good.size() - 100));
    const std::string e = load_error(d, hash);
    CHECK_THAT(e, Contains(index));
    CHECK_THAT(e, Contains(lib.entries().back().id));
    CHECK_THAT(e, Contains("truncated"));
  }
  SECTION("truncated at a line break") {
    dlc_test::write_text(index, good.substr(0, good.rfind('\n', good.size() - 2) + 1));
    const std::string e = load_error(d, hash);
    CHECK_THAT(e, Contains(index));
    CHECK_THAT(e, Contains("truncated: 3 of 4 entries"));
  }
  SECTION("a flipped byte in an entry") {
    std::string bad = good;
    const std::size_t at = bad.find("d_res: [", bad.find(lib.entries()[1].id)) + 10;
    bad[at] = static_cast<char>(bad[at] ^ 0x01);
    dlc_test::write_text(index, bad);
    const std::string e = load_error(d, hash);
    CHECK_THAT(e, Contains(index));
    CHECK_THAT(e, Contains("entry '" + lib.entries()[1].id + "'"));
    CHECK_THAT(e, Contains("checksum mismatch"));
  }
  SECTION("a wrong format version") {
    std::string bad = good;
    bad.replace(bad.find("dlc.library/1"), 13, "dlc.library/9");
    dlc_test::write_text(index, bad);
    const std::string e = load_error(d, hash);
    CHECK_THAT(e, Contains(index));
    CHECK_THAT(e, Contains("'dlc.library/9' is not supported"));
  }
  SECTION("made for another robot model") {
    dlc::PremotionLibrary other = lib;
    other.header().robot_model_hash = "0123456789abcdef";
    other.save(d);  // a consistent file, checksums and all
    const std::string e = load_error(d, hash);
    CHECK_THAT(e, Contains(index));
    CHECK_THAT(e, Contains("robot-model hash 0123456789abcdef"));
    CHECK_THAT(e, Contains(hash));
    CHECK(dlc::PremotionLibrary::load(d, "").size() == 4);  // info may still read it
  }
  SECTION("missing") {
    std::filesystem::remove(index);
    CHECK_THAT(load_error(d, hash), Contains(index));
  }
}

TEST_CASE("dlc_library: resumed, sharded and merged, and full builds give the same entries",
          "[library][cli]") {
  dlc_test::TempDir dir("library_build");
  const std::string full = dir.file("full"), part = dir.file("part"), s1 = dir.file("s1"),
                    s2 = dir.file("s2"), merged = dir.file("merged"), cut = dir.file("cut");
  // front_jump at a 0.6 m step: x in {0.2, 0.8}, z in {0.2, 0.35}, 4 entries.
  const std::string grid = "--motions front_jump --step 0.6 --seed 5 --threads 2";
  const auto r = dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --out " + full);
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  CHECK_THAT(r.err, Contains("4/4 done"));  // the progress line
  const auto hash = dlc_test::context().model.hash();
  const dlc::PremotionLibrary a = dlc::PremotionLibrary::load(full, hash);
  REQUIRE(a.size() == 4);
  CHECK(a.header().complete);
  CHECK(a.find("front_jump/x0.800_z0.350"));

  // An interrupted build: stop after one entry (as Ctrl-C does), then resume.
  auto c =
      dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --max-entries 1 --out " + cut);
  CHECK(c.exit_code == 130);
  CHECK_THAT(c.err, Contains("--resume"));
  const dlc::PremotionLibrary partial = dlc::PremotionLibrary::load(cut, hash);
  CHECK(partial.size() == 1);
  CHECK_FALSE(partial.header().complete);
  c = dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --resume --out " + cut);
  CHECK(c.exit_code == 0);
  CHECK_THAT(c.err, Contains("1 already done, 3 to solve"));
  check_same_entries(a, dlc::PremotionLibrary::load(cut, hash));

  // One shard, then resumed to the whole grid.
  REQUIRE(dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --shard 1/2 --out " + part)
              .exit_code == 0);
  CHECK(dlc::PremotionLibrary::load(part, hash).size() == 2);
  REQUIRE(dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --resume --out " + part)
              .exit_code == 0);
  check_same_entries(a, dlc::PremotionLibrary::load(part, hash));

  // Two shards merged.
  REQUIRE(dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --shard 1/2 --out " + s1)
              .exit_code == 0);
  REQUIRE(dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --shard 2/2 --out " + s2)
              .exit_code == 0);
  const auto m = dlc_test::run_tool(dir, "dlc_library", "merge " + merged + " " + s1 + " " + s2);
  INFO(m.out << m.err);
  REQUIRE(m.exit_code == 0);
  const dlc::PremotionLibrary joined = dlc::PremotionLibrary::load(merged, hash);
  check_same_entries(a, joined);
  CHECK(joined.header().complete);
  // Merging a library with itself keeps one entry per id. OUT holds a library now: it is
  // replaced only with --force.
  const auto again =
      dlc_test::run_tool(dir, "dlc_library", "merge " + merged + " " + full + " " + s1);
  CHECK(again.exit_code == 2);
  CHECK_THAT(again.err, Contains("already holds a library"));
  REQUIRE(
      dlc_test::run_tool(dir, "dlc_library", "merge " + merged + " " + full + " " + s1 + " --force")
          .exit_code == 0);
  CHECK(dlc::PremotionLibrary::load(merged, hash).size() == 4);

  // check re-verifies every entry; info summarises.
  const auto k = dlc_test::run_tool(dir, "dlc_library", "check " + full);
  CHECK(k.exit_code == 0);
  CHECK_THAT(k.out, Contains("4 ok, 0 failed"));
  const auto i = dlc_test::run_tool(dir, "dlc_library", "info " + full + " --json");
  REQUIRE(i.exit_code == 0);
  const auto j = nlohmann::json::parse(i.out);
  CHECK(j["entries"] == 4);
  CHECK(j["per_motion"]["front_jump"] == 4);
  CHECK(j["size_bytes"].get<std::size_t>() > 1000);

  // Another seed, or a library of another robot model, is refused.
  CHECK(dlc_test::run_tool(dir, "dlc_library", "build " + grid + " --seed 6 --resume --out " + full)
            .exit_code == 2);
  dlc::PremotionLibrary foreign = dlc::PremotionLibrary::load(s2, hash);
  foreign.header().robot_model_hash = "0123456789abcdef";
  foreign.save(s2);
  const auto bad =
      dlc_test::run_tool(dir, "dlc_library", "merge " + merged + " " + s1 + " " + s2 + " --force");
  CHECK(bad.exit_code == 1);
  CHECK_THAT(bad.err, Contains("0123456789abcdef"));
}

TEST_CASE("dlc_library check fails on an entry the current model does not reproduce",
          "[library][cli]") {
  dlc_test::TempDir dir("library_check");
  dlc::PremotionLibrary lib = small_library(dir.file("lib"), 3);
  dlc::LibraryEntry e = lib.entries()[1];
  e.fitness += 0.01;  // saved consistently (checksums recomputed), but not what D_res gives
  lib.put(e);
  lib.save(dir.file("lib"));
  const auto r = dlc_test::run_tool(dir, "dlc_library", "check " + dir.file("lib"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.out, Contains("FAIL  entry '" + e.id + "'"));
  CHECK_THAT(r.out, Contains("2 ok, 1 failed"));
}

TEST_CASE("Simulator results are saved with the entry and the warm start skips a failed one",
          "[library]") {
  dlc_test::TempDir dir("library_sim_fields");
  dlc::PremotionLibrary lib(shipped().header());
  // Two feasible front-jump entries, both near the first one's target.
  std::vector<dlc::LibraryEntry> front;
  for (const dlc::LibraryEntry& e : shipped().entries())
    if (e.motion == "front_jump" && e.feasible) front.push_back(e);
  REQUIRE(front.size() >= 2);
  dlc::LibraryEntry near = front[0], far = front[1];
  const dlc::Target at = near.target;
  const double d_far = dlc::target_distance(far.target, at);
  REQUIRE(d_far > 0);
  REQUIRE(d_far < 0.1);
  near.sim = dlc::LibrarySimCheck{false, 0.42};
  far.sim = dlc::LibrarySimCheck{true, 0.031};
  lib.add(near);
  lib.add(far);
  lib.save(dir.file("lib"));
  const dlc::PremotionLibrary loaded = dlc::PremotionLibrary::load(dir.file("lib"), "");
  REQUIRE(loaded.find(near.id)->sim);
  CHECK_FALSE(loaded.find(near.id)->sim->landed);
  CHECK(loaded.find(near.id)->sim->landing_error == 0.42);
  CHECK(loaded.find(far.id)->sim->landed);
  // The entry that landed serves although the one that did not is nearer...
  CHECK(loaded.nearest("front_jump", at, 0.1)->id == far.id);
  // ... and the failed one only when nothing else is within the threshold.
  CHECK(loaded.nearest("front_jump", at, 0.5 * d_far)->id == near.id);
  // An entry never run in the simulator counts as not known to fail.
  dlc::PremotionLibrary unchecked(shipped().header());
  near.sim.reset();
  unchecked.add(near);
  unchecked.add(far);
  CHECK(unchecked.nearest("front_jump", at, 0.1)->id == near.id);
}

TEST_CASE("dlc_library check with --sim records the landing of every feasible entry and resumes",
          "[library][cli][sim]") {
  dlc_test::TempDir dir("library_sim_check");
  const std::string lib_dir = dir.file("lib");
  const auto built = dlc_test::run_tool(
      dir, "dlc_library", "build --motions front_jump --step 0.3 --seed 3 --out " + lib_dir);
  REQUIRE(built.exit_code == 0);
  const auto r = dlc_test::run_tool(dir, "dlc_library", "check --sim " + lib_dir);
  INFO(r.out << r.err);
  CHECK_THAT(r.out, Contains("sim check: results recorded"));
  const dlc::PremotionLibrary lib = dlc::PremotionLibrary::load(lib_dir, "");
  std::size_t feasible = 0, landed = 0;
  for (const dlc::LibraryEntry& e : lib.entries()) {
    if (!e.feasible) continue;
    ++feasible;
    REQUIRE(e.sim);
    CHECK(std::isfinite(e.sim->landing_error));
    landed += e.sim->landed ? 1 : 0;
  }
  REQUIRE(feasible > 0);
  // Exit 0 only when every feasible entry landed.
  CHECK(r.exit_code == (landed == feasible ? 0 : 1));
  // The entries keep their plan: the ordinary check still reproduces them.
  CHECK(dlc_test::run_tool(dir, "dlc_library", "check " + lib_dir).exit_code == 0);
  // Checked entries are not run again.
  const auto again = dlc_test::run_tool(dir, "dlc_library", "check --sim " + lib_dir);
  CHECK_THAT(again.out, Contains("0 feasible entries to run in the simulator (" +
                                 std::to_string(feasible) + " checked before)"));
  // Re-planning the entries that do not land keeps a library that reproduces.
  const auto replanned =
      dlc_test::run_tool(dir, "dlc_library", "check --sim --redo --replan 2 " + lib_dir);
  CHECK((replanned.exit_code == 0 || replanned.exit_code == 1));
  CHECK(dlc_test::run_tool(dir, "dlc_library", "check " + lib_dir).exit_code == 0);
}

TEST_CASE("Warm start: the nearest entry seeds the search, fewer generations than cold",
          "[library][planner]") {
  const dlc::PremotionLibrary& lib = shipped();
  std::size_t warm_generations = 0, cold_generations = 0;
  for (const auto& [motion, dx, dz] :
       std::vector<std::tuple<std::string, double, double>>{{"front_jump", 0.012, -0.009},
                                                            {"front_jump", -0.03, 0.02},
                                                            {"backflip", 0.02, 0.01},
                                                            {"two_leg_jump", -0.01, 0.02}}) {
    dlc::Target t = dlc_test::context().catalogue.get(motion).default_target;
    t.x += dx;
    t.z += dz;
    const dlc::Plan warm = plan(motion, t, &lib, &dlc_test::pool());
    const dlc::Plan cold = plan(motion, t, nullptr, &dlc_test::pool());
    INFO(motion << " warm " << warm.stats.generations << " cold " << cold.stats.generations);
    // The seeds are the nearest entries, nearest first; the plan names the one that served (the
    // first that passed alone, else the nearest, the neighbourhood's centre).
    const auto seeds = lib.nearest_entries(motion, t, 0.05, dlc::WarmStart{}.seeds);
    REQUIRE_FALSE(seeds.empty());
    CHECK(seeds.front().first == lib.nearest(motion, t, 0.05));
    const auto used = std::find_if(seeds.begin(), seeds.end(), [&](const auto& e) {
      return e.first->id == warm.stats.library_entry;
    });
    REQUIRE(used != seeds.end());
    CHECK(warm.stats.warm_start);
    CHECK(warm.stats.library_distance == used->second);
    if (warm.stats.generations > 0) CHECK(used == seeds.begin());
    CHECK_FALSE(cold.stats.warm_start);
    CHECK(cold.stats.library_entry.empty());
    CHECK(warm.feasible);
    warm_generations += warm.stats.generations;
    cold_generations += cold.stats.generations;
  }
  CHECK(warm_generations < cold_generations);
}

TEST_CASE("Warm start: time-scaled library seeds fit where the seeds as they are do not",
          "[library][planner]") {
  // Two-leg targets 1-2 cm from their entries (dlc_bench --table1 seed 1) whose seeds all fail as
  // they are, so that without the time scaling the search draws a population.
  const dlc::PremotionLibrary& lib = shipped();
  for (const auto& [x, z, seed] : std::vector<std::tuple<double, double, std::uint64_t>>{
           {0.13755138249965398, 0.5022265285968928, 5821897758714209189ULL},
           {0.2, 0.4775147487079523, 11907379632313620401ULL}}) {
    dlc::Target t;
    t.x = x;
    t.z = z;
    t.pitch = -dlc::types::kPi / 2;
    dlc::PlannerParameters params;
    params.seed = seed;
    params.warm_start.library = &lib;
    params.warm_start.time_scale_steps = 0;
    const dlc::Plan plain = dlc::plan_jump(dlc_test::context(), "two_leg_jump", t, params, nullptr);
    params.warm_start.time_scale_steps = 8;
    const dlc::Plan scaled =
        dlc::plan_jump(dlc_test::context(), "two_leg_jump", t, params, nullptr);
    INFO("x " << x << " z " << z << ": plain " << plain.stats.generations << " generations, "
              << plain.stats.evaluations << " evaluations; scaled " << scaled.stats.generations
              << ", " << scaled.stats.evaluations);
    CHECK(plain.stats.generations > 0);
    REQUIRE(scaled.feasible);
    CHECK(scaled.stats.generations == 0);
    CHECK(scaled.stats.evaluations < plain.stats.evaluations);
  }
}

TEST_CASE("Warm start: a mirrored request uses the entry of the same plane target",
          "[library][planner]") {
  const dlc::PremotionLibrary& lib = shipped();
  // The library's side jumps go to the left (y >= 0); a jump to the right is the mirror image.
  dlc::Target right = dlc_test::context().catalogue.get("side_jump").default_target;
  right.y = -0.3;
  right.z = 0.28;
  REQUIRE_FALSE(lib.nearest("side_jump", right, 0.05));  // no entry near the world target
  dlc::Target left = right;
  left.y = 0.3;
  const dlc::LibraryEntry* mirror = lib.nearest("side_jump", left, 0.05);
  REQUIRE(mirror);
  const dlc::Plan warm = plan("side_jump", right, &lib, &dlc_test::pool());
  const dlc::Plan cold = plan("side_jump", right, nullptr, &dlc_test::pool());
  CHECK(warm.setup.mirrored);
  CHECK(warm.stats.warm_start);
  CHECK(warm.stats.library_entry == mirror->id);
  CHECK(warm.feasible);
  CHECK(warm.target.y == Approx(-0.3));  // planned for the request, not for the entry
  INFO("warm " << warm.stats.generations << " cold " << cold.stats.generations);
  CHECK(warm.stats.generations < cold.stats.generations);
}

TEST_CASE("Warm start: beyond the threshold the planner starts cold, the plan file says which",
          "[library][planner]") {
  dlc::PremotionLibrary lib(shipped().header());
  lib.add(*shipped().find("front_jump/x0.600_z0.275"));
  dlc::Target t = dlc_test::context().catalogue.get("front_jump").default_target;
  t.x = 0.68;  // 0.08 from the only entry
  const dlc::Plan far = plan("front_jump", t, &lib, &dlc_test::pool());
  CHECK_FALSE(far.stats.warm_start);
  t.x = 0.62;
  const dlc::Plan near = plan("front_jump", t, &lib, &dlc_test::pool());
  CHECK(near.stats.warm_start);
  const auto j = dlc::plan_to_json(dlc_test::context().model, near, 0.01);
  CHECK(j["stats"]["warm_start"] == true);
  CHECK(j["stats"]["library_entry"] == "front_jump/x0.600_z0.275");
  const auto k = dlc::plan_to_json(dlc_test::context().model, far, 0.01);
  CHECK(k["stats"]["warm_start"] == false);
  CHECK(k["stats"]["library_entry"].is_null());
}

TEST_CASE("Warm start: a fixed seed gives the same plan with 1 or 2 threads",
          "[library][planner]") {
  dlc::Target t = dlc_test::context().catalogue.get("backflip").default_target;
  t.x += 0.021;
  t.z -= 0.013;
  dlc::optim::ThreadPool one(1);
  const dlc::Plan a = plan("backflip", t, &shipped(), &dlc_test::pool(), 11);
  const dlc::Plan b = plan("backflip", t, &shipped(), &one, 11);
  const dlc::Plan c = plan("backflip", t, &shipped(), nullptr, 11);
  REQUIRE(a.stats.warm_start);
  CHECK(a.d_res.to_array() == b.d_res.to_array());
  CHECK(a.d_res.to_array() == c.d_res.to_array());
  CHECK(a.fitness == b.fitness);
  CHECK(a.stats.generations == b.stats.generations);
  CHECK(a.stats.evaluations == c.stats.evaluations);
  CHECK(a.stats.library_entry == c.stats.library_entry);
}

TEST_CASE("dlc_plan: --library warm-starts, --no-library does not, a bad library is an error",
          "[library][cli]") {
  dlc_test::TempDir dir("library_plan");
  auto r = dlc_test::run_tool(dir, "dlc_plan", "--motion front_jump --x 0.61 --z 0.27");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("warm start      front_jump/x0.600_z0.275"));
  r = dlc_test::run_tool(dir, "dlc_plan", "--motion front_jump --x 0.61 --z 0.27 --no-library");
  CHECK(r.exit_code == 0);
  CHECK_THAT(r.out, Contains("warm start      none"));
  small_library(dir.file("lib"));
  std::string text = dlc_test::read_text(dir.file("lib/index.yaml"));
  dlc_test::write_text(dir.file("lib/index.yaml"), text.substr(0, text.size() / 2));
  r = dlc_test::run_tool(dir, "dlc_plan", "--motion front_jump --library " + dir.file("lib"));
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains(dir.file("lib/index.yaml")));
  // A --library that is no directory is a bad option.
  r = dlc_test::run_tool(dir, "dlc_plan", "--motion front_jump --library " + dir.file("none"));
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("--library " + dir.file("none") + " is not a directory"));
}

TEST_CASE("dlc_library build: SIGINT leaves a valid library with the finished entries",
          "[library][cli]") {
  dlc_test::TempDir dir("library_sigint");
  const std::string out = dir.file("lib");
  const std::string tool = std::string(DLC_BIN_DIR) + "/dlc_library";
  const std::string err = dir.file("stderr.txt");
  // back-flip at 0.05 m: 27 entries, several seconds of work.
  const pid_t pid = ::fork();
  REQUIRE(pid >= 0);
  if (pid == 0) {
    // Only async-signal-safe calls between fork and exec (the test process has threads).
    const int e = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int n = ::open("/dev/null", O_WRONLY);
    if (e < 0 || n < 0) std::_Exit(126);
    ::dup2(e, 2);
    ::dup2(n, 1);
    ::execl(tool.c_str(), tool.c_str(), "build", "--motions", "backflip", "--step", "0.05",
            "--threads", "2", "--out", out.c_str(), static_cast<char*>(nullptr));
    std::_Exit(127);
  }
  // Wait for the first checkpoint that holds an entry, then interrupt.
  const auto hash = dlc_test::context().model.hash();
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t seen = 0;
  while (seen == 0 && std::chrono::steady_clock::now() - t0 < std::chrono::seconds(60)) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    try {
      seen = dlc::PremotionLibrary::load(out, hash).size();
    } catch (const dlc::LibraryError&) {
      // not written yet
    }
  }
  ::kill(pid, SIGINT);
  int status = 0;
  REQUIRE(::waitpid(pid, &status, 0) == pid);
  INFO(dlc_test::read_text(err));
  REQUIRE(WIFEXITED(status));
  const dlc::PremotionLibrary partial = dlc::PremotionLibrary::load(out, hash);
  if (partial.size() < 27) {  // (on a very fast machine the build may have finished)
    CHECK(WEXITSTATUS(status) == 130);
    CHECK_THAT(dlc_test::read_text(err), Contains("interrupted"));
    CHECK_FALSE(partial.header().complete);
  }
  CHECK(partial.size() >= seen);
  const auto r = dlc_test::run_tool(
      dir, "dlc_library", "build --motions backflip --step 0.05 --threads 2 --resume --out " + out);
  CHECK(r.exit_code == 0);
  const dlc::PremotionLibrary done = dlc::PremotionLibrary::load(out, hash);
  CHECK(done.size() == 27);
  CHECK(done.header().complete);
  for (const dlc::LibraryEntry& e : partial.entries()) {
    INFO(e.id);
    REQUIRE(done.find(e.id));
    CHECK(done.find(e.id)->d_res == e.d_res);  // kept, not redone
    CHECK(done.find(e.id)->stats.solve_ms == e.stats.solve_ms);
  }
}

TEST_CASE("Library merge keeps the feasible entry, then the lower fitness, and refuses a mismatch",
          "[library]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  dlc::LibraryHeader h;
  h.robot_model = ctx.model.name;
  h.robot_model_hash = ctx.model.hash();
  h.step = 0.05;
  h.motions = {"vertical_jump"};
  auto entry = [&](const std::string& id, bool feasible, double fitness, double d0) {
    dlc::LibraryEntry e;
    e.id = id;
    e.motion = "vertical_jump";
    e.feasible = feasible;
    e.fitness = fitness;
    e.d_res.fill(0.1);
    e.d_res[0] = d0;
    return e;
  };
  dlc::PremotionLibrary a(h), b(h);
  a.add(entry("vertical_jump/apex0.400", false, 12.0, 0.1));
  b.add(entry("vertical_jump/apex0.400", true, 0.4, 0.2));  // feasible beats infeasible
  a.add(entry("vertical_jump/apex0.450", true, 0.3, 0.1));  // lower fitness stays
  b.add(entry("vertical_jump/apex0.450", true, 0.5, 0.2));
  a.add(entry("vertical_jump/apex0.500", true, 0.3, 0.1));  // the same solution twice
  b.add(entry("vertical_jump/apex0.500", true, 0.3, 0.1));
  b.add(entry("vertical_jump/apex0.550", true, 0.2, 0.1));  // only in one input
  dlc::LibraryMergeReport report;
  const dlc::PremotionLibrary merged = dlc::merge_libraries(ctx, {a, b}, {"a", "b"}, &report);
  CHECK(merged.size() == 4);
  CHECK(report.duplicates == 3);
  CHECK(report.conflicts == 2);
  CHECK(merged.find("vertical_jump/apex0.400")->feasible);
  CHECK(merged.find("vertical_jump/apex0.450")->fitness == 0.3);
  CHECK(merged.find("vertical_jump/apex0.550") != nullptr);
  dlc::LibraryHeader other = h;
  other.step = 0.025;
  REQUIRE_THROWS_WITH(
      dlc::merge_libraries(ctx, {a, dlc::PremotionLibrary(other)}, {"a", "fine"}, nullptr),
      Catch::Contains("fine") && Catch::Contains("grid step"));
}
