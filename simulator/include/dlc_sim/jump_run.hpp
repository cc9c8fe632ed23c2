#pragma once
// Runs one plan file in the simulator with the robot's own controller and judges the landing.
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc_robot/controller.hpp"
#include "dlc_robot/plan_file.hpp"
#include "dlc_sim/terrain_scene.hpp"

namespace dlc::sim {

struct RunOptions {
  // MJCF scene. Empty: generated from the plan's terrain when it has one (see terrain_scene.hpp),
  // else library_data/sim/scene_floor.xml. A given scene overrides the plan's terrain for the
  // physics; the verdict still judges the landing against the plan's ground heights.
  std::string scene;
  // When the scene is generated: also write it to this file (its robot include relative to the
  // file's directory, so `--scene` can load it again). Empty: kept in memory only.
  std::string scene_out;
  double control_rate_hz = 500;     // controller rate (physics runs at the scene's timestep)
  double settle_time = 1.0;         // s after touchdown before the verdict
  double trajectory_rate_hz = 100;  // base-state log rate in result.json
  double upright_tolerance = 0.3;   // rad
  int filmstrip_frames = 0;         // > 0: render that many snapshots into filmstrip_path
  std::string filmstrip_path;
  // Controller gains (the rest of the controller parameters keep their defaults); negative =
  // keep the controller's default.
  double kp_track = -1, kd_track = -1, kp_land = -1, kd_land = -1;
  double landing_hold = -1;  // s; negative: the controller's default
  // Hz: the landing's low-pass on the joint targets, and how fast the touchdown's torque step
  // fades; negative: the controller's defaults.
  double landing_q_cutoff = -1, landing_tau_cutoff = -1;
  double attitude_kp = -1, attitude_kd = -1;  // one-pair attitude feedback; negative: default
  double com_kp = -1, com_kd = -1;            // side-pair CoM feedback (per unit mass)
  double stance_com_kd = -1;  // four-feet and end-pair CoM velocity feedback; negative: default
  bool rolling_feet = false;  // the controller plays the plan with rolling stance feet
  double liftoff_lead = -1;   // ControllerParameters::liftoff_lead_s; negative: default
};

struct TrajectoryPoint {
  double t = 0;
  std::array<double, 3> base_pos{}, base_rpy{};
  std::array<double, 3> base_omega{};  // body-frame angular velocity (the IMU's gyro)
  bool body_ground_contact = false;
  bool obstacle_contact = false;
  int feet_on_ground = 0;
};

struct SimResult {
  std::string motion;
  bool landed = false;
  std::string verdict;  // why it did or did not land
  // The feet the landing was judged on: the plan's controller.landing_mode, or for an older plan
  // file without it rear_pair when the target pitch is −π/2 ("four_feet", "rear_pair").
  std::string landing_mode;
  std::array<double, 3> target{};  // x, y, z
  double landing_error = 0;        // m, horizontal, base vs target at touchdown
  double landing_error_z = 0;      // m, base height minus target height at touchdown
  double planned_touchdown_time = 0, touchdown_time = -1;  // s; -1: no touchdown detected
  // Hops after touchdown: times the robot left the ground again (no foot on it for 30 ms or more)
  // before it settled, and the longest such flight (s). A landing that bounces counts here even
  // when it ends upright.
  int hops_after_landing = 0;
  double longest_hop = 0;
  // At the plan's lift-off (plan/2 files only; has_liftoff false otherwise): the simulated whole
  // robot's CoM, CoM velocity and angular momentum minus the plan's, and the horizontal miss of
  // the CoM at the planned touchdown that the CoM errors alone predict (ballistic flight).
  // They split a landing error into what stance tracking caused and what happened after.
  bool has_liftoff = false;
  std::array<double, 3> liftoff_com_error{}, liftoff_vel_error{}, liftoff_h_error{};
  double liftoff_predicted_miss = 0;
  robot::Joints peak_tau{};                   // N·m, per joint, over the whole run
  double tracking_rms = 0, tracking_max = 0;  // rad, while the plan plays
  bool torque_saturated = false;
  bool body_touched_ground = false;  // the trunk touched any terrain (floor, platform, obstacles)
  bool obstacle_contact = false;     // the body or a leg touched an obstacle
  bool obstacle_body_contact = false, obstacle_leg_contact = false;
  std::string obstacle_hit, obstacle_hit_part;  // first contact: geom name, "body" or "FR leg"
  double obstacle_hit_time = -1;
  // The robot's smallest distance to an obstacle over the run (negative: penetration), with its
  // part, obstacle and time; infinite without obstacles (obstacle_clearance.hpp).
  double obstacle_clearance = std::numeric_limits<double>::infinity();
  std::string obstacle_clearance_part, obstacle_clearance_obstacle;
  double obstacle_clearance_time = -1;
  int feet_on_landing_ground = 0;  // at the verdict: feet on a top face at ground_land
  Terrain terrain;  // the terrain judged against (flat default when the plan has none)
  bool terrain_from_plan = false;
  std::string scene;  // the scene file, or "generated from the plan's terrain"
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
// The same for a plan already read (robot::load_plan_file or robot::read_plan_document): `what`
// names it in messages ("plan file P", "the server's plan").
SimResult run_plan(robot::PlanFile plan, const std::string& what, const RunOptions& options);
nlohmann::ordered_json to_json(const SimResult& r);
std::string default_scene_path();

}  // namespace dlc::sim
