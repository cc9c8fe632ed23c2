#pragma once
// LoopbackRobotIO: an in-process fake robot behind the RobotIO interface, for tests of code that
// drives a robot, and the worked example of a backend (docs/robot-io.md: what a lab writes for its
// own robot). Each joint is a lone inertia driven by the motor side's law (MotorSide: PD +
// feed-forward, clamped at the torque limits, damping after kCommandTimeout without a command):
// no gravity, no contacts, the trunk level and at rest (the IMU reads +9.81 up). Its clock is
// virtual: every read() after the first advances it by one control period, so a test runs as fast
// as the computer allows and is deterministic. It records every command it was given.
#include <vector>

#include "dlc_robot/robot_io.hpp"

namespace dlc::robot {

struct LoopbackParameters {
  Joints start_q{0, -1.4, 2.7, 0, -1.4, 2.7, 0, -1.4, 2.7, 0, -1.4, 2.7};  // rad: legs folded
  Joints torque_limit{17, 17, 26, 17, 17, 26, 17, 17, 26, 17, 17, 26};     // N·m (Mini Cheetah)
  double joint_inertia = 0.02;  // kg·m² per joint (link and reflected rotor)
  double joint_damping = 0.01;  // N·m·s/rad of friction
  int substeps = 4;             // motor-law steps per control period
};

struct RecordedCommand {
  double time = 0;  // the fake robot's clock when the command was written
  MotorCommand command;
};

class LoopbackRobotIO : public RobotIO {
 public:
  explicit LoopbackRobotIO(LoopbackParameters params = {});

  ReadStatus read(SensorData* out, double timeout_s = 0.1) override;
  bool write(const MotorCommand& command) override;
  RobotIOStats stats() const override { return stats_; }
  std::string describe() const override { return "loopback"; }

  const std::vector<RecordedCommand>& commands() const { return commands_; }
  double time() const { return time_; }
  const Joints& q() const { return q_; }
  bool motors_damping() const { return !motor_.active(time_); }
  // Skips the clock ahead by dt with the motors running (a stalled control loop, for the watchdog).
  void advance(double dt);

 private:
  LoopbackParameters params_;
  MotorSide motor_;
  double time_ = 0;
  bool started_ = false;
  Joints q_{}, qd_{}, tau_{};
  std::vector<RecordedCommand> commands_;
  RobotIOStats stats_;
};

}  // namespace dlc::robot
