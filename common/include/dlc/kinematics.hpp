#pragma once
// Leg kinematics with the Cheetah-Software conventions: positions are of the foot
// relative to the leg's abad joint, in the body frame. q = (abad, hip, knee).
#include <Eigen/Core>

#include "dlc/robot_model.hpp"

namespace dlc {

struct LegPoints {
  Eigen::Vector3d hip;   // hip joint (end of the abad link), relative to the abad joint
  Eigen::Vector3d knee;  // knee joint
  Eigen::Vector3d foot;  // foot contact point
};

Eigen::Vector3d foot_position(const RobotModel& model, int leg, const Eigen::Vector3d& q);
LegPoints leg_points(const RobotModel& model, int leg, const Eigen::Vector3d& q);
// J = d foot_position / d q.
Eigen::Matrix3d foot_jacobian(const RobotModel& model, int leg, const Eigen::Vector3d& q);
// Points and Jacobian together, sharing one set of sines and cosines (the evaluator's hot path).
LegPoints leg_points_and_jacobian(const RobotModel& model, int leg, const Eigen::Vector3d& q,
                                  Eigen::Matrix3d* J);

struct IkResult {
  bool reachable = false;
  Eigen::Vector3d q = Eigen::Vector3d::Zero();
  // How far outside the leg's workspace the target is (0 when reachable): a graded measure
  // the optimiser can descend.
  double excess = 0;
};
// Analytic IK, knee-positive branch (the Mini Cheetah's knees bend backwards, q2 > 0).
IkResult inverse_kinematics(const RobotModel& model, int leg, const Eigen::Vector3d& foot);

// How far q lies outside the planning joint ranges (rad, summed over joints; 0 inside). shrink
// narrows each range by that share of its width at both ends.
double joint_range_excess(const RobotModel& model, const Eigen::Vector3d& q, double shrink = 0.0);

// Rotation about the world y axis by the pitch θ (positive nose-down): the sagittal body frame.
Eigen::Matrix3d pitch_rotation(double theta);
// Rotation matrix from roll-pitch-yaw (Z-Y-X order: R = Rz(yaw) Ry(pitch) Rx(roll)).
Eigen::Matrix3d rotation_rpy(double roll, double pitch, double yaw);

}  // namespace dlc
