#pragma once
// Whole-robot kinematic state of a jump at a time t: CoM, per-leg contact, foot, force, joint
// angles, velocities and feed-forward torques. Shared by the constraint checks and the exporter.
#include <Eigen/Core>
#include <array>

#include "dlc/jump_profile.hpp"
#include "dlc/kinematics.hpp"

namespace dlc {

// Joint-space swing of a leg in the air, in two quintic segments: from its lift-off state (q, qd,
// zero acceleration) to the tuck pose (legs folded, so the feet clear the ground while the body is
// still low; the motion's swing.pose, else the robot's tuck_joints), held there for a while when
// the motion asks (a window's lower bar), then to the landing pose, reached before touchdown and
// held until it. Velocity- and acceleration-continuous, so the plan has no joint-velocity step at
// lift-off.
struct LegSwing {
  double t_liftoff = 0, tuck_duration = 0, hold_duration = 0, extend_duration = 0;
  Eigen::Vector3d q_liftoff = Eigen::Vector3d::Zero(), qd_liftoff = Eigen::Vector3d::Zero();
  Eigen::Vector3d q_tuck = Eigen::Vector3d::Zero(), q_land = Eigen::Vector3d::Zero();
  void at(double t, Eigen::Vector3d* q, Eigen::Vector3d* qd) const;
};

struct LegState {
  bool contact = false;
  bool ik_ok = true;
  double ik_excess = 0;
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // ground on foot, world
  Eigen::Vector3d q = Eigen::Vector3d::Zero(), qd = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  Eigen::Vector3d hip = Eigen::Vector3d::Zero(), knee = Eigen::Vector3d::Zero();  // world
};

struct RobotState {
  double t = 0;
  int phase = 0;
  CoMState com;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  std::array<LegState, kLegs> legs;
};

// The landing pose at the target: the landing legs' feet on the landing ground under their hips.
struct LandingPose {
  std::array<Eigen::Vector3d, kLegs> q;
  std::array<bool, kLegs> lands{};
  bool reachable = true;
  double excess = 0;  // graded unreachability
};
// touchdown_vx: the horizontal CoM speed at touchdown; the landing feet lead their hips by
// model.landing_foot_lead · vx (a Raibert-style foot placement).
LandingPose compute_landing_pose(const RobotModel& model, const MotionSpec& motion,
                                 const JumpSetup& setup, double touchdown_vx = 0.0);

class JumpKinematics {
 public:
  // legs_mask selects which legs to compute (the fitness uses one leg per mirrored pair).
  JumpKinematics(const RobotModel& model, const JumpSetup& setup, const JumpProfile& profile,
                 const LandingPose& landing, std::array<bool, kLegs> legs_mask = {1, 1, 1, 1});
  // phase forces the stance phase (0 or 1) at a boundary instant; -1 picks it from t.
  RobotState at(double t, int phase = -1) const;
  const std::array<LegSwing, kLegs>& swings() const { return swing_; }
  Eigen::Vector3d stance_foot(int leg) const;  // world position of a leg's stance foot

 private:
  void stance_leg(const CoMState& com, const Eigen::Matrix3d& R, int leg,
                  const Eigen::Vector3d& force, LegState* out) const;
  // Turned plane (JumpSetup::turned): per stance foot the internal force (the forces sum to zero)
  // that, added to the feet's shares of their pairs' forces, makes the total moment about the
  // CoM the one the body needs to turn about a alone.
  std::array<Eigen::Vector3d, kLegs> turning_forces(
      const RobotState& s, const StancePhase& ph, double tau,
      const std::array<Eigen::Vector3d, kLegs>& planar) const;
  const RobotModel& model_;
  const JumpSetup& setup_;
  const JumpProfile& profile_;
  std::array<bool, kLegs> mask_;
  std::array<LegSwing, kLegs> swing_;
  Eigen::Vector3d feet_centroid_;  // yaw spin: tangential forces turn about it
  double feet_spread_ = 1;         // Σ |p_i − c̄|² over the stance feet (horizontal)
  // Inverse of Σ (|ρ_i|² 1 − ρ_i ρ_iᵀ), ρ_i = p_i − c̄: the four-foot forces μ × ρ_i (zero sum)
  // have the moment Σ ρ_i × (μ × ρ_i) = (that matrix) μ.
  Eigen::Matrix3d four_feet_inverse_ = Eigen::Matrix3d::Zero();
};

}  // namespace dlc
