#pragma once
// The one reader of plan files (dlc.plan/1 and dlc.plan/2, docs/plan-format.md): the trajectory
// the robot plays and what else the file says about the jump, for the robot side and the
// simulator. The writer is dlc::types::plan_file_json (dlc_types/plan_file.hpp).
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dlc_robot/trajectory.hpp"
#include "dlc_types/plan_file.hpp"

namespace dlc::robot {

// The whole robot at one sample (plan/2's com_pos, com_vel, h_ang): CoM, CoM velocity and
// angular momentum about the CoM, world frame.
struct WholeBodyState {
  Vec3 com{}, com_vel{}, h_ang{};
};

// How the plan starts: the first sample's trunk position and roll-pitch-yaw (plan/2 base_pos and
// base_rpy, plan/1 com_pos and com_rpy) and its feet (foot_pos, when 4 positions of 3 numbers),
// world frame.
struct PlanStart {
  Vec3 pos{}, rpy{};
  std::optional<std::array<Vec3, kLegs>> feet;
};

struct PlanFile {
  JointTrajectory trajectory;  // motion, feasible, dt, robot, controller and the samples
  bool plan2 = false;          // schema dlc.plan/2 (else dlc.plan/1)
  // Optional keys (a minimal file, e.g. written by hand, has none of them); each is read and
  // checked when present.
  std::optional<types::PlanTarget> target;  // x, y, z and pitch required, the others optional
  std::optional<std::string> robot_name;    // robot.name
  // Each with its name; a flight phase with its start.
  std::optional<std::vector<types::PlanPhase>> phases;
  std::optional<types::PlanTerrain> terrain;  // absent or null: flat ground
  std::optional<PlanStart> start;             // absent without samples
  // plan/2 files: per sample, whether it has the whole robot (com_pos, com_vel and h_ang, 3
  // numbers each), read into the trajectory's sample (PlanSample::com_pos, com_vel, h_ang); a
  // damaged one is only absent. Empty for plan/1.
  std::vector<bool> has_whole_body;

  // When the flight phase starts (the last phase named "flight"); 0 without one.
  double takeoff_time() const;
};

// Reads the plan file at path: its trajectory as load_plan_file of a JointTrajectory does
// (trajectory.hpp), then the rest. Returns an empty string on success, otherwise a message naming
// the file and the problem (wrong schema, missing key, wrong array length, a bad terrain field,
// ...); out is only written on success.
std::string load_plan_file(const std::string& path, PlanFile* out);
// The same for a plan document already in memory (e.g. dlc::client::response_to_plan_json of a
// server's answer); messages start with `what` ("the server's plan: ...").
std::string read_plan_document(const nlohmann::json& document, const std::string& what,
                               PlanFile* out);

// The plan file's "terrain" object: finite numbers, a unit direction consistent with the heading,
// ordered intervals, an edge when the two ground heights differ, no unknown keys. Throws
// std::invalid_argument naming the field ("terrain.direction: ...").
types::PlanTerrain parse_plan_terrain(const nlohmann::json& j);

}  // namespace dlc::robot
