#pragma once
// The paper's Table I: average solve time with and without the pre-motion library, on targets
// perturbed by up to ±0.05 m around library entries, with the paper's numbers beside ours.
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "report.hpp"
#include "run_record.hpp"
#include "stats.hpp"

namespace dlc::bench {

// One column of the paper's Table I (i7-9750H laptop, seconds, averages).
struct PaperTable1Column {
  std::string motion;  // our motion
  std::string label;   // the paper's column
  double with_library_s, without_library_s, offline_de_s;
};

inline const std::vector<PaperTable1Column>& paper_table1() {
  static const std::vector<PaperTable1Column> columns{
      {"front_jump", "Four-contact", 0.14, 2.19, 65},
      {"backflip", "Back-flip", 0.79, 5.7, 167},
      {"two_leg_jump", "Two-contact", 0.657, 9.11, 266}};
  return columns;
}

// One perturbed target planned warm (with the library) and cold (without), same planner seed.
struct Table1Run {
  std::string entry;  // library entry the target was perturbed from
  Target target;
  std::uint64_t seed = 0;
  RunRecord warm, cold;
  bool warm_started = false;  // the planner found an entry within its threshold
  std::string used_entry;     // the entry it used (the nearest, not always the origin)
};

struct Table1Motion {
  PaperTable1Column paper;
  std::vector<Table1Run> runs;
  Summary warm, cold;
};

struct Table1Results {
  std::string date, cpu_model, library;
  unsigned cores = 1;
  std::size_t threads = 1, targets = 0, library_entries = 0;
  std::uint64_t seed = 1;
  double perturbation = 0.05, threshold = 0.05, radius = 0.1, library_load_ms = 0;
  std::size_t time_scale_steps = 0;
  std::optional<double> load_before, load_after;
  std::vector<Table1Motion> motions;
};

inline double ratio(double a, double b) {
  return b > 0 ? a / b : std::nan("");
}

inline std::string table1_markdown(const Table1Results& r) {
  std::string s = format(
      "### Table I: solve time with and without the pre-motion library (%zu targets per motion, "
      "planner threads: %zu)\n\n",
      r.targets, r.threads);
  s += "| motion (paper column) | with library mean ms | median ms | success | median gens | "
       "without mean ms | median ms | success | median gens | speed-up mean | speed-up median | "
       "paper with s | paper without s | paper speed-up |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const Table1Motion& m : r.motions) {
    const Summary& w = m.warm;
    const Summary& c = m.cold;
    s += format(
        "| %s (%s) | %.1f | %.1f | %s | %.0f | %.1f | %.1f | %s | %.0f | %.1f× | %.1f× | %.3g | "
        "%.3g | %.1f× |\n",
        m.paper.motion.c_str(), m.paper.label.c_str(), w.mean_ms, w.median_ms,
        format_percent(w.success_rate).c_str(), w.median_generations, c.mean_ms, c.median_ms,
        format_percent(c.success_rate).c_str(), c.median_generations, ratio(c.mean_ms, w.mean_ms),
        ratio(c.median_ms, w.median_ms), m.paper.with_library_s, m.paper.without_library_s,
        m.paper.without_library_s / m.paper.with_library_s);
  }
  // format() has a 512-byte buffer: the note is assembled in pieces.
  s += format(
      "\nTargets: a feasible library entry drawn at random, each varying length field "
      "moved by a uniform offset in ±%.2f m (clipped to the motion's range). ",
      r.perturbation);
  s += format(
      "With library: the nearest entry within %.2f seeds the search (D_res* alone first, then "
      "%zu time scalings of them, then D_res* plus LHS of radius %.2f); without: LHS over the "
      "whole space. ",
      r.threshold, r.time_scale_steps, r.radius);
  s += format("Same planner seed for both. Library %s: %zu entries, loaded in %.1f ms. ",
              r.library.c_str(), r.library_entries, r.library_load_ms);
  s += "The paper's times are means on an i7-9750H laptop; ours on this machine. A failed run "
       "counts with its measured time (it stops at max_generations).\n";
  return s;
}

inline std::string table1_document(const Table1Results& r) {
  std::string s = "# dlc_bench --table1\n\n";
  s += format("- date: %s\n", r.date.c_str());
  s += format("- machine: %u cores%s, planner threads: %zu\n", r.cores,
              r.cpu_model.empty() ? "" : (" (" + r.cpu_model + ")").c_str(), r.threads);
  if (r.load_before && r.load_after)
    s += format("- load average (1 min): %.2f before, %.2f after\n", *r.load_before, *r.load_after);
  s += format("- seed: %llu\n\n", static_cast<unsigned long long>(r.seed));
  return s + table1_markdown(r);
}

inline nlohmann::ordered_json table1_json(const Table1Results& r) {
  nlohmann::ordered_json j;
  j["schema"] = "dlc.bench.table1/1";
  j["date"] = r.date;
  j["cores"] = r.cores;
  j["cpu_model"] = r.cpu_model;
  j["load_before"] = r.load_before ? number_or_null(*r.load_before) : nullptr;
  j["load_after"] = r.load_after ? number_or_null(*r.load_after) : nullptr;
  j["threads"] = r.threads;
  j["seed"] = std::to_string(r.seed);
  j["targets_per_motion"] = r.targets;
  j["perturbation_m"] = r.perturbation;
  j["threshold"] = r.threshold;
  j["radius"] = r.radius;
  j["time_scale_steps"] = r.time_scale_steps;
  j["library"] = r.library;
  j["library_entries"] = r.library_entries;
  j["library_load_ms"] = r.library_load_ms;
  auto& motions = j["motions"];
  motions = nlohmann::ordered_json::object();
  for (const Table1Motion& m : r.motions) {
    auto& jm = motions[m.paper.motion];
    jm["paper"] = {{"column", m.paper.label},
                   {"with_library_s", m.paper.with_library_s},
                   {"without_library_s", m.paper.without_library_s},
                   {"offline_de_s", m.paper.offline_de_s}};
    jm["with_library"] = summary_to_json(m.warm);
    jm["without_library"] = summary_to_json(m.cold);
    jm["speedup_mean"] = number_or_null(ratio(m.cold.mean_ms, m.warm.mean_ms));
    jm["speedup_median"] = number_or_null(ratio(m.cold.median_ms, m.warm.median_ms));
    auto& runs = jm["runs"];
    runs = nlohmann::ordered_json::array();
    for (const Table1Run& t : m.runs)
      runs.push_back({{"entry", t.entry},
                      {"used_entry", t.used_entry},
                      {"target", target_to_json(t.target)},
                      {"seed", std::to_string(t.seed)},
                      {"warm", to_json(t.warm)},
                      {"cold", to_json(t.cold)}});
  }
  return j;
}

}  // namespace dlc::bench
