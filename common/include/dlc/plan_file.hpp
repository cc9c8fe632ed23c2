#pragma once
// The planner's plan file (dlc.plan/2 JSON, docs/plan-format.md): a plan as a
// types::PlanDocument, written by the one plan file writer, types::plan_file_json. Every tool
// exchanges it. plan_samples and plan_phases are what the file's samples and phases hold, in world
// coordinates, for writers of other encodings (the server's protobuf response), so every encoding
// carries the same numbers.
#include <Eigen/Core>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dlc/planner.hpp"
#include "dlc_types/plan_file.hpp"

namespace dlc {

// One control period of a plan, world frame, and a contact phase (dlc_types/plan_file.hpp).
using types::PlanPhase;
using types::PlanSample;

// Samples the plan every dt from 0 to touchdown (the last sample is exactly at touchdown, so it
// may be closer than dt to the previous one). Empty when the plan has no trajectory (the
// transformation failed).
std::vector<PlanSample> plan_samples(const RobotModel& model, const Plan& plan, double dt);
// The three contact phases; empty when the plan has no trajectory.
std::vector<PlanPhase> plan_phases(const Plan& plan);
// Roll, pitch, yaw of the trunk with orientation R whose unwrapped angle about the plane axis is
// theta: the plane's angle is unwrapped (a back-flip ends at pitch −2π, not 0), the others are
// R's small turns off the plane axis (Z-Y-X angles).
Eigen::Vector3d body_rpy(const JumpPlane& plane, const Eigen::Matrix3d& R, double theta);

// The plan file's content: summary, terrain, phases, robot and plan_samples(model, plan, dt).
types::PlanDocument plan_document(const RobotModel& model, const Plan& plan, double dt);
// The plan file: types::plan_file_json(plan_document(model, plan, dt)).
nlohmann::ordered_json plan_to_json(const RobotModel& model, const Plan& plan, double dt);
// Writes atomically: a temp file beside path, then rename. Throws on I/O errors.
void write_json_file(const std::string& path, const nlohmann::ordered_json& doc);

}  // namespace dlc
