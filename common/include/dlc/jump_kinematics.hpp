#pragma once
// The whole robot along a jump: the planned CoM, momentum and foot forces (jump_profile.hpp) and
// the trunk and joint motion that realise them (whole_body.hpp), on a time grid. Shared by the
// constraint checks and the exporter.
//
// The trunk's orientation is the one state that is integrated: at every grid node the trunk
// position, its velocity and angular velocity and the stance joints follow from the planned c, ċ
// and h and the current orientation (recover_trunk); the orientation advances with the angular
// velocity (second-order Adams–Bashforth on SO(3)). In flight c is ballistic and h constant, so the
// trunk turns under the swinging legs exactly as the whole robot's momentum allows.
#include <Eigen/Core>
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "dlc/jump_profile.hpp"
#include "dlc/kinematics.hpp"
#include "dlc/whole_body.hpp"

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
  Eigen::Vector3d foot = Eigen::Vector3d::Zero();   // world
  Eigen::Vector3d force = Eigen::Vector3d::Zero();  // ground on foot, world
  Eigen::Vector3d q = Eigen::Vector3d::Zero(), qd = Eigen::Vector3d::Zero();
  // Motor torques: Jᵀ(−Rᵀ f) for the ground force plus tau_dynamics, the legs' own dynamics
  // (whole_body.hpp: leg_inverse_dynamics, from the neighbouring nodes of the phase).
  Eigen::Vector3d tau = Eigen::Vector3d::Zero();
  Eigen::Vector3d tau_dynamics = Eigen::Vector3d::Zero();
  Eigen::Vector3d hip = Eigen::Vector3d::Zero(), knee = Eigen::Vector3d::Zero();  // world
};

struct RobotState {
  double t = 0;
  int phase = 0;
  CoMState com;      // planned, plane coordinates: CoM (u, z), momentum angle Θ and rates
  TrunkState trunk;  // the trunk frame that realises it (world)
  double theta = 0;  // the trunk's angle about the plane axis, unwrapped (∫ a·ω dt)
  Eigen::Vector3d com_world = Eigen::Vector3d::Zero(), com_vel_world = Eigen::Vector3d::Zero();
  Eigen::Vector3d h = Eigen::Vector3d::Zero();  // angular momentum about the CoM, world
  double axis_inertia = 0;  // the locked inertia about the plane axis through the CoM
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
// The whole robot's CoM (u, z in the plane) when the trunk is at the target in the landing pose.
PlanarState landing_com(const RobotModel& model, const JumpSetup& setup,
                        const LandingPose& landing);

// Whether the torques include the legs' own dynamics from the start, or only once
// add_leg_dynamics() is called (the attitude iteration's discarded rounds do not need them).
enum class LegDynamics { included, deferred };

class JumpKinematics {
 public:
  // legs_mask selects which legs get forces, torques and joint points (the fitness uses one leg
  // per mirrored pair); the trunk recovery always accounts for all four. dt: the grid step of
  // each phase (nodes at k·dt from its start and at its end).
  // same_phase1: kinematics of a profile with the same first phase (the attitude iteration
  // changes only the push), whose first-phase nodes are taken over instead of recomputed.
  JumpKinematics(const RobotModel& model, const JumpSetup& setup, const JumpProfile& profile,
                 const LandingPose& landing, std::array<bool, kLegs> legs_mask = {1, 1, 1, 1},
                 double dt = 0.002, const JumpKinematics* same_phase1 = nullptr,
                 LegDynamics leg_dynamics = LegDynamics::included);
  ~JumpKinematics();  // hands the node storage to the thread's next grid
  JumpKinematics(const JumpKinematics&) = delete;
  JumpKinematics& operator=(const JumpKinematics&) = delete;
  // False when a stance foot leaves its leg's reach: the grid stops there.
  bool ok() const { return ok_; }
  double failure_time() const { return failure_time_; }
  double reach_excess() const { return reach_excess_; }
  // The grid nodes of a phase (0: four feet, 1: push, 2: flight), both ends included.
  const std::vector<RobotState>& nodes(int phase) const { return nodes_[phase]; }
  const RobotState& touchdown() const { return nodes_[2].back(); }
  // Any t ∈ [0, t3] (ok() only); phase forces the stance phase at a boundary instant.
  RobotState at(double t, int phase = -1) const;
  const std::array<LegSwing, kLegs>& swings() const { return swing_; }
  Eigen::Vector3d stance_foot(int leg) const;  // world position of a leg's stance foot
  // Adds the legs' own dynamics (LegState::tau_dynamics) to the torques of every phase the grid
  // completed, if not yet done (LegDynamics::deferred).
  void add_leg_dynamics();

