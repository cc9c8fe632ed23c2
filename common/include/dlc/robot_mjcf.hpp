#pragma once
// The MuJoCo model (MJCF) of a robot description: the simulator's robot is generated from the
// same file the planner loads, so masses, CoMs, inertias, geometry and limits cannot drift apart.
#include <string>

#include "dlc/robot_model.hpp"

namespace dlc {

// The <mujoco> robot model: trunk with a free joint, each leg's abad, thigh and shank bodies with
// their inertials (published links with the rotors they carry), the joints (planning ranges,
// unlimited: the robot has no stops), the rotors' armature, motors with the torque limits, IMU
// (orientation, gyro, accelerometer).
std::string robot_mjcf(const RobotModel& model);

}  // namespace dlc
