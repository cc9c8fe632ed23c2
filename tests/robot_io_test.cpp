// RobotIO (dlc_robot/robot_io.hpp): the motor side's law and watchdog, the loopback double driven
// by the same stand-up code as the simulator, and backends by name.
#include "dlc_robot/robot_io.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>

#include "dlc_robot/loopback_robot_io.hpp"
#include "dlc_robot/sim_robot_io.hpp"
#include "robot_io_support.hpp"
#include "test_support.hpp"

using namespace dlc::robot;

TEST_CASE("the motor law is PD plus feed-forward, clamped at the torque limit", "[robot_io]") {
  Joints limit;
  limit.fill(10.0);
  MotorCommand c;
  c.q_des.fill(1.0);
  c.qd_des.fill(0.5);
  c.kp.fill(4.0);
  c.kd.fill(2.0);
  c.tau_ff.fill(0.25);
  Joints q{}, qd{};
  q[1] = 0.5;
  qd[2] = 1.5;
  q[3] = -10;  // saturates
  const Joints tau = motor_torque(c, q, qd, limit);
  CHECK(tau[0] == Approx(4.0 * 1.0 + 2.0 * 0.5 + 0.25));
  CHECK(tau[1] == Approx(4.0 * 0.5 + 2.0 * 0.5 + 0.25));
  CHECK(tau[2] == Approx(4.0 * 1.0 + 2.0 * -1.0 + 0.25));
  CHECK(tau[3] == 10.0);
  const Joints tau_ff = motor_torque(torque_command(Joints{}), q, qd, limit);
  for (const double t : tau_ff) CHECK(t == 0.0);
  qd.fill(100.0);
  const Joints damp = fallback_torque(qd, limit);
  for (const double t : damp) CHECK(t == -10.0);
  qd.fill(2.0);
  CHECK(fallback_torque(qd, limit)[0] == Approx(-kFallbackDampingKd * 2.0));
}

TEST_CASE("the motor side damps when commands stop for 50 ms", "[robot_io]") {
  Joints limit;
  limit.fill(20.0);
  MotorSide motor(limit);
  Joints q{}, qd{};
  qd.fill(1.0);
  CHECK_FALSE(motor.active(0.0));  // no command yet: damping
  CHECK(motor.torque(0.0, q, qd)[0] == Approx(-kFallbackDampingKd));
  motor.command(torque_command(Joints{5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5, 5}), 1.0);
  CHECK(motor.torque(1.0, q, qd)[0] == Approx(5.0));
  CHECK(motor.torque(1.0 + 0.049, q, qd)[0] == Approx(5.0));
  CHECK_FALSE(motor.active(1.0 + kCommandTimeout));
  CHECK(motor.torque(1.0 + 0.051, q, qd)[0] == Approx(-kFallbackDampingKd));
}

TEST_CASE("commands with a non-finite value or a bad gain are refused", "[robot_io]") {
  MotorCommand c;
  CHECK(check_command(c).empty());
  c.kp[4] = -1;
  CHECK(check_command(c).find("FL hip") != std::string::npos);
  c.kp[4] = 0;
  c.tau_ff[11] = std::numeric_limits<double>::quiet_NaN();
  CHECK(check_command(c).find("HL knee") != std::string::npos);
  LoopbackRobotIO io;
  CHECK_FALSE(io.write(c));
  CHECK(io.commands().empty());
  CHECK(io.stats().send_errors == 1);
}

TEST_CASE("the loopback double stands up with the simulator's stand-up code", "[robot_io]") {
  const dlc::RobotModel& model = dlc_test::context().model;
  LoopbackRobotIO io;
  const Joints stand = dlc_test::stand_pose(model);
  const dlc_test::StandUpResult r = dlc_test::stand_up(io, stand, 1.0, 1.0, 60, 1.5);
  REQUIRE(r.error.empty());
  CHECK(r.periods == 1000);  // 2 s of robot time at 2 ms
  CHECK(r.first.time == 0.0);
  CHECK(r.last.time == Approx(2.0));
  for (int i = 0; i < kJoints; ++i) {
    CHECK(r.first.q[i] == LoopbackParameters{}.start_q[i]);
    CHECK(r.last.q[i] == Approx(stand[i]).margin(0.01));  // no gravity: the PD reaches it
  }
  CHECK(r.last.accel[2] == Approx(9.81));
  REQUIRE(io.commands().size() == 1000);
  CHECK(io.commands().front().time == 0.0);
  CHECK(io.commands().back().command.kp[0] == 60);
  CHECK(io.stats().samples == 1001);
  CHECK_FALSE(io.motors_damping());
  // A stalled loop: the watchdog takes over after 50 ms and the joints only damp.
  io.advance(0.06);
  CHECK(io.motors_damping());
}

TEST_CASE("RobotIO backends are opened by name", "[robot_io]") {
  std::string error;
  CHECK(open_robot_io("loopback", &error) != nullptr);
  CHECK(error.empty());
  const auto sim = open_robot_io("sim:127.0.0.1:7799", &error);  // no server needed to open
  REQUIRE(sim != nullptr);
  CHECK(sim->describe() == "sim 127.0.0.1:7799");
  for (const char* bad : {"sim:127.0.0.1:0", "sim:127.0.0.1", "sim::7700", "sim:h:70000",
                          "sim:h:+77", "sim:h:0x10", "real:1", ""}) {
    INFO(bad);
    CHECK(open_robot_io(bad, &error) == nullptr);
    CHECK_FALSE(error.empty());
  }
  std::string host;
  std::uint16_t port = 0;
  REQUIRE(parse_sim_address("[::1]:7700", &host, &port));
  CHECK(host == "::1");
  CHECK(port == 7700);
}
