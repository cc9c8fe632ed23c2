#pragma once
// A dlc.plan/1 document (as written by dlc::plan_to_json) -> the PlanResponse fields that carry it.
#include <nlohmann/json.hpp>

#include "dlc.pb.h"

namespace dlc::server {

// Fills motion, target, summary, terrain, phases, robot and trajectory of out. Throws
// nlohmann::json::exception when the document lacks a key.
void plan_json_to_response(const nlohmann::ordered_json& plan, dlc::v1::PlanResponse* out);

}  // namespace dlc::server
