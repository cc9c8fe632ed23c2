#pragma once
// The plan file, dlc.plan/1 (JSON): the summary of a plan and its trajectory sampled at the
// robot's control period. Documented in docs/plan-format.md; every tool exchanges it.
#include <nlohmann/json.hpp>
#include <string>

#include "dlc/planner.hpp"

namespace dlc {

constexpr const char* kPlanSchema = "dlc.plan/1";

// Samples the plan every dt from 0 to touchdown (the last sample is exactly at touchdown).
nlohmann::ordered_json plan_to_json(const RobotModel& model, const Plan& plan, double dt);
// Writes atomically: a temp file beside path, then rename. Throws on I/O errors.
void write_json_file(const std::string& path, const nlohmann::ordered_json& doc);

}  // namespace dlc
