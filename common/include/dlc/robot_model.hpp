#pragma once
// Robot parameters as loaded from library_data/robots/*.yaml, plus the model hash that stamps every
// derived artefact (C-space tables, plans, library entries) so stale data is detected.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <string>

#include "dlc_types/legs.hpp"

namespace dlc {

using types::kJointsPerLeg;
using types::kLegs;
enum Leg : int { FR = 0, FL = 1, HR = 2, HL = 3 };
// Cheetah-Software convention: right legs have side sign -1, left legs +1.
constexpr double side_sign(int leg) {
  return (leg == FR || leg == HR) ? -1.0 : 1.0;
}
constexpr bool is_front(int leg) {
  return leg == FR || leg == FL;
}

// A rigid link in its own frame: mass, CoM and the inertia tensor about the CoM.
struct LinkInertia {
  double mass = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};
// The four kinds of rigid body of the robot; each leg has one abad, thigh and shank.
enum class LinkKind : int { trunk = 0, abad = 1, thigh = 2, shank = 3 };
constexpr int kLinkKinds = 4;
const char* to_string(LinkKind k);

// A motor rotor as published: its carrier link, where it sits (carrier frame, left legs) and its
// spin axis (0 x, 1 y, 2 z) and gear ratio.
struct RotorSpec {
  LinkKind carrier = LinkKind::trunk;
  Eigen::Vector3d location = Eigen::Vector3d::Zero();
  int axis = 0;
  double gear_ratio = 1;
};

struct RobotModel {
  std::string name;
  // Sum of every link and rotor (robot file: links, rotors): the one mass of planner, plan files
  // and simulator.
  double mass = 0;
  double gravity = 9.81;
  double mu = 0.6;
  double min_joint_height = 0.02;
  Eigen::Vector3d hip_offset = Eigen::Vector3d::Zero();  // magnitudes; signs per leg
  double l1 = 0, l2 = 0, l3 = 0, l4 = 0;                 // abad link, thigh, shank, knee y offset
  Eigen::Vector3d body_box = Eigen::Vector3d::Zero();
  double foot_radius = 0, thigh_radius = 0, shank_radius = 0;
  // The published links (without rotors), left legs, index LinkKind.
  std::array<LinkInertia, kLinkKinds> published{};
  // Rotors: mass, inertias about the spin axis and across it; abad, hip, knee rotor.
  double rotor_mass = 0, rotor_spin_inertia = 0, rotor_transverse_inertia = 0;
  std::array<RotorSpec, 3> rotors{};
  // The links as the dynamics see them: each published link with the rotors it carries (the
  // trunk with all four abad rotors), left legs, index LinkKind. Their masses sum to `mass`.
  std::array<LinkInertia, kLinkKinds> links{};
  std::array<LinkInertia, kLinkKinds> links_right{};  // the same mirrored to the right legs
  Eigen::Vector3d torque_limit = Eigen::Vector3d::Zero();
  double joint_speed_limit = 0;
  Eigen::Vector3d joint_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d joint_max = Eigen::Vector3d::Zero();
  Eigen::Vector3d stand_joints = Eigen::Vector3d::Zero();
  Eigen::Vector3d tuck_joints = Eigen::Vector3d::Zero();  // folded leg in flight
  double landing_foot_lead = 0;  // s: landing feet placed vx·lead ahead of the hips
  double control_rate_hz = 500;

  // Position of leg's abad joint relative to the trunk origin, body frame.
  Eigen::Vector3d hip_location(int leg) const;
  // A leg's link (or the trunk, leg ignored) in its own frame: the left-leg data, mirrored in y
  // for the right legs.
  const LinkInertia& link(LinkKind kind, int leg) const;
  // Joint armature of a joint (0 abad, 1 hip, 2 knee): rotor spin inertia × gear ratio².
  double armature(int joint) const;
  // 64-bit FNV-1a over every parameter, printed with fixed precision; hex string.
  std::string hash() const;
};

// The link mirrored to the other side: com.y and the products Ixy, Iyz change sign.
LinkInertia mirror_y(const LinkInertia& link);
// Two rigid bodies in one frame as one: mass, CoM and inertia about the new CoM.
LinkInertia combine(const LinkInertia& a, const LinkInertia& b);

// Loads and validates a robot file; throws std::runtime_error naming the file and the key.
RobotModel load_robot_model(const std::string& path);
// library_data directory at run time (dlc_cli/data_dir.hpp: $DLC_DATA_DIR, the installed
// share/dlc, or the source tree's).
std::string default_data_dir();
// data_dir/robots/<robot>.yaml.
std::string robot_description_path(const std::string& data_dir, const std::string& robot);
// The description of the shipped catalogue's robot (library_data/motions.yaml's `robot`).
std::string default_robot_path();

}  // namespace dlc
