#pragma once
// The flight phase with the legs' momentum. With no external torque the whole robot's angular
// momentum about its CoM is conserved, but the trunk is only ~40 % of the mass: when the legs
// swing (take-off pose → tuck → landing pose) the trunk counter-rotates. In the sagittal plane
//   L = A(q) ω + C(q, q̇),   A = Σ m_k |r_k|² + Σ I_k,   C = Σ m_k (r_k × ṙ_k)_y − Σ I_k q̇_rel,k
// with r_k the link CoMs relative to the whole-body CoM (body frame), so the trunk pitch rate in
// flight is ω(t) = (L − C)/A. The planner picks L (hence the take-off pitch rate) so that the
// trunk reaches the target pitch at touchdown with the legs' planned swing.
#include <array>

#include "dlc/jump_kinematics.hpp"

namespace dlc {

struct SagittalMomentum {
  double inertia = 0;   // A(q), kg·m²: composite pitch inertia about the whole-body CoM
  double coupling = 0;  // C(q, q̇), kg·m²/s: angular momentum of the joint motion alone
};
// q and qd per leg (FR, FL, HR, HL); the abad joints are taken at 0 (sagittal plane).
SagittalMomentum sagittal_momentum(const RobotModel& model,
                                   const std::array<Eigen::Vector3d, kLegs>& q,
                                   const std::array<Eigen::Vector3d, kLegs>& qd);

// The same about any body axis (unit vector, body frame) from the full 3-D leg kinematics: the
// composite inertia about the axis through the whole-body CoM and the angular momentum of the
// joint motion about it. Used for the coronal and turned planes (for the roll axis, left and
// right legs swinging alike cancel in C, so the trunk rolls at L / A(q)).
SagittalMomentum axis_momentum(const RobotModel& model, const Eigen::Vector3d& axis,
                               const std::array<Eigen::Vector3d, kLegs>& q,
                               const std::array<Eigen::Vector3d, kLegs>& qd);

// Replaces the rigid-body flight of profile by the momentum-conserving one: iterates the take-off
// pitch rate (phase 2 is rebuilt with it) until the trunk lands at the target pitch, and fills
// the profile's flight pitch table. `steps` is the flight integration resolution, `tolerance`
// (rad/s) the convergence test of the take-off rate. Returns an empty string on success, else
// why the transformation fails.
std::string apply_flight_momentum(const RobotModel& model, const MotionSpec& motion,
                                  const JumpSetup& setup, const LandingPose& landing,
                                  JumpProfile* profile, int steps, double tolerance);

}  // namespace dlc
