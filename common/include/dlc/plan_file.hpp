#pragma once
// The plan file, dlc.plan/2 (JSON): the summary of a plan and its trajectory sampled at the
// robot's control period. Documented in docs/plan-format.md; every tool exchanges it.
// plan_samples and plan_phases are what the file's samples and phases hold, in world coordinates,
// for writers of other encodings (the server's protobuf response), so every encoding carries the
// same numbers.
#include <Eigen/Core>
#include <array>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dlc/planner.hpp"

namespace dlc {

constexpr const char* kPlanSchema = "dlc.plan/2";

// One control period of a plan, world frame (docs/plan-format.md, "Each sample").
struct PlanSample {
  double t = 0;
  // The trunk frame: origin, roll-pitch-yaw (the plane's angle unwrapped), quaternion (w, x, y,
  // z), velocity and angular velocity.
  Eigen::Vector3d base_pos = Eigen::Vector3d::Zero(), base_rpy = Eigen::Vector3d::Zero();
  Eigen::Vector4d base_quat = Eigen::Vector4d(1, 0, 0, 0);
  Eigen::Vector3d base_vel = Eigen::Vector3d::Zero(), base_omega = Eigen::Vector3d::Zero();
  // The whole robot: CoM, its velocity, angular momentum about it.
  Eigen::Vector3d com_pos = Eigen::Vector3d::Zero(), com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d h_ang = Eigen::Vector3d::Zero();
  std::array<bool, kLegs> contact{};
  std::array<Eigen::Vector3d, kLegs> foot_pos{};
  std::array<Eigen::Vector3d, kLegs> grf{};  // zero for legs in the air
  // Per leg FR, FL, HR, HL: abad, hip, knee. tau is zero for legs in the air.
  std::array<double, 3 * kLegs> q{}, qd{}, tau{};
};

// A contact phase: four_contact, then rear_contact / front_contact / four_contact_push, then
// flight.
struct PlanPhase {
  const char* name = "";
  double start = 0, end = 0;
  std::array<bool, kLegs> contact{};
};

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

// The plan file: summary, phases, robot and plan_samples(model, plan, dt).
nlohmann::ordered_json plan_to_json(const RobotModel& model, const Plan& plan, double dt);
// Writes atomically: a temp file beside path, then rename. Throws on I/O errors.
void write_json_file(const std::string& path, const nlohmann::ordered_json& doc);

}  // namespace dlc
