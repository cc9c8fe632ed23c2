#include "dlc_robot/robot_io.hpp"

#include <algorithm>
#include <cmath>

#include "dlc_robot/loopback_robot_io.hpp"
#include "dlc_robot/sim_robot_io.hpp"
#include "dlc_types/legs.hpp"

namespace dlc::robot {

MotorCommand torque_command(const Joints& tau) {
  MotorCommand c;
  c.tau_ff = tau;
  return c;
}

MotorCommand damping_command(double kd) {
  MotorCommand c;
  c.kd.fill(kd);
  return c;
}

Joints motor_torque(const MotorCommand& c, const Joints& q, const Joints& qd, const Joints& limit) {
  Joints tau{};
  for (int i = 0; i < kJoints; ++i) {
    const double t = c.kp[i] * (c.q_des[i] - q[i]) + c.kd[i] * (c.qd_des[i] - qd[i]) + c.tau_ff[i];
    tau[i] = std::clamp(std::isfinite(t) ? t : 0.0, -limit[i], limit[i]);
  }
  return tau;
}

Joints fallback_torque(const Joints& qd, const Joints& limit) {
  return motor_torque(damping_command(kFallbackDampingKd), Joints{}, qd, limit);
}

const char* to_string(ReadStatus s) {
  switch (s) {
    case ReadStatus::ok:
      return "ok";
    case ReadStatus::timeout:
      return "timeout";
    case ReadStatus::error:
      return "error";
  }
  return "?";
}

std::string check_command(const MotorCommand& c) {
  for (int i = 0; i < kJoints; ++i) {
    const std::string joint = types::joint_name(i);
    for (const double v : {c.q_des[i], c.qd_des[i], c.kp[i], c.kd[i], c.tau_ff[i]})
      if (!std::isfinite(v)) return "non-finite command on " + joint;
    if (c.kp[i] < 0 || c.kp[i] > kMaxGain || c.kd[i] < 0 || c.kd[i] > kMaxGain)
      return "gain outside [0, 10000] on " + joint;
  }
  return "";
}

std::unique_ptr<RobotIO> open_robot_io(const std::string& spec, std::string* error) {
  std::string err;
  std::unique_ptr<RobotIO> io;
  if (spec == "loopback") {
    io = std::make_unique<LoopbackRobotIO>();
  } else if (spec.rfind("sim:", 0) == 0) {
    std::string host;
    std::uint16_t port = 0;
    if (!parse_sim_address(spec.substr(4), &host, &port)) {
      err = "robot '" + spec + "': expected sim:HOST:PORT with a port in 1..65535";
    } else {
      auto sim = std::make_unique<SimRobotIO>(host, port);
      if (!sim->ok())
        err = "robot '" + spec + "': " + sim->error();
      else
        io = std::move(sim);
    }
  } else {
    err = "robot '" + spec + "': expected sim:HOST:PORT or loopback";
  }
  if (error) *error = err;
  return io;
}

}  // namespace dlc::robot
