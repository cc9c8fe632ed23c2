#pragma once
// `dlc_sim serve`: the simulated Mini Cheetah as a robot behind the low-level protocol
// (docs/lowlevel-protocol.md), for a robot program that uses dlc::robot::SimRobotIO. The robot
// starts lying on the floor, its motors damping only, and does what the commands make it do:
// the motor model applies the newest command's PD + feed-forward law at every physics step,
// clamped at the robot model's torque limits, and falls back to damping 50 ms after the last
// command. Sensors (encoders, IMU, motor torques) go to the client every control period (2 ms of
// simulated time), optionally noisy (seeded) and late. At the end DIR/truth.json holds the ground
// truth (touchdowns, landed, standing) and a timing summary.
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>

#include "dlc_robot/controller.hpp"
#include "dlc_robot/lowlevel_protocol.hpp"
#include "dlc_robot/robot_io.hpp"
#include "dlc_sim/ground_truth.hpp"
#include "dlc_sim/mujoco_robot.hpp"

namespace dlc::sim {

// Standard deviations of zero-mean Gaussian noise added to each sample (0: none).
struct SensorNoise {
  double gyro = 0;        // rad/s per axis
  double attitude = 0;    // rad per axis (a small rotation of the IMU's quaternion; rpy follows)
  double accel = 0;       // m/s² per axis
  double encoder_q = 0;   // rad per joint
  double encoder_qd = 0;  // rad/s per joint
  bool any() const {
    return gyro > 0 || attitude > 0 || accel > 0 || encoder_q > 0 || encoder_qd > 0;
  }
};

struct ServeOptions {
  std::string bind = "127.0.0.1";  // loopback: the protocol has no authentication
  std::uint16_t port = 0;          // 0: any free port (printed)
  std::string out_dir;             // truth.json is written here
  bool lockstep = false;           // one control period per command received (else real time)
  std::uint64_t seed = 1;
  std::string scene;           // empty: library_data/sim/scene_floor.xml
  double exit_after_idle = 0;  // s of wall clock without a command before it stops (0: never)
  double sensor_latency = 0;   // s the sensors are delivered late (whole physics steps, 1 ms)
  SensorNoise noise;
  double settle_time = 2.0;  // s the robot lies passive before serving (not in the clock)
};

// The pose the robot is dropped in, legs folded (rad, leg order FR FL HR HL); it settles from
// there onto its belly (ServedRobot's constructor).
robot::Joints lying_joints();

// The simulated robot of serve, without the network: its motor model, sensors and ground truth.
class ServedRobot {
 public:
  explicit ServedRobot(const ServeOptions& options);  // throws std::runtime_error (bad scene)

  // One control period: its physics steps, each with the motor model and the ground truth.
  void advance();
  void command(const robot::MotorCommand& c);  // from now on (until the watchdog)
  // The sample the client gets now: the newest measured at least sensor_latency ago.
  robot::SensorData sample() const;
  // The ground truth of that sample's instant (the truth datagram sent with it).
  BaseState sample_truth() const;
  bool motors_damping() const { return !motor_.active(sim_->time()); }

  double time() const { return sim_->time(); }
  std::uint64_t ticks() const { return ticks_; }
  std::uint64_t physics_steps() const { return steps_; }
  std::uint64_t watchdog_timeouts() const { return timeouts_; }
  MujocoRobot& sim() { return *sim_; }
  const GroundTruth& truth() const { return truth_; }
  void finish() { truth_.finish(sim_->time(), sim_->base(), sim_->contacts()); }
  // The ground-truth part of truth.json, with "at_last_command": the robot when the newest
  // command came (null before any).
  nlohmann::ordered_json truth_json() const;

 private:
  robot::SensorData measure();  // this instant, with the noise
  ServeOptions opt_;
  std::unique_ptr<MujocoRobot> sim_;
  robot::MotorSide motor_;
  GroundTruth truth_;
  int steps_per_tick_ = 2;
  std::uint64_t ticks_ = 0, steps_ = 0, timeouts_ = 0;
  bool was_active_ = false;
  struct Rng;
  std::shared_ptr<Rng> rng_;
  struct Measured {
    robot::SensorData data;
    BaseState truth;
  };
  Measured measure_now();
  std::vector<Measured> history_;  // ring of the last physics steps' samples (latency)
  std::size_t latency_steps_ = 0;
  struct Snapshot {
    double t = 0;
    bool standing = false;
    BaseState base;
  };
  Snapshot last_command_;  // when the newest command came
  bool has_command_ = false;
};

// Serves until SIGTERM or SIGINT (or exit_after_idle), then writes out_dir/truth.json. Prints
// the address it listens on first (one line, flushed), and a summary at the end. Returns the
// exit code: 0 stopped normally, 1 a socket or simulator error (message on err).
int serve(const ServeOptions& options, std::ostream& out, std::ostream& err);

}  // namespace dlc::sim
