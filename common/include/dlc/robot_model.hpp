#pragma once
// Robot parameters as loaded from library_data/robots/*.yaml, plus the model hash that stamps every
// derived artefact (C-space tables, plans, library entries) so stale data is detected.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

namespace dlc {

constexpr int kLegs = 4;
constexpr int kJointsPerLeg = 3;
enum Leg : int { FR = 0, FL = 1, HR = 2, HL = 3 };
// Cheetah-Software convention: right legs have side sign -1, left legs +1.
constexpr double side_sign(int leg) {
  return (leg == FR || leg == HR) ? -1.0 : 1.0;
}
constexpr bool is_front(int leg) {
  return leg == FR || leg == FL;
}

struct RobotModel {
  std::string name;
  double mass = 0;
  Eigen::Vector3d inertia = Eigen::Vector3d::Zero();  // body-frame diagonal
  double gravity = 9.81;
  double mu = 0.6;
  double min_joint_height = 0.02;
  Eigen::Vector3d hip_offset = Eigen::Vector3d::Zero();  // magnitudes; signs per leg
  double l1 = 0, l2 = 0, l3 = 0, l4 = 0;                 // abad link, thigh, shank, knee y offset
  Eigen::Vector3d body_box = Eigen::Vector3d::Zero();
  double mass_body = 0, mass_abad = 0, mass_hip = 0, mass_knee = 0;
  // Sagittal multibody details for the flight model: link CoMs (x, z) in their link frames and
  // pitch inertias about the link CoMs.
  double body_iyy = 0, abad_iyy = 0, hip_iyy = 0, knee_iyy = 0;
  // Roll inertias about the link CoMs (coronal plane: composite roll inertia of the robot).
  double body_ixx = 0, abad_ixx = 0, hip_ixx = 0, knee_ixx = 0;
  // Yaw inertias about the link CoMs (yaw spin).
  double body_izz = 0, abad_izz = 0, hip_izz = 0, knee_izz = 0;
  Eigen::Vector2d hip_com = Eigen::Vector2d::Zero(), knee_com = Eigen::Vector2d::Zero();
  Eigen::Vector3d torque_limit = Eigen::Vector3d::Zero();
  double joint_speed_limit = 0;
  Eigen::Vector3d joint_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d stand_joints = Eigen::Vector3d::Zero();
  Eigen::Vector3d tuck_joints = Eigen::Vector3d::Zero();  // folded leg in flight
  double landing_foot_lead = 0;  // s: landing feet placed vx·lead ahead of the hips
  double control_rate_hz = 500;

  // Position of leg's abad joint relative to the CoM, body frame.
  Eigen::Vector3d hip_location(int leg) const;
  // 64-bit FNV-1a over every parameter, printed with fixed precision; hex string.
  std::string hash() const;
};

// Loads and validates a robot file; throws std::runtime_error naming the file and the key.
RobotModel load_robot_model(const std::string& path);
// library_data directory: $DLC_DATA_DIR if set, else the source tree's library_data.
std::string default_data_dir();
std::string default_robot_path();

}  // namespace dlc
