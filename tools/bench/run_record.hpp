#pragma once
// One finished benchmark run: what was planned (the key) and the numbers it produced. The same
// record is a checkpoint line and an entry of bench.json, so both formats agree by construction.
#include <cmath>
#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>

namespace dlc::bench {

struct RunKey {
  std::string motion;
  std::string config;
  std::size_t target = 0;  // index into the motion's drawn targets
  std::size_t threads = 1;

  bool operator<(const RunKey& o) const {
    return std::tie(motion, config, target, threads) <
           std::tie(o.motion, o.config, o.target, o.threads);
  }
};

struct RunRecord {
  RunKey key;
  std::uint64_t seed = 0;  // planner seed
  double solve_ms = 0;
  bool feasible = false;
  std::size_t generations = 0;
  std::size_t evaluations = 0;
  double fitness = 0;
  int violated_group = 0;
  std::string stop_reason;
};

inline nlohmann::ordered_json to_json(const RunRecord& r) {
  nlohmann::ordered_json j;
  j["motion"] = r.key.motion;
  j["config"] = r.key.config;
  j["target"] = r.key.target;
  j["threads"] = r.key.threads;
  // As a string: JSON readers that use doubles would round a 64-bit seed.
  j["seed"] = std::to_string(r.seed);
  j["solve_ms"] = r.solve_ms;
  j["feasible"] = r.feasible;
  j["generations"] = r.generations;
  j["evaluations"] = r.evaluations;
  // JSON has no infinity; null stands for a fitness that was not finite.
  j["fitness"] = std::isfinite(r.fitness) ? nlohmann::ordered_json(r.fitness) : nullptr;
  j["violated_group"] = r.violated_group;
  j["stop_reason"] = r.stop_reason;
  return j;
}

// Throws nlohmann::json::exception when a field is missing or has the wrong type.
inline RunRecord run_record_from_json(const nlohmann::json& j) {
  RunRecord r;
  r.key.motion = j.at("motion").get<std::string>();
  r.key.config = j.at("config").get<std::string>();
  r.key.target = j.at("target").get<std::size_t>();
  r.key.threads = j.at("threads").get<std::size_t>();
  r.seed = std::stoull(j.at("seed").get<std::string>());
  r.solve_ms = j.at("solve_ms").get<double>();
  r.feasible = j.at("feasible").get<bool>();
  r.generations = j.at("generations").get<std::size_t>();
  r.evaluations = j.at("evaluations").get<std::size_t>();
  const auto& fitness = j.at("fitness");
  r.fitness = fitness.is_null() ? std::numeric_limits<double>::infinity() : fitness.get<double>();
  r.violated_group = j.at("violated_group").get<int>();
  r.stop_reason = j.at("stop_reason").get<std::string>();
  return r;
}

}  // namespace dlc::bench
