#pragma once
// Summary statistics of one (motion, configuration) sample of runs.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "run_record.hpp"

namespace dlc::bench {

// p-quantile (p in [0, 1]) by linear interpolation between order statistics (numpy's default);
// NaN for an empty sample.
inline double quantile(std::vector<double> values, double p) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  std::sort(values.begin(), values.end());
  const double rank = p * static_cast<double>(values.size() - 1);
  const std::size_t lo = static_cast<std::size_t>(std::floor(rank));
  const std::size_t hi = std::min(lo + 1, values.size() - 1);
  return values[lo] + (rank - static_cast<double>(lo)) * (values[hi] - values[lo]);
}

inline double median(std::vector<double> values) {
  return quantile(std::move(values), 0.5);
}

inline double mean(const std::vector<double>& values) {
  if (values.empty()) return std::numeric_limits<double>::quiet_NaN();
  return std::accumulate(values.begin(), values.end(), 0.0) / static_cast<double>(values.size());
}

struct Summary {
  std::size_t runs = 0;
  double median_ms = 0, p95_ms = 0, mean_ms = 0;
  double success_rate = 0;  // share of feasible plans
  double median_generations = 0, median_evaluations = 0;
};

inline Summary summarize(const std::vector<RunRecord>& runs) {
  std::vector<double> ms, generations, evaluations;
  std::size_t feasible = 0;
  for (const RunRecord& r : runs) {
    ms.push_back(r.solve_ms);
    generations.push_back(static_cast<double>(r.generations));
    evaluations.push_back(static_cast<double>(r.evaluations));
    feasible += r.feasible ? 1 : 0;
  }
  Summary s;
  s.runs = runs.size();
  s.median_ms = median(ms);
  s.p95_ms = quantile(ms, 0.95);
  s.mean_ms = mean(ms);
  s.success_rate = runs.empty() ? std::numeric_limits<double>::quiet_NaN()
                                : static_cast<double>(feasible) / static_cast<double>(runs.size());
  s.median_generations = median(generations);
  s.median_evaluations = median(evaluations);
  return s;
}

}  // namespace dlc::bench
