#pragma once
// Runs one plan file in the simulator with the robot's own controller and judges the landing.
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc_robot/controller.hpp"

namespace dlc::sim {

struct RunOptions {
  std::string scene;                // MJCF scene; default library_data/sim/scene_floor.xml
  double control_rate_hz = 500;     // controller rate (physics runs at the scene's timestep)
  double settle_time = 1.0;         // s after touchdown before the verdict
  double trajectory_rate_hz = 100;  // base-state log rate in result.json
  double upright_tolerance = 0.3;   // rad
  int filmstrip_frames = 0;         // > 0: render that many snapshots into filmstrip_path
  std::string filmstrip_path;
  // Controller gains (the rest of the controller parameters keep their defaults); negative =
  // keep the controller's default.
  double kp_track = -1, kd_track = -1, kp_land = -1, kd_land = -1;
};

struct TrajectoryPoint {
  double t = 0;
  std::array<double, 3> base_pos{}, base_rpy{};
  std::array<double, 3> base_omega{};  // body-frame angular velocity (the IMU's gyro)
  bool body_ground_contact = false;
  int feet_on_ground = 0;
};

struct SimResult {
  std::string motion;
  bool landed = false;
  std::string verdict;             // why it did or did not land
  std::array<double, 3> target{};  // x, y, z
  double landing_error = 0;        // m, horizontal, base vs target at touchdown
  double landing_error_z = 0;      // m, base height minus target height at touchdown
  double planned_touchdown_time = 0, touchdown_time = -1;  // s; -1: no touchdown detected
  robot::Joints peak_tau{};                                // N·m, per joint, over the whole run
  double tracking_rms = 0, tracking_max = 0;               // rad, while the plan plays
  bool torque_saturated = false;
  bool body_touched_ground = false;
  std::string final_mode, fault;
  std::string filmstrip_error;  // set when the picture could not be rendered
  std::vector<TrajectoryPoint> trajectory;
};

// A plan file that cannot be read or is not a valid dlc.plan/1 (bad input, not a simulator fault).
struct BadPlanFile : std::runtime_error {
  using std::runtime_error::runtime_error;
};
// Throws BadPlanFile for a bad plan, std::runtime_error for a bad scene (both name the file).
SimResult run_plan_file(const std::string& plan_path, const RunOptions& options);
nlohmann::ordered_json to_json(const SimResult& r);
std::string default_scene_path();

}  // namespace dlc::sim
