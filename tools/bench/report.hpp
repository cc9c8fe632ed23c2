#pragma once
// Renders benchmark results as markdown tables (stdout, bench.md) and as bench.json.
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "results.hpp"

namespace dlc::bench {

inline std::string format(const char* fmt, ...) {
  char buf[512];
  va_list args;
  va_start(args, fmt);
  std::vsnprintf(buf, sizeof buf, fmt, args);
  va_end(args);
  return buf;
}

inline std::string format_ratio(const std::optional<double>& r) {
  return r ? format("%.2f×", *r) : std::string("–");
}

inline std::string format_percent(double share) {
  return format("%.0f%%", 100.0 * share);
}

inline std::string dlc_cold_table(const BenchResults& results) {
  std::string s = format("### DLC cold start (default PlannerParameters, planner threads: %zu)\n\n",
                         results.settings.threads);
  s += "| motion | runs | median ms | p95 ms | mean ms | success | median gens | median evals |\n";
  s += "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  for (const MotionResult& m : results.motions) {
    const ConfigResult* c = m.find(kDlcCold.name);
    if (!c) continue;
    const Summary& x = c->summary;
    s += format("| %s | %zu | %.1f | %.1f | %.1f | %s | %.0f | %.0f |\n", m.motion.c_str(), x.runs,
                x.median_ms, x.p95_ms, x.mean_ms, format_percent(x.success_rate).c_str(),
                x.median_generations, x.median_evaluations);
  }
  return s;
}

inline std::string ablation_table(const BenchResults& results) {
  std::string s = "### Ablation (same targets and planner seeds)\n\n";
  s += "| motion | configuration | median ms | success | median gens | median / DLC cold |\n";
  s += "|---|---|---:|---:|---:|---:|\n";
  for (const MotionResult& m : results.motions) {
    for (const BenchConfig* config : {&kPlainDe, &kLhsBox, &kDlcCold}) {
      const ConfigResult* c = m.find(config->name);
      if (!c) continue;
      s += format("| %s | %s | %.1f | %s | %.0f | %s |\n", m.motion.c_str(), config->label.c_str(),
                  c->summary.median_ms, format_percent(c->summary.success_rate).c_str(),
                  c->summary.median_generations,
                  format_ratio(m.median_ratio(config->name, kDlcCold.name)).c_str());
    }
  }
  s += format(
      "\nA failed run stops at max_generations (%zu); its time is counted as measured, so a "
      "configuration that fails more often is also slower.\n",
      results.settings.max_generations);
  return s;
}

inline std::string threads_table(const BenchResults& results) {
  std::string s = "### Threads (DLC cold)\n\n";
  s += format("| motion | 1 thread median ms | %zu threads median ms | speed-up |\n",
              results.settings.threads);
  s += "|---|---:|---:|---:|\n";
  for (const MotionResult& m : results.motions) {
    const ConfigResult* one = m.find(kDlcColdSingleThread.name);
    const ConfigResult* all = m.find(kDlcCold.name);
    if (!one || !all) continue;
    s += format("| %s | %.1f | %.1f | %s |\n", m.motion.c_str(), one->summary.median_ms,
                all->summary.median_ms,
                format_ratio(m.median_ratio(kDlcColdSingleThread.name, kDlcCold.name)).c_str());
  }
  s += "\nDE draws its random numbers serially, so both thread counts run the same generations; "
       "the speed-up is parallel efficiency alone.\n";
  return s;
}

inline bool has_config(const BenchResults& results, const std::string& name) {
  for (const MotionResult& m : results.motions)
    if (m.find(name)) return true;
  return false;
}

// The tables printed on stdout; bench.md adds a header.
inline std::string markdown_tables(const BenchResults& results) {
  std::string s = dlc_cold_table(results);
  if (has_config(results, kPlainDe.name) || has_config(results, kLhsBox.name))
    s += "\n" + ablation_table(results);
  if (has_config(results, kDlcColdSingleThread.name)) s += "\n" + threads_table(results);
  return s;
}

inline std::string markdown_document(const BenchResults& results) {
  const BenchSettings& b = results.settings;
  std::string s = "# dlc_bench\n\n";
  s += format("- date: %s\n", b.date.c_str());
  s += format("- machine: %u cores%s, planner threads: %zu\n", b.cores,
              b.cpu_model.empty() ? "" : (" (" + b.cpu_model + ")").c_str(), b.threads);
  if (b.load_before && b.load_after)
    s += format("- load average (1 min): %.2f before, %.2f after\n", *b.load_before, *b.load_after);
  s += format("- seed: %llu, targets per motion: %zu%s\n", static_cast<unsigned long long>(b.seed),
              b.targets, b.quick ? " (--quick)" : "");
  s += format("- planner: population %zu, max_generations %zu (default PlannerParameters)\n",
              b.population, b.max_generations);
  s += "- targets drawn uniformly from each motion's documented range (motions.yaml)\n\n";
  return s + markdown_tables(results);
}

