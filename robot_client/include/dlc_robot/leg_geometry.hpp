#pragma once
// The leg geometry the robot side needs to turn foot forces into joint torques (the stance
// attitude feedback): forward kinematics and the foot Jacobian of one leg, Cheetah-Software
// conventions (foot relative to the leg's abad joint, body frame; q = abad, hip, knee; legs FR FL
// HR HL). Read from the plan file's robot.links block, so the robot uses the geometry the plan was
// made for; no Eigen.
#include <array>

#include "dlc_types/legs.hpp"

namespace dlc::robot {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<Vec3, 3>;  // rows

struct LegGeometry {
  Vec3 hip_offset{};         // abad joint of the front left leg from the CoM (x, y, z), m
  double abad_link = 0;      // abad → hip along y, m
  double knee_offset_y = 0;  // extra y offset of the knee, m
  double thigh = 0;          // hip → knee, m
  double shank = 0;          // knee → foot, m
  // The foot sphere's radius, m (0: unknown, the foot taken as a point). A stance foot rolls: the
  // point of it on the ground, not its centre, is at rest.
  double foot_radius = 0;

  bool valid() const;  // all lengths positive, every value finite
  // The leg's abad joint from the CoM, body frame (front +x, left +y).
  Vec3 abad_position(int leg) const;
  // Foot relative to the abad joint, body frame, and J = d foot / d q.
  Vec3 foot_position(int leg, const Vec3& q, Mat3* jacobian = nullptr) const;
  // Foot relative to the trunk origin, body frame (abad_position + foot_position), and J.
  Vec3 foot_from_trunk(int leg, const Vec3& q, Mat3* jacobian = nullptr) const;
  // Inverse of foot_from_trunk by Newton's method from the guess in q (the leg's branch: knee
  // bent the way the guess has it). True and q set when the foot is reached within 0.1 mm;
  // false and q unchanged otherwise (out of reach, or a singular leg).
  bool joints_for_foot(int leg, const Vec3& foot, Vec3& q) const;
  // The shank's angular velocity relative to the body (body frame) at joint angles q, rates qd:
  // abad about x, hip and knee about the hinge (−y turned by the abad angle).
  Vec3 shank_spin(const Vec3& q, const Vec3& qd) const;
};

// One leg's three values (abad, hip, knee) of a 12-joint array (leg order FR FL HR HL).
inline Vec3 leg_joints(const std::array<double, types::kJoints>& joints, int leg) {
  return {joints[3 * leg], joints[3 * leg + 1], joints[3 * leg + 2]};
}

}  // namespace dlc::robot
