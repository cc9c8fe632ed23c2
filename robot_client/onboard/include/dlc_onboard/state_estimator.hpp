#pragma once
// The robot's own estimate of where its trunk is and how it moves, from what it measures: joint
// encoders, the IMU's attitude, rate and accelerometer, the motors' torque estimates. Nothing of
// the simulator's ground truth.
//
//  * Attitude: the IMU's quaternion as it is (the IMU filters it).
//  * Contact: a foot is on the ground when the force the ground pushes it with, estimated from its
//    leg's motor torques (f = −R·J⁻ᵀ·τ), has an upward part above contact_force AND the foot is
//    within contact_height of the ground it is expected on. Either test alone is fooled: torques
//    by a leg swinging fast in the air, height by the estimate's drift.
//  * Position and velocity: predicted from the accelerometer (v̇ = R·a − g), corrected in stance
//    by leg kinematics: a stance foot's point on the ground stays where it touched down (the
//    foot sphere rolls over it), so the trunk is at foot − R·p_foot and moves at
//    ω_shank × r·ẑ − R·(ω × p_foot + J·q̇). In flight the prediction alone runs
//    (a ballistic flight of < 0.5 s drifts by millimetres on a good IMU).
//  * The frame: reset() puts the trunk above (0, 0) with its feet on the ground z = 0 and keeps
//    the IMU's yaw; a landing foot's height is the ground it was expected on (set_ground()),
//    so the height does not drift from jump to jump on flat ground.
#include <array>

#include "dlc_robot/controller.hpp"
#include "dlc_robot/leg_geometry.hpp"

namespace dlc::onboard {

using robot::Mat3;
using robot::Vec3;

struct EstimatorParameters {
  // Contact: on above contact_force (N, upward, per foot) within contact_height (m) of the
  // ground; off below release_force or above release_height (hysteresis against chatter).
  double contact_force = 12, release_force = 5;
  double contact_height = 0.04, release_height = 0.08;
  // Per-sample weights of the legs' kinematics against the accelerometer's prediction in stance
  // (500 Hz: 0.1 is a ~20 ms time constant). Higher follows the legs' noise, lower the
  // accelerometer's bias.
  double position_blend = 0.1, velocity_blend = 0.1;
  double gravity = 9.81;  // m/s²
};

struct BodyEstimate {
  double time = 0;    // s, the sensor sample's
  Vec3 pos{}, vel{};  // trunk origin, estimator frame (m, m/s)
  Vec3 rpy{};         // IMU (rad)
  Mat3 R{};           // body → world
  std::array<bool, robot::kLegs> contact{};
  int feet_on_ground = 0;
  std::array<Vec3, robot::kLegs> foot{};  // foot centres, estimator frame
  // Upward ground force per foot from its motor torques (N).
  std::array<double, robot::kLegs> foot_force_z{};
};

// The trunk origin's height above the ground its four feet stand on (the feet's centres one foot
// radius above it, on average), at joint angles q and attitude R.
double trunk_height_above_feet(const robot::LegGeometry& geometry, const Mat3& R,
                               const robot::Joints& q);

class StateEstimator {
 public:
  explicit StateEstimator(const robot::LegGeometry& geometry, EstimatorParameters params = {});

  // Standing still on all four feet: trunk above (x, y), its feet on the ground z = 0, at rest.
  void reset(const robot::SensorData& s, double x = 0, double y = 0);
  // The ground height (estimator frame) a foot that touches down now lands on.
  void set_ground(double z) { ground_ = z; }
  double ground() const { return ground_; }
  const BodyEstimate& update(const robot::SensorData& s);
  const BodyEstimate& estimate() const { return est_; }
  bool initialised() const { return initialised_; }

 private:
  robot::LegGeometry geo_;
  EstimatorParameters p_;
  BodyEstimate est_;
  std::array<Vec3, robot::kLegs> anchor_{};  // where each stance foot touched down
  double ground_ = 0;
  bool initialised_ = false;
};

}  // namespace dlc::onboard
