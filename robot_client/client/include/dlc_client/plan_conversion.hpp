#pragma once
// A received PlanResponse -> the robot's JointTrajectory (verified) and the dlc.plan/2 document.
#include <nlohmann/json.hpp>
#include <string>

#include "dlc.pb.h"
#include "dlc_robot/robot_description.hpp"
#include "dlc_robot/trajectory.hpp"
#include "dlc_types/target_request.hpp"

namespace dlc::client {

// Empty when the response carries a playable plan: schema version 1, a status with a plan
// (OK, INFEASIBLE_BEST_EFFORT, DEADLINE_EXCEEDED), arrays of the right length, every number
// finite, and JointTrajectory::validate() passes (time grid, torque, speed and joint limits).
// out receives the trajectory when it is not null. A compact trajectory (not yet expanded by
// PlanClient) is decoded first; one that does not decode is refused with the reason.
// Empty when the robot block is usable (limits of the right length, legs and stand pose, when
// present, consistent); out (when not null) receives it.
std::string read_robot(const dlc::v1::RobotLimits& robot, dlc::robot::RobotDescription* out);
std::string verify_response(const dlc::v1::PlanResponse& response,
                            dlc::robot::JointTrajectory* out);
// The dlc.plan/2 document of a verified response (docs/plan-format.md), as dlc_plan writes it
// (numbers through the wire's float32 samples).
nlohmann::ordered_json response_to_plan_json(const dlc::v1::PlanResponse& response);
const char* status_name(dlc::v1::Status status);
// The request's target on the wire: the fields it has, no others.
void target_to_proto(const types::TargetRequest& target, dlc::v1::Target* out);

}  // namespace dlc::client
