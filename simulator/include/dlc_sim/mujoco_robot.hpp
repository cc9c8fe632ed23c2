#pragma once
// The simulated Mini Cheetah: a MuJoCo model and data, the robot's sensors as a real robot has
// them (joint encoders, IMU orientation, rate and accelerometer, motor torques) and its 12 motors.
// Ground truth (base pose, contacts) is available separately, for judging a jump — never for the
// controller.
#include <mujoco/mujoco.h>

#include <array>
#include <mutex>
#include <string>
#include <vector>

#include "dlc_robot/controller.hpp"

namespace dlc::sim {

struct BaseState {
  std::array<double, 3> pos{}, rpy{}, vel{};
};

// The whole robot's centroidal state (ground truth, world frame): CoM, its velocity and the
// angular momentum about it (MuJoCo's subtree quantities of the trunk).
struct CentroidalState {
  std::array<double, 3> com{}, com_vel{}, h_ang{};
};

// Ground-truth contacts of one instant. Terrain = every geom of the world body (floor, desk,
// platform, obstacles); obstacles = the terrain geoms named "obstacle_*".
struct ContactState {
  bool body_on_terrain = false;   // the trunk touches any terrain geom (obstacles included)
  int feet_on_ground = 0;         // foot spheres touching any terrain geom
  bool robot_on_terrain = false;  // any geom of the robot (trunk, legs, feet) touches terrain
  bool obstacle_body = false;     // the trunk touches an obstacle
  bool obstacle_leg = false;      // a leg (foot included) touches an obstacle
  std::string obstacle, part;     // the first obstacle contact found: geom name, "body" or "FR leg"
  bool obstacle_contact() const { return obstacle_body || obstacle_leg; }
};

// Held around every mj_loadXML: MuJoCo's XML parser and compiler are not documented as
// thread-safe, and runs in several threads (dlc_library check --sim) load scenes at once.
std::mutex& model_loader_mutex();

class MujocoRobot {
 public:
  explicit MujocoRobot(const std::string& scene_xml);  // throws with MuJoCo's message
  explicit MujocoRobot(mjModel* model);  // takes ownership; throws if the robot is incomplete
  ~MujocoRobot();
  MujocoRobot(const MujocoRobot&) = delete;
  MujocoRobot& operator=(const MujocoRobot&) = delete;

  // Places the base (world position, roll-pitch-yaw) and the joints, at rest.
  void set_state(const std::array<double, 3>& base_pos, const std::array<double, 3>& base_rpy,
                 const robot::Joints& q);
  // What the controller may read: the joints of the current state, the IMU sensors of the last
  // mj_forward (mj_step computes them before it integrates: call forward() first for sensors of
  // this very instant), tau_est the motor torques applied in the last step.
  robot::SensorData sense() const;
  void forward();                           // mj_forward: sensors and contacts of the current state
  void apply(const robot::Joints& torque);  // motor commands (the model clamps at ctrlrange too)
  void step();                              // one physics step (the model's timestep)

  double time() const;
  double timestep() const;
  robot::Joints torque_limit() const;  // the motors' ctrlrange (the robot model's torque limits)
  BaseState base() const;              // ground truth
  CentroidalState centroidal() const;  // ground truth
  ContactState contacts() const;
  std::string part_of_geom(int geom) const;  // a robot geom's part: "body" or "FR leg"
  bool body_touches_ground() const { return contacts().body_on_terrain; }
  int feet_on_ground() const { return contacts().feet_on_ground; }  // on any terrain geom
  // Feet standing on a top face (contact normal within 45° of vertical) of a non-obstacle terrain
  // geom whose surface is at the planner's ground height `ground` (surface = ground − foot
  // radius), within tolerance.
  int feet_on_surface(double ground, double tolerance = 0.02) const;

  const mjModel* model() const { return m_; }
  mjData* data() const { return d_; }

 private:
  mjModel* m_ = nullptr;
  mjData* d_ = nullptr;
  void init();
  int trunk_geom_ = -1, trunk_body_ = -1;
  std::array<int, 4> foot_geom_{};
  std::vector<char> terrain_geom_, obstacle_geom_;
  std::vector<int> geom_leg_;  // leg index of a robot geom, -1 for the trunk and the world
  std::array<int, robot::kJoints> qpos_adr_{}, qvel_adr_{};
  int quat_sensor_adr_ = -1, gyro_sensor_adr_ = -1;
  int accel_sensor_adr_ = -1;  // -1: the model has no accelerometer (accel reads 0)
};

}  // namespace dlc::sim
