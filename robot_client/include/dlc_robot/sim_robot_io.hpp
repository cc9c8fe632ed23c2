#pragma once
// SimRobotIO: RobotIO over the low-level protocol (lowlevel_protocol.hpp,
// docs/lowlevel-protocol.md) to the simulated robot of `dlc_sim serve --port PORT`, on the same
// computer. POSIX UDP sockets, no other dependency.
#include <cstdint>
#include <string>

#include "dlc_robot/lowlevel_protocol.hpp"
#include "dlc_robot/robot_io.hpp"

namespace dlc::robot {

// "HOST:PORT" (the part after "sim:"): false when there is no host or the port is not a plain
// decimal number in 1..65535.
bool parse_sim_address(const std::string& text, std::string* host, std::uint16_t* port);

class SimRobotIO : public RobotIO {
 public:
  // Opens a UDP socket connected to host:port (only that address's datagrams are read) and sends
  // a hello, so the robot side starts sending its sensors here. ok() is false, with error(), when
  // the address does not resolve or the socket cannot be made.
  SimRobotIO(const std::string& host, std::uint16_t port);
  ~SimRobotIO() override;

  bool ok() const { return fd_ >= 0; }
  const std::string& error() const { return error_; }

  // As RobotIO::read(); a sample is new when its control tick is later than the last one
  // returned (so one robot-side process per SimRobotIO: a restarted one counts from 0 again).
  // While it waits, it repeats the hello every kHelloRepeat (a robot side started after this
  // object, or a lost datagram, then still finds the client).
  ReadStatus read(SensorData* out, double timeout_s = 0.1) override;
  // Sends the command, acknowledging the newest sample read (the robot side counts commands that
  // answer an older one as late).
  bool write(const MotorCommand& command) override;
  RobotIOStats stats() const override;
  std::string describe() const override;

  bool hello();  // sends a hello now
  // Of the newest sample returned by read(): its protocol fields.
  const lowlevel::SensorsMessage& last_message() const { return last_; }
  bool motors_damping() const { return last_.flags & lowlevel::kFlagDamping; }
  bool lockstep() const { return last_.flags & lowlevel::kFlagLockstep; }
  const lowlevel::Counters& counters() const { return counters_; }
  // The simulator's ground truth of the newest sample's instant (false when it sent none for
  // that tick). For judging an estimator only: a controller must not read it (a real robot has
  // no such thing).
  bool ground_truth(lowlevel::TruthMessage* out) const;

  static constexpr double kHelloRepeat = 0.05;  // s

 private:
  int fd_ = -1;
  std::string error_, address_;
  std::uint32_t tx_seq_ = 0;
  bool have_sample_ = false;
  lowlevel::SensorsMessage last_;
  lowlevel::TruthMessage truth_;
  bool have_truth_ = false;
  lowlevel::Counters counters_;
  RobotIOStats stats_;
};

}  // namespace dlc::robot