inline nlohmann::ordered_json target_to_json(const Target& t) {
  nlohmann::ordered_json j;
  j["x"] = t.x;
  j["z"] = t.z;
  j["pitch"] = t.pitch;
  if (t.apex) j["apex"] = *t.apex;
  return j;
}

// A JSON number, or null where a statistic is undefined (JSON has no NaN).
inline nlohmann::ordered_json number_or_null(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

inline nlohmann::ordered_json summary_to_json(const Summary& x) {
  nlohmann::ordered_json j;
  j["runs"] = x.runs;
  j["median_ms"] = number_or_null(x.median_ms);
  j["p95_ms"] = number_or_null(x.p95_ms);
  j["mean_ms"] = number_or_null(x.mean_ms);
  j["success_rate"] = number_or_null(x.success_rate);
  j["median_generations"] = number_or_null(x.median_generations);
  j["median_evaluations"] = number_or_null(x.median_evaluations);
  return j;
}

// Per-run arrays, index = target index, so a plot needs no joins.
inline nlohmann::ordered_json config_to_json(const ConfigResult& c) {
  nlohmann::ordered_json j;
  j["label"] = c.config.label;
  j["latin_hypercube"] = c.config.latin_hypercube;
  j["use_cspace"] = c.config.use_cspace;
  j["threads"] = c.threads;
  auto& runs = j["runs"];
  for (const char* field :
       {"solve_ms", "feasible", "generations", "evaluations", "seed", "stop_reason"})
    runs[field] = nlohmann::ordered_json::array();
  for (const RunRecord& r : c.runs) {
    runs["solve_ms"].push_back(r.solve_ms);
    runs["feasible"].push_back(r.feasible);
    runs["generations"].push_back(r.generations);
    runs["evaluations"].push_back(r.evaluations);
    runs["seed"].push_back(std::to_string(r.seed));
    runs["stop_reason"].push_back(r.stop_reason);
  }
  j["summary"] = summary_to_json(c.summary);
  return j;
}

inline nlohmann::ordered_json ratios_to_json(const MotionResult& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  auto put = [&](const char* key, const std::string& numerator) {
    if (const auto r = m.median_ratio(numerator, kDlcCold.name)) j[key] = number_or_null(*r);
  };
  put("median_plain_de_over_dlc_cold", kPlainDe.name);
  put("median_lhs_box_over_dlc_cold", kLhsBox.name);
  put("median_1_thread_over_all_threads", kDlcColdSingleThread.name);
  return j;
}

inline nlohmann::ordered_json results_to_json(const BenchResults& results) {
  const BenchSettings& b = results.settings;
  nlohmann::ordered_json j;
  j["schema"] = "dlc.bench/1";
  j["date"] = b.date;
  j["cores"] = b.cores;
  j["cpu_model"] = b.cpu_model;
  j["load_before"] = b.load_before ? number_or_null(*b.load_before) : nullptr;
  j["load_after"] = b.load_after ? number_or_null(*b.load_after) : nullptr;
  j["threads"] = b.threads;
  j["seed"] = std::to_string(b.seed);
  j["targets_per_motion"] = b.targets;
  j["quick"] = b.quick;
  j["ablation"] = b.ablation;
  j["population"] = b.population;
  j["max_generations"] = b.max_generations;
  j["failed_runs"] = "counted with their measured time (they stop at max_generations)";
  auto& motions = j["motions"];
  motions = nlohmann::ordered_json::object();
  for (const MotionResult& m : results.motions) {
    auto& jm = motions[m.motion];
    jm["targets"] = nlohmann::ordered_json::array();
    for (const JumpRequest& r : m.targets) {
      nlohmann::ordered_json t = target_to_json(r.target);
      if (!r.terrain.flat()) t["ground_land"] = r.terrain.ground_land;
      jm["targets"].push_back(t);
    }
    for (const ConfigResult& c : m.configs) jm["configs"][c.config.name] = config_to_json(c);
    jm["ratios"] = ratios_to_json(m);
  }
  return j;
}

}  // namespace dlc::bench
