#pragma once
// What the benchmark measures: the planner configurations it compares and the collected runs.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "dlc/jump_profile.hpp"
#include "dlc/motion.hpp"
#include "run_record.hpp"
#include "stats.hpp"

namespace dlc::bench {

// The ablation chain of the paper's Fig. 5b: each configuration adds one piece of DLC.
struct BenchConfig {
  std::string name;   // checkpoint / JSON key
  std::string label;  // for the tables
  bool latin_hypercube = true;
  bool use_cspace = true;
  bool single_thread = false;  // else the benchmark's --threads
};

inline const BenchConfig kPlainDe{"plain_de", "(a) plain DE: random init, box bounds", false, false,
                                  false};
inline const BenchConfig kLhsBox{"lhs_box", "(b) + LHS", true, false, false};
inline const BenchConfig kDlcCold{"dlc_cold", "(c) + C-space = DLC cold", true, true, false};
inline const BenchConfig kDlcColdSingleThread{"dlc_cold_1t", "DLC cold, 1 thread", true, true,
                                              true};

struct ConfigResult {
  BenchConfig config;
  std::size_t threads = 1;
  std::vector<RunRecord> runs;  // by target index
  Summary summary;
};

struct MotionResult {
  std::string motion;
  std::vector<JumpRequest> targets;  // target and terrain per random draw
  std::vector<ConfigResult> configs;

  const ConfigResult* find(const std::string& config_name) const {
    for (const ConfigResult& c : configs)
      if (c.config.name == config_name) return &c;
    return nullptr;
  }
  // median(numerator) / median(denominator); empty when either configuration was not run.
  std::optional<double> median_ratio(const std::string& numerator,
                                     const std::string& denominator) const {
    const ConfigResult* n = find(numerator);
    const ConfigResult* d = find(denominator);
    if (!n || !d) return std::nullopt;
    return n->summary.median_ms / d->summary.median_ms;
  }
};

struct BenchSettings {
  std::string date;  // UTC
  unsigned cores = 1;
  std::string cpu_model;  // empty when unknown
  // 1-minute load average before and after the runs: other work on the machine skews times.
  std::optional<double> load_before, load_after;
  std::size_t threads = 1;
  std::uint64_t seed = 1;
  std::size_t targets = 0;
  bool quick = false;
  bool ablation = true;
  std::size_t population = 0;
  std::size_t max_generations = 0;
};

struct BenchResults {
  BenchSettings settings;
  std::vector<MotionResult> motions;
};

}  // namespace dlc::bench