 private:
  // The integrator's state, kept at the end of the first phase for reuse.
  struct Integrator {
    Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
    double theta = 0;
    Eigen::Vector3d guess = Eigen::Vector3d::Zero();  // the CoM's offset from the trunk, world
    Eigen::Vector3d h_corr = Eigen::Vector3d::Zero(), residual_prev = Eigen::Vector3d::Zero();
    Eigen::Vector3d w_last = Eigen::Vector3d::Zero(), w_before = Eigen::Vector3d::Zero();
    double t_last = 0, t_before = 0;
    bool have_last = false, have_before = false;
  };
  void integrate(double dt, int first_phase);
  // Adds the legs' own dynamics to the torques of a completed phase's nodes.
  void add_leg_dynamics(int phase);
  bool in_contact(int phase, int leg) const;
  // The planned foot forces of a stance phase at local time tau (world).
  std::array<Eigen::Vector3d, kLegs> forces(int phase, double tau) const;
  // Planned quantities and the trunk recovered at one instant, with the orientation R.
  bool solve(double t, int phase, const Eigen::Matrix3d& R, double theta,
             const Eigen::Vector3d& h_correction, const Eigen::Vector3d& offset_guess,
             RobotState* out) const;
  // Turned plane (JumpSetup::turned): per stance foot the internal force (the forces sum to zero)
  // that, added to the feet's shares of their pairs' forces, makes the total moment about the
  // CoM the one the body needs to turn about a alone.
  std::array<Eigen::Vector3d, kLegs> turning_forces(
      const CoMState& com, const StancePhase& ph, double tau,
      const std::array<Eigen::Vector3d, kLegs>& planar) const;
  Eigen::Vector3d com_world(const CoMState& c) const;
  const RobotModel& model_;
  const JumpSetup& setup_;
  const JumpProfile& profile_;
  const LandingPose& landing_;
  std::array<bool, kLegs> mask_;
  bool sagittal_mirror_ = false;
  std::array<LegSwing, kLegs> swing_;
  std::array<std::vector<RobotState>, 3> nodes_;
  // Turned plane: the part of the feet's moment the one-pair push cannot give the rigid-body
  // momentum, integrated into h at each node (zero elsewhere).
  std::array<std::vector<Eigen::Vector3d>, 3> h_correction_;
  bool ok_ = true;
  double failure_time_ = 0, reach_excess_ = 0;
  Integrator after_phase1_;
  bool phase1_complete_ = false;
  int completed_phases_ = 0;  // phases whose grid reached their end
  bool dynamics_added_ = false;
  Eigen::Vector3d feet_centroid_;  // yaw spin: tangential forces turn about it
  double feet_spread_ = 1;         // Σ |p_i − c̄|² over the stance feet (horizontal)
  // Inverse of Σ (|ρ_i|² 1 − ρ_i ρ_iᵀ), ρ_i = p_i − c̄: the four-foot forces μ × ρ_i (zero sum)
  // have the moment Σ ρ_i × (μ × ρ_i) = (that matrix) μ.
  Eigen::Matrix3d four_feet_inverse_ = Eigen::Matrix3d::Zero();
};

// Builds the profile of the waypoints and the whole-robot trajectory on a grid of step dt, with
// the landing pose and landing CoM that match the flight, and the take-off momentum rate that
// brings the trunk to the target angle at touchdown (secant steps until |error| < tolerance rad).
// Empty string on success, else why the transformation does not exist.
struct WholeBodyJump {
  WholeBodyJump() = default;
  WholeBodyJump(const WholeBodyJump&) = delete;  // the kinematics refer to profile and landing
  WholeBodyJump& operator=(const WholeBodyJump&) = delete;
  JumpProfile profile;
  LandingPose landing;
  std::unique_ptr<JumpKinematics> kinematics;  // also set when the trunk leaves a leg's reach
  int attitude_iterations = 0;
};
// presolve_dt > dt: the iteration first runs on that coarser grid (to
// kPresolveAttitudeTolerance), then on the grid of step dt from the rate found there.
// attitude_iterations counts the rounds on both grids.
constexpr double kPresolveAttitudeTolerance = 1e-3;
std::string build_whole_body_jump(const RobotModel& model, const MotionSpec& motion,
                                  const JumpSetup& setup, const JumpWaypoints& waypoints,
                                  std::array<bool, kLegs> legs_mask, double dt, double tolerance,
                                  WholeBodyJump* out, double presolve_dt = 0);

}  // namespace dlc
