#pragma once
// The exact variable transformation: decision waypoints and durations
// D = [s(t1/2), s(t1), s(t2), T1, T2, T3] → piecewise-polynomial ground reaction forces and the
// centroidal trajectory they produce. s = (u, z, Θ) is the whole robot's CoM in the jump plane and
// its momentum angle Θ (I_p Θ̇ = h·a, the centroidal angular momentum about the plane axis over
// the standing robot's composite inertia I_p): m c̈ = Σf + m g and ḣ = Σ (p_i − c) × f_i hold
// exactly, legs included. The trunk pose is not planned here; whole_body.hpp recovers it.
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "dlc/jump_plane.hpp"
#include "dlc/motion.hpp"
#include "dlc/polynomial.hpp"
#include "dlc/robot_model.hpp"
#include "dlc/terrain.hpp"

namespace dlc {

// Plane coordinates (jump_plane.hpp). The member is called x for the plane's u: in the sagittal
// plane of heading 0 it is the world x.
struct PlanarState {
  double x = 0, z = 0, theta = 0;  // u, z (world height) and an angle about the plane axis
};

// Decision variables in physical units; the 12-vector layout is the plan file's d_res.
struct JumpWaypoints {
  PlanarState mid;  // s(t1/2)
  PlanarState s1;   // s(t1): end of four-foot contact
  PlanarState s2;   // s(t2): take-off
  double T1 = 0, T2 = 0, T3 = 0;
  std::array<double, 12> to_array() const;
  static JumpWaypoints from_array(const std::array<double, 12>& d);
};

// What the user asks for: the target trunk pose at touchdown (world; an apex is the whole robot's
// CoM's), optionally the heading of the jump plane, and the terrain.
struct JumpRequest {
  Target target;
  std::optional<double> heading;
  Terrain terrain;
  // Refuse targets outside the motion's documented range (a bad request). Off: plan them anyway
  // and report what the robot cannot do as an infeasible plan with its violated group.
  bool enforce_ranges = true;
};

// Where the jump starts and lands, in the jump plane. The robot stands in its stand pose with
// the CoM above the world origin. Each pair's two feet share the pair's force so that its
// resultant lies in the jump plane (equal halves in the sagittal and coronal planes); that is
// what lets a planar model stand for a turned plane, and fails when the plane passes outside a
// pair's feet.
struct JumpSetup {
  PlaneKind base_plane = PlaneKind::sagittal;  // the motion's plane (its C-space tables)
  JumpPlane plane;
  bool mirrored = false;
  PlanarState start;      // trunk at rest in the stand at t = 0 (u = 0, θ = 0)
  PlanarState start_com;  // the whole robot's CoM then (Θ = 0): where the polynomials start
  // The CoM's distance from the plane (JumpPlane::n_of): constant, since no force leaves the
  // plane; the pairs' resultants pass through it so that they turn the robot about a alone.
  double com_normal = 0;
  // The standing robot's CoM offset from the trunk origin, trunk frame.
  Eigen::Vector3d stand_com_offset = Eigen::Vector3d::Zero();
  std::array<Eigen::Vector3d, kLegs> feet{};  // world stance feet: the foot spheres' centres
  // Where the stance feet touch the ground and the forces act: foot_radius below the centres
  // (the moment arms of the profile and of the turning forces). JumpKinematics rolls both.
  std::array<Eigen::Vector3d, kLegs> contacts{};
  double contact_height = 0;                 // their height
  std::array<bool, kLegs> leading{};         // the leg is in the "front" pair (larger u)
  std::array<double, kLegs> share{};         // its share of its pair's force
  double pair_u_front = 0, pair_u_rear = 0;  // u of the pairs' resultants
  double inertia = 0;  // I_p: the standing robot's composite inertia about the plane axis (kg·m²)
  // A turned plane (not the sagittal or coronal plane, not a vertical axis): a is not a principal
  // axis of the body, and turning about a alone needs a moment with components off a,
  // I·(θ̈ a) + θ̇² a × (I a). JumpKinematics adds internal forces between the stance feet (zero
  // net force) that supply them. In the one-pair push the moment about the pair's foot line l is
  // fixed by the pair's resultant, so the push turns the body with the inertia (aᵀ I l)/(a·l)
  // instead of `inertia` (for a level body and l along the body's y axis: the pitch inertia).
  bool turned = false;
  Eigen::Matrix3d body_inertia = Eigen::Matrix3d::Zero();  // composite, standing, body frame
  double push_inertia_front = 0, push_inertia_rear = 0;    // the one-pair push of that pair
  Terrain terrain;
  Target target;             // the trunk pose at touchdown (world)
  PlanarState target_plane;  // the same in plane coordinates
  // The motion's swing, landing limit and margins (MotionSpec::settings; the defaults for a setup
  // made without a motion, stand_setup). A copy, so that a plan's setup needs no catalogue.
  MotionSettings motion;

