#pragma once
// The whole robot's centroidal quantities (trunk + 12 links, each link's inertia turning
// with it) and their inverse, the trunk state that realises a planned CoM and angular momentum.
//
// With c the whole-robot CoM and h the angular momentum about c (world frame):
//   c = b + R ρ(q),          ρ = Σ m_k r_k(q) / m           (r_k: link CoMs, trunk frame)
//   ċ = v + ω × R ρ + R ρ̇,   ρ̇ = Σ G_l(q) q̇_l / m          (G_l = Σ_{k in leg l} m_k J_k)
//   Rᵀ h = A(q) ω_b + Σ K_l(q) q̇_l − m ρ × ρ̇
// A is the locked (composite) inertia about c in the trunk frame, K_l the momentum of leg l's
// joint motion (its links' spin and the orbit of their CoMs). A stance foot is fixed in the world,
// q̇_l = −J_l⁻¹ (v_b + ω_b × f_l) (trunk-frame velocity v_b and foot f_l), so for given c, ċ, h and
// R the unknowns (b, v, ω) follow from a 3×3 Newton solve for b and one linear 3×3 solve for ω.
#include <Eigen/Core>
#include <array>

#include "dlc/robot_model.hpp"

namespace dlc {

// The frames of one leg's links in the trunk frame at joint angles q (robot file: links).
struct LegFrames {
  std::array<Eigen::Matrix3d, 3> R;  // abad, thigh, shank
  std::array<Eigen::Vector3d, 3> O;  // their origins: abad, hip, knee joints
  Eigen::Vector3d foot;              // the foot sphere's centre
  Eigen::Vector3d hinge;             // hip and knee axis (−y turned by the abad angle)
};
LegFrames leg_frames(const RobotModel& model, int leg, const Eigen::Vector3d& q);

// One leg's share of the centroidal quantities at joint angles q (trunk frame).
struct LegMomentumTerms {
  double mass = 0;
  Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();    // Σ m_k r_k
  Eigen::Matrix3d origin_inertia = Eigen::Matrix3d::Zero();  // Σ I_k + m_k (|r|² 1 − r rᵀ)
  Eigen::Matrix3d G = Eigen::Matrix3d::Zero();  // Σ m_k J_k: d(first_moment)/dt = G q̇
  Eigen::Matrix3d K = Eigen::Matrix3d::Zero();  // angular momentum about the trunk origin = K q̇
};
// The link CoMs of a leg (abad, thigh, shank), trunk frame.
std::array<Eigen::Vector3d, 3> leg_link_coms(const RobotModel& model, int leg,
                                             const Eigen::Vector3d& q);
// momentum = false: mass, first moment and G only (cheaper; what a position solve needs).
// foot_jacobian, when given, receives d foot / d q from the same frames.
LegMomentumTerms leg_momentum_terms(const RobotModel& model, int leg, const Eigen::Vector3d& q,
                                    bool momentum = true, Eigen::Matrix3d* foot_jacobian = nullptr);
// The same from the leg's frames (computed once where several quantities need them).
LegMomentumTerms leg_momentum_terms(const RobotModel& model, int leg, const LegFrames& frames,
                                    bool momentum = true, Eigen::Matrix3d* foot_jacobian = nullptr);
// The same for the leg's mirror image in the trunk's x–z plane moving with the same q (the other
// leg of a sagittal pair).
LegMomentumTerms mirrored(const LegMomentumTerms& t);

// The trunk frame: pose and world-frame velocities.
struct TrunkState {
  Eigen::Vector3d pos = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d omega = Eigen::Vector3d::Zero();  // world
};
struct CentroidalState {
  Eigen::Vector3d com = Eigen::Vector3d::Zero(), com_vel = Eigen::Vector3d::Zero();
  Eigen::Vector3d h = Eigen::Vector3d::Zero();               // about the CoM, world
  Eigen::Matrix3d locked_inertia = Eigen::Matrix3d::Zero();  // about the CoM, world
};
// Forward: c, ċ and h of the whole robot.
CentroidalState centroidal_state(const RobotModel& model, const TrunkState& trunk,
                                 const std::array<Eigen::Vector3d, kLegs>& q,
                                 const std::array<Eigen::Vector3d, kLegs>& qd);
// The CoM offset R ρ(q) from the trunk origin, body frame ρ.
Eigen::Vector3d com_offset(const RobotModel& model, const std::array<Eigen::Vector3d, kLegs>& q);
// Composite inertia about the CoM in the trunk frame, joints locked at q.
Eigen::Matrix3d locked_inertia(const RobotModel& model,
                               const std::array<Eigen::Vector3d, kLegs>& q);

// Inverse: what the trunk and stance legs do for a planned c, ċ, h at a given trunk orientation.
struct RecoveryInput {
  Eigen::Vector3d com, com_vel, h;  // world
  Eigen::Matrix3d R;                // trunk orientation (integrated by the caller)
  std::array<bool, kLegs> stance{};
  std::array<Eigen::Vector3d, kLegs> feet{};     // world, stance legs
  std::array<Eigen::Vector3d, kLegs> q{}, qd{};  // swing legs (and computed stance legs)
  // Legs 1 and 3 (FL, HL) are the mirror images of 0 and 2: compute two legs and double them.
  bool sagittal_mirror = false;
  Eigen::Vector3d trunk_guess = Eigen::Vector3d::Zero();  // starting point of the Newton solve
};
struct RecoveryResult {
  bool ok = false;
  double ik_excess = 0;  // graded unreachability of the stance feet (0 when ok)
  TrunkState trunk;
  std::array<Eigen::Vector3d, kLegs> q{}, qd{};
  std::array<Eigen::Matrix3d, kLegs> J{};  // foot (sphere centre) Jacobians, stance legs
  // The frames at q of the legs the recovery computed (with sagittal_mirror, FR and HR only).
  std::array<LegFrames, kLegs> frames{};
  std::array<bool, kLegs> has_frames{};
  Eigen::Matrix3d locked_inertia = Eigen::Matrix3d::Zero();  // about the CoM, world
};
RecoveryResult recover_trunk(const RobotModel& model, const RecoveryInput& in);

// The Jacobian (trunk frame) of the point of the shank that touches level ground: foot_radius
// below the foot sphere's centre (world down, trunk orientation R). The ground force acts there,
// so a stance leg's torques are its transpose times −Rᵀ f. foot_jacobian: the centre's, at q
// (RecoveryResult::J).
Eigen::Matrix3d contact_jacobian(const RobotModel& model, int leg, const Eigen::Vector3d& q,
                                 const Eigen::Matrix3d& R, const Eigen::Matrix3d& foot_jacobian);
Eigen::Matrix3d contact_jacobian(const RobotModel& model, const LegFrames& frames,
                                 const Eigen::Matrix3d& R, const Eigen::Matrix3d& foot_jacobian);

// One leg's motion at one instant: the trunk frame it hangs from and its joints.
struct LegMotion {
  TrunkState trunk;
  Eigen::Vector3d q = Eigen::Vector3d::Zero(), qd = Eigen::Vector3d::Zero();
};
// The motor torques (abad, hip, knee; positive about each joint's axis, as Jᵀ(−Rᵀf)) that move
// the leg's three links as planned while the ground pushes the foot with `foot_force` (world; zero
// in the air) at its contact point p (foot_radius below the foot centre): for the links beyond
// joint j, with o_j the joint and a_j its axis (world),
//   τ_j = a_j · (dH_j/dt + ȯ_j × P_j − Σ_k (c_k − o_j) × m_k g − (p − o_j) × f) + armature_j q̈_j
// (Euler's law about a moving point; H_j, P_j: their angular momentum about o_j and momentum).
// The rates come from the motion at t − h_before, t and t + h_after (either h may be 0 for a
// one-sided difference at a phase boundary). Rotor spin enters as armature only, as in the
// simulator's model.
Eigen::Vector3d leg_inverse_dynamics(const RobotModel& model, int leg, const LegMotion& before,
                                     const LegMotion& now, const LegMotion& after, double h_before,
                                     double h_after, const Eigen::Vector3d& foot_force);

// A leg's links and joints in the world at one instant (from a LegMotion), with the angular
// momentum about each joint of the links beyond it: what leg_inverse_dynamics needs of a
// neighbouring instant. Along a grid each node's snapshot serves three difference quotients, so
// it is computed once.
struct LegSnapshot {
  std::array<Eigen::Vector3d, 3> com, com_vel, omega;  // per link
  std::array<double, 3> mass{};
  std::array<Eigen::Vector3d, 3> joint, joint_vel, axis;  // per joint
  std::array<Eigen::Vector3d, 3> outboard_momentum;       // about each joint
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();         // the foot sphere's centre
  Eigen::Vector3d qd = Eigen::Vector3d::Zero();
};
LegSnapshot leg_snapshot(const RobotModel& model, int leg, const LegMotion& motion);
Eigen::Vector3d leg_inverse_dynamics(const RobotModel& model, const LegSnapshot& before,
                                     const LegSnapshot& now, const LegSnapshot& after,
                                     double h_before, double h_after,
                                     const Eigen::Vector3d& foot_force);

// Rotation by the rotation vector w (Rodrigues).
Eigen::Matrix3d rotation_exp(const Eigen::Vector3d& w);

}  // namespace dlc
