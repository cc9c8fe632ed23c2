#pragma once
// The simulated Mini Cheetah: a MuJoCo model and data, the robot's sensors as a real robot has
// them (joint encoders, IMU orientation and rate) and its 12 motors. Ground truth (base pose,
// contacts) is available separately, for judging a jump — never for the controller.
#include <mujoco/mujoco.h>

#include <array>
#include <string>

#include "dlc_robot/controller.hpp"

namespace dlc::sim {

struct BaseState {
  std::array<double, 3> pos{}, rpy{}, vel{};
};

class MujocoRobot {
 public:
  explicit MujocoRobot(const std::string& scene_xml);  // throws with MuJoCo's message
  ~MujocoRobot();
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  // Places the base (world position, roll-pitch-yaw) and the joints, at rest.
  void set_state(const std::array<double, 3>& base_pos, const std::array<double, 3>& base_rpy,
                 const robot::Joints& q);
  robot::SensorData sense() const;          // what the controller may read
  void apply(const robot::Joints& torque);  // motor commands (the model clamps at ctrlrange too)
  void step();                              // one physics step (the model's timestep)

  double time() const;
  double timestep() const;
  BaseState base() const;  // ground truth
  bool body_touches_ground() const;
  int feet_on_ground() const;  // number of foot spheres touching the floor

  const mjModel* model() const { return m_; }
  mjData* data() const { return d_; }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  int floor_geom_ = -1, trunk_geom_ = -1;
  std::array<int, 4> foot_geom_{};
  std::array<int, robot::kJoints> qpos_adr_{}, qvel_adr_{};
  int quat_sensor_adr_ = -1, gyro_sensor_adr_ = -1;
};

}  // namespace dlc::sim