  // One leg per pair when the other leg of each pair moves identically (sagittal plane: its
  // mirror image; coronal plane: the same joint motion at the other end of the body); all four
  // legs otherwise.
  std::array<bool, kLegs> mirror_mask() const;
};
// What the motion asks of the robot that the robot cannot do, naming the catalogue key (a
// swing.pose outside the joint ranges); empty when it fits. Checked where both are loaded.
std::string check_motion_for_robot(const RobotModel& model, const MotionSpec& motion);
// The motion's default request: its default target on its own terrain (platform motions) or on
// flat ground; the target height is above the landing ground.
JumpRequest default_request(const MotionSpec& motion);

// The stand on the start ground, in a plane; throws std::invalid_argument when the plane passes
// outside a pair's feet (a heading the planar model cannot represent).
JumpSetup stand_setup(const RobotModel& model, const JumpPlane& plane, const Terrain& terrain = {});
// Resolves the plane and checks the request against the motion; empty string on success, else
// what is wrong (field, range, heading or terrain).
std::string make_jump_setup(const RobotModel& model, const MotionSpec& motion,
                            const JumpRequest& request, JumpSetup* out);
// The standard setup: sagittal plane along +x, flat ground, target (x, z, pitch).
JumpSetup standard_setup(const RobotModel& model, const Target& target);

// One stance phase, in local time τ ∈ [0, T]. Pair forces are the sum over the pair's two feet.
struct CoMState {
  PlanarState pos;                   // CoM u, z and the momentum angle Θ
  double vx = 0, vz = 0, omega = 0;  // world-frame velocities; omega = dΘ/dt = h·a / I_p
};

struct StancePhase {
  double t0 = 0, T = 0;
  bool front_contact = false, rear_contact = false;
  Polynomial fx_front, fz_front, fx_rear, fz_rear;
  Polynomial yaw_torque;     // yaw spin: the feet's tangential forces' moment about the vertical
  Polynomial x, z, theta;    // CoM trajectory and momentum angle
  Polynomial vx, vz, omega;  // their derivatives, kept because the evaluator needs them per sample
  CoMState state(double tau) const {  // tau: local time in [0, T]
    return {{x(tau), z(tau), theta(tau)}, vx(tau), vz(tau), omega(tau)};
  }
};

struct JumpProfile {
  StancePhase phase1, phase2;
  CoMState takeoff;         // state at t2
  PlanarState landing_com;  // the CoM at touchdown (u, z): where the ballistic flight ends
  double t1 = 0, t2 = 0, t3 = 0;
  double gravity = 9.81;
  JumpWaypoints waypoints;

  CoMState state(double t) const;  // t ∈ [0, t3], clamped; in flight Θ turns at the take-off rate
  // 0: four-foot phase, 1: push phase, 2: flight
  int phase_at(double t) const { return t < t1 ? 0 : (t < t2 ? 1 : 2); }
};

// Returns an empty string on success, otherwise why the transformation does not exist
// (a singular pitch system, an apex below the take-off height, ...).
// landing_com: the whole robot's CoM at touchdown (u, z; whole_body.hpp: the trunk target plus
// the landing pose's CoM offset). takeoff_omega: the momentum rate Θ̇ phase 2 must end with; NaN
// = (θ_target − Θ2)/T3, the first guess of the attitude iteration (trunk_trajectory.hpp).
std::string build_jump_profile(const RobotModel& model, const MotionSpec& motion,
                               const JumpSetup& setup, const JumpWaypoints& waypoints,
                               const PlanarState& landing_com, JumpProfile* out,
                               double takeoff_omega = std::numeric_limits<double>::quiet_NaN());

// For apex motions the flight time follows from the apex height: the ballistic flight from z2
// through the apex H down to the landing height z3. Returns a negative value when H ≤ z2.
double flight_time_for_apex(double z2, double z3, double apex, double gravity);

}  // namespace dlc
