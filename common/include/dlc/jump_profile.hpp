#pragma once
// The exact variable transformation of DESIGN.md §4: decision waypoints and durations
// D = [s(t1/2), s(t1), s(t2), T1, T2, T3] → piecewise-polynomial ground reaction forces and the
// CoM trajectory they produce under the planar (sagittal) single-rigid-body dynamics.
#include <array>
#include <limits>
#include <string>
#include <vector>

#include "dlc/motion.hpp"
#include "dlc/polynomial.hpp"
#include "dlc/robot_model.hpp"

namespace dlc {

struct PlanarState {
  double x = 0, z = 0, theta = 0;  // CoM x, z (world) and pitch (positive nose-down)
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

// Where the jump starts and lands: the stance feet of the start pose and the ground heights.
struct JumpSetup {
  PlanarState start;                         // CoM at rest at t = 0
  double foot_x_front = 0, foot_x_rear = 0;  // world x of the front / rear stance feet
  double foot_y = 0;                         // |y| of every foot (left +, right -)
  double ground_start = 0, ground_land = 0;  // world z of the start and landing ground
  Target target;                             // CoM at touchdown (world)
};
// The standard setup: the robot stands in its stand pose with the CoM at x = 0 over flat ground.
JumpSetup standard_setup(const RobotModel& model, const Target& target);

// One stance phase, in local time τ ∈ [0, T]. Pair forces are the sum over the pair's two feet.
struct CoMState {
  PlanarState pos;
  double vx = 0, vz = 0, omega = 0;  // world-frame velocities; omega = dθ/dt
};

struct StancePhase {
  double t0 = 0, T = 0;
  bool front_contact = false, rear_contact = false;
  Polynomial fx_front, fz_front, fx_rear, fz_rear;
  Polynomial x, z, theta;    // CoM trajectory
  Polynomial vx, vz, omega;  // their derivatives, kept because the evaluator needs them per sample
  CoMState state(double tau) const {  // tau: local time in [0, T]
    return {{x(tau), z(tau), theta(tau)}, vx(tau), vz(tau), omega(tau)};
  }
};

struct JumpProfile {
  StancePhase phase1, phase2;
  CoMState takeoff;  // state at t2
  double t1 = 0, t2 = 0, t3 = 0;
  double gravity = 9.81;
  JumpWaypoints waypoints;
  // Flight pitch with the legs' momentum (flight_momentum.hpp): θ and ω every flight_step from
  // t2. Empty = rigid-body flight (constant pitch rate).
  double flight_step = 0;
  std::vector<double> flight_theta, flight_omega;

  CoMState state(double t) const;  // t ∈ [0, t3], clamped
  // 0: four-foot phase, 1: push phase, 2: flight
  int phase_at(double t) const { return t < t1 ? 0 : (t < t2 ? 1 : 2); }
};

// Returns an empty string on success, otherwise why the transformation does not exist
// (a singular pitch system, an apex below the take-off height, ...).
// takeoff_omega: the pitch rate phase 2 must end with; NaN = the rigid-body value (θ3 − θ2)/T3.
std::string build_jump_profile(const RobotModel& model, const MotionSpec& motion,
                               const JumpSetup& setup, const JumpWaypoints& waypoints,
                               JumpProfile* out,
                               double takeoff_omega = std::numeric_limits<double>::quiet_NaN());

// For apex motions the flight time follows from the apex height: the ballistic flight from z2
// through the apex H down to the landing height z3. Returns a negative value when H ≤ z2.
double flight_time_for_apex(double z2, double z3, double apex, double gravity);

}  // namespace dlc
