#include "dlc_robot/loopback_robot_io.hpp"

#include <algorithm>
#include <cmath>

namespace dlc::robot {

LoopbackRobotIO::LoopbackRobotIO(LoopbackParameters params)
    : params_(params), motor_(params.torque_limit), q_(params.start_q) {}

void LoopbackRobotIO::advance(double dt) {
  if (!(dt > 0) || dt > 3600) return;  // NaN, negative or absurd: nothing happens
  // Semi-implicit Euler of I·q̈ = τ_motor − b·q̇ per joint, the motor law re-evaluated every substep
  // (the motor side runs faster than the control loop).
  const int n = std::max(1, static_cast<int>(std::lround(params_.substeps * dt / kControlPeriod)));
  const double h = dt / n;
  for (int k = 0; k < n; ++k) {
    tau_ = motor_.torque(time_, q_, qd_);
    for (int i = 0; i < kJoints; ++i) {
      qd_[i] += h * (tau_[i] - params_.joint_damping * qd_[i]) / params_.joint_inertia;
      q_[i] += h * qd_[i];
    }
    time_ += h;
  }
}

ReadStatus LoopbackRobotIO::read(SensorData* out, double /*timeout_s*/) {
  // A real robot's read(): wait for the driver's next sample (its SPI or EtherCAT cycle), then
  // convert it into SensorData: units (rad, rad/s, N·m, m/s²), this leg and joint order and these
  // joint signs, the IMU's axes turned into the trunk frame (x forward, y left, z up).
  if (started_) advance(kControlPeriod);
  started_ = true;
  SensorData s;
  s.time = time_;
  s.q = q_;
  s.qd = qd_;
  s.tau_est = tau_;
  s.quat = {1, 0, 0, 0};
  s.rpy = {0, 0, 0};
  s.gyro = {0, 0, 0};
  s.accel = {0, 0, 9.81};
  *out = s;
  ++stats_.samples;
  return ReadStatus::ok;
}

bool LoopbackRobotIO::write(const MotorCommand& command) {
  // A real robot's write(): refuse what the motors must not get, convert the command into the
  // driver's message (the same law tau = kp·(q_des − q) + kd·(qd_des − qd) + tau_ff runs on the
  // motor boards) and hand it over without blocking.
  if (!check_command(command).empty()) {
    ++stats_.send_errors;
    return false;
  }
  motor_.command(command, time_);
  commands_.push_back({time_, command});
  ++stats_.commands;
  return true;
}

}  // namespace dlc::robot
