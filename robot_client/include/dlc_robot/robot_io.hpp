#pragma once
// RobotIO: the robot program's one door to the hardware. A control loop reads the sensors and
// writes the motor command once per control period; what is behind the door is a backend: the
// MuJoCo robot of `dlc_sim serve` over loopback UDP (SimRobotIO, sim_robot_io.hpp), an in-process
// fake for tests (LoopbackRobotIO, loopback_robot_io.hpp), or a lab's own driver of its robot
// (docs/robot-io.md says what to write). No Eigen, no MuJoCo, no planner.
//
// Timing contract
//  * One control thread owns the RobotIO and calls, every control period (kControlPeriod, 2 ms,
//    500 Hz): read() → compute → write(). Nothing of a RobotIO is thread-safe.
//  * read() blocks until a sensor sample newer than the one it returned last is there (at most
//    timeout_s of wall clock), so it paces the loop: the robot side produces one sample per
//    control period (the real robot's SPI cycle, the simulator's control tick). When several
//    samples came in since the last read(), the newest is returned and the older ones counted as
//    skipped (a loop that falls behind catches up instead of lagging).
//  * write() sends one command and does not block. The motor side (the Mini Cheetah's motor boards,
//    or the simulator's motor model at its physics rate) applies the newest command it received at
//    every one of its own steps, with the measured q and qd of that step:
//        tau = clamp(kp·(q_des − q) + kd·(qd_des − qd) + tau_ff, ±torque limit)   (motor_torque())
//  * Watchdog: when no command came for kCommandTimeout (50 ms), the motor side falls back to pure
//    damping, tau = −kFallbackDampingKd·qd (fallback_torque()), until the next command. A robot
//    that has not received any command yet is in the same damping. A program that stops (or
//    crashes) therefore leaves the robot sinking softly, not holding its last torque.
//  * SensorData::time is the robot's clock (the simulator's time), not the computer's: use it, not
//    the wall clock, for the controller's periods.
#include <cstdint>
#include <memory>
#include <string>

#include "dlc_robot/controller.hpp"

namespace dlc::robot {

constexpr double kControlPeriod = 0.002;    // s: read() + write() at 500 Hz
constexpr double kCommandTimeout = 0.05;    // s without a command before the motors only damp
constexpr double kFallbackDampingKd = 1.5;  // N·m·s/rad of that damping (and before any command)

// One command for the 12 motors, per joint (leg order FR FL HR HL, joints abad hip knee): the
// Mini Cheetah motor boards' command.
struct MotorCommand {
  Joints q_des{}, qd_des{};  // rad, rad/s
  Joints kp{}, kd{};         // N·m/rad, N·m·s/rad; non-negative
  Joints tau_ff{};           // N·m feed-forward
};

// A pure torque command (kp = kd = 0): how the JumpController's output (JointCommand::tau, its own
// PD already in it) goes to the motors.
MotorCommand torque_command(const Joints& tau);
// Pure damping: kd on every joint, no target, no feed-forward.
MotorCommand damping_command(double kd);

// The motor side's law for one command at the measured q, qd, clamped per joint at ±limit.
Joints motor_torque(const MotorCommand& command, const Joints& q, const Joints& qd,
                    const Joints& limit);
// The watchdog's damping (kFallbackDampingKd), clamped at ±limit.
Joints fallback_torque(const Joints& qd, const Joints& limit);

// The motor side's watchdog (used by the simulator and the loopback double; a real robot's motor
// boards have their own): holds the newest command and the robot time it came at, and says what
// torque to apply at a motor step.
class MotorSide {
 public:
  explicit MotorSide(const Joints& torque_limit) : limit_(torque_limit) {}
  void command(const MotorCommand& c, double now) {
    command_ = c;
    last_command_time_ = now;
    has_command_ = true;
  }
  // True while the newest command is younger than kCommandTimeout.
  bool active(double now) const {
    return has_command_ && now - last_command_time_ < kCommandTimeout;
  }
  Joints torque(double now, const Joints& q, const Joints& qd) const {
    return active(now) ? motor_torque(command_, q, qd, limit_) : fallback_torque(qd, limit_);
  }
  const Joints& torque_limit() const { return limit_; }

 private:
  Joints limit_{};
  MotorCommand command_{};
  double last_command_time_ = 0;
  bool has_command_ = false;
};

enum class ReadStatus {
  ok,       // *out holds a new sample
  timeout,  // no new sample within timeout_s (*out unchanged)
  error,    // the backend cannot read (socket error); *out unchanged
};
const char* to_string(ReadStatus s);

// What a backend counted since it was opened.
struct RobotIOStats {
  std::uint64_t samples = 0;          // reads that returned ok
  std::uint64_t skipped_samples = 0;  // samples superseded by a newer one before a read()
  std::uint64_t read_timeouts = 0;    // reads that returned timeout
  std::uint64_t commands = 0;         // writes that were sent
  std::uint64_t send_errors = 0;      // writes that failed
  std::uint64_t malformed = 0;        // datagrams dropped as malformed (network backends)
  std::uint64_t unexpected = 0;       // well-formed datagrams of the wrong type or source
};

class RobotIO {
 public:
  virtual ~RobotIO() = default;
  // The next sensor sample (see the timing contract above). Never throws.
  virtual ReadStatus read(SensorData* out, double timeout_s = 0.1) = 0;
  // Sends one command to the motor side. False when it could not be sent. Never throws. A command
  // with a non-finite value or a negative gain is refused (false) and not sent.
  virtual bool write(const MotorCommand& command) = 0;
  virtual RobotIOStats stats() const = 0;
  virtual std::string describe() const = 0;  // e.g. "sim 127.0.0.1:7700"

  RobotIO() = default;
  RobotIO(const RobotIO&) = delete;
  RobotIO& operator=(const RobotIO&) = delete;
};

// Empty when the command can be sent: every value finite, gains in [0, kMaxGain].
constexpr double kMaxGain = 10000;
std::string check_command(const MotorCommand& command);

// A backend from its name: "sim:HOST:PORT" (SimRobotIO, `dlc_sim serve --port PORT`) or
// "loopback" (LoopbackRobotIO). Null with *error set for anything else or when it cannot open.
std::unique_ptr<RobotIO> open_robot_io(const std::string& spec, std::string* error);

}  // namespace dlc::robot
