// `dlc_sim serve` end to end: the simulated robot as a separate process behind the low-level
// protocol, driven over loopback UDP through SimRobotIO, as the robot program will drive it.
#ifdef DLC_HAVE_SIM
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <vector>

#include "dlc_robot/lowlevel_protocol.hpp"
#include "dlc_robot/sim_robot_io.hpp"
#include "listening_process.hpp"
#include "robot_io_support.hpp"
#include "test_support.hpp"

using namespace dlc::robot;
using Catch::Matchers::Contains;

namespace {

// dlc_sim serve as a child process on a free loopback port (--port 0; the port is read from its
// first line). Killed when the object dies, unless stopped before.
class ServeProcess : public dlc_test::ListeningProcess {
 public:
  ServeProcess(const dlc_test::TempDir& dir, std::vector<std::string> args)
      : ListeningProcess(dir, "serve", "dlc_sim", with_serve(dir, std::move(args))) {}

 private:
  static std::vector<std::string> with_serve(const dlc_test::TempDir& dir,
                                             std::vector<std::string> args) {
    std::vector<std::string> a{"serve", "--port", "0", "--out", dir.file("serve")};
    a.insert(a.end(), args.begin(), args.end());
    return a;
  }
};

nlohmann::json truth(const dlc_test::TempDir& dir) {
  return nlohmann::json::parse(dlc_test::read_text(dir.file("serve/truth.json")));
}

double norm4(const std::array<double, 4>& q) {
  return std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
}

}  // namespace

TEST_CASE("dlc_sim serve --lockstep: the robot stands up from lying over SimRobotIO",
          "[sim][udp]") {
  dlc_test::TempDir dir("serve_standup");
  ServeProcess server(dir, {"--lockstep", "--seed", "3"});
  SimRobotIO io("127.0.0.1", server.port());
  REQUIRE(io.ok());
  const Joints stand = dlc_test::stand_pose(dlc_test::context().model);
  const auto t0 = std::chrono::steady_clock::now();
  // Fold → stand over 1 s, kp 60, kd 1.5, then hold 1 s: the test's own simple PD interpolation.
  const dlc_test::StandUpResult r = dlc_test::stand_up(io, stand, 1.0, 1.0, 60, 1.5);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  INFO(r.error << "\n" << server.err());
  REQUIRE(r.error.empty());
  WARN("lock-step stand-up: 2 s of robot time in " << wall << " s of wall clock");
  CHECK(io.lockstep());
  // Lying at the start: level, belly down, the accelerometer reading gravity's reaction.
  CHECK(r.first.time == 0.0);
  CHECK(std::abs(r.first.rpy[0]) < 0.05);
  CHECK(std::abs(r.first.rpy[1]) < 0.05);
  CHECK(r.first.accel[2] == Approx(9.81).margin(0.05));
  CHECK(norm4(r.first.quat) == Approx(1.0));
  CHECK(r.first.q[2] > 2.5);  // knees folded
  // Standing at the end, at rest, on the stand pose.
  CHECK(r.periods == 1000);
  CHECK(r.last.time == Approx(2.0));
  CHECK(r.last.accel[2] == Approx(9.81).margin(0.1));
  for (int i = 0; i < kJoints; ++i)
    if (i % 3 != 0) CHECK(r.last.q[i] == Approx(stand[i]).margin(0.1));
  CHECK(io.stats().read_timeouts == 0);
  CHECK(io.stats().malformed == 0);

  REQUIRE(server.terminate() == 0);
  const nlohmann::json j = truth(dir);
  INFO(j.dump(1));
  CHECK(j.at("resets") == 0);
  CHECK(j.at("final").at("standing") == true);
  CHECK(j.at("final").at("base_pos").at(2).get<double>() > 0.2);
  for (const auto& td : j.at("touchdowns")) CHECK(td.at("landed") == true);
  const auto& timing = j.at("timing");
  CHECK(timing.at("mode") == "lockstep");
  CHECK(timing.at("stopped_by") == "SIGTERM");
  CHECK(timing.at("commands_received") == 1000);
  CHECK(timing.at("control_ticks") == 1000);
  CHECK(timing.at("physics_steps") == 2000);
  CHECK(timing.at("commands_late") == 0);
  CHECK(timing.at("malformed_datagrams") == 0);
  CHECK_THAT(server.out(), Contains("final            standing"));
}

TEST_CASE("dlc_sim serve: without commands the robot stays lying and the sim keeps serving",
          "[sim][udp]") {
  dlc_test::TempDir dir("serve_idle");
  ServeProcess server(dir, {});
  SimRobotIO io("127.0.0.1", server.port());
  SensorData s;
  REQUIRE(io.read(&s, 5.0) == ReadStatus::ok);
  const SensorData first = s;
  // Real time: a sample every 2 ms of simulated time, paced by the wall clock.
  const auto t0 = std::chrono::steady_clock::now();
  int samples = 0;
  while (std::chrono::steady_clock::now() - t0 < std::chrono::milliseconds(1000)) {
    REQUIRE(io.read(&s, 1.0) == ReadStatus::ok);
    ++samples;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  CHECK_FALSE(io.lockstep());
  CHECK(io.motors_damping());
  CHECK(s.time - first.time == Approx(wall).margin(0.3));  // about real time, on a busy machine
  CHECK(samples > 100);
  CHECK(samples <= 520);
  for (int i = 0; i < kJoints; ++i) CHECK(s.q[i] == Approx(first.q[i]).margin(0.01));
  CHECK(std::abs(s.rpy[1]) < 0.05);
  CHECK(s.accel[2] == Approx(9.81).margin(0.05));
  CHECK(server.alive());

  REQUIRE(server.terminate() == 0);
  const nlohmann::json j = truth(dir);
  INFO(j.dump(1));
  CHECK(j.at("final").at("standing") == false);
  CHECK(j.at("final").at("base_pos").at(2).get<double>() < 0.06);  // trunk on the floor
  CHECK(j.at("touchdowns").empty());
  CHECK(j.at("resets") == 0);
  CHECK(j.at("timing").at("mode") == "realtime");
  CHECK(j.at("timing").at("commands_received") == 0);
  CHECK(j.at("timing").at("sensors_sent").get<int>() >= samples);
}

TEST_CASE("dlc_sim serve in real time: the motors damp 50 ms after the last command",
          "[sim][udp]") {
  dlc_test::TempDir dir("serve_watchdog");
  ServeProcess server(dir, {});
  SimRobotIO io("127.0.0.1", server.port());
  SensorData s;
  REQUIRE(io.read(&s, 5.0) == ReadStatus::ok);
  CHECK(io.motors_damping());  // before any command
  // 0.3 s of commands holding the lying pose, one per sample, as a control loop sends them.
  MotorCommand hold;
  hold.q_des = s.q;
  hold.kp.fill(20);
  hold.kd.fill(1);
  const double t_first = s.time;
  std::unique_ptr<SimRobotIO> second;
  while (s.time - t_first < 0.3) {
    REQUIRE(io.write(hold));
    REQUIRE(io.read(&s, 1.0) == ReadStatus::ok);
    // A second program says hello while the first drives the motors: it gets nothing.
    if (!second && s.time - t_first > 0.1)
      second = std::make_unique<SimRobotIO>("127.0.0.1", server.port());
  }
  CHECK_FALSE(io.motors_damping());
  SensorData s2;
  REQUIRE(second);
  CHECK(second->read(&s2, 0.0) == ReadStatus::timeout);
  // The loop stops: the robot side's watchdog takes over 50 ms of robot time later.
  const double t_last = s.time;
  double t_damping = -1;
  while (s.time - t_last < 0.2 && io.read(&s, 1.0) == ReadStatus::ok)
    if (t_damping < 0 && io.motors_damping()) t_damping = s.time;
  REQUIRE(t_damping > 0);
  CHECK(t_damping - t_last == Approx(kCommandTimeout).margin(0.01));
  // Now nothing drives the motors: the second program's (repeated) hello makes it the client.
  REQUIRE(second->read(&s2, 2.0) == ReadStatus::ok);
  CHECK(s2.time > t_damping);
  REQUIRE(server.terminate() == 0);
  const nlohmann::json j = truth(dir);
  INFO(j.dump(1));
  const auto& timing = j.at("timing");
  CHECK(timing.at("watchdog_timeouts") == 1);
  CHECK(timing.at("commands_received").get<int>() >= 100);
  // One command per tick while driven, on a busy machine a few late or missing.
  CHECK(timing.at("ticks_without_command").get<int>() <=
        timing.at("commands_received").get<int>() / 2 + 25);
  CHECK(j.at("final").at("standing") == false);
}

TEST_CASE("dlc_sim serve stops by itself after --exit-after-idle", "[sim][udp]") {
  dlc_test::TempDir dir("serve_exit_idle");
  ServeProcess server(dir, {"--exit-after-idle", "0.3"});
  CHECK(server.wait(10) == 0);
  const nlohmann::json j = truth(dir);
  CHECK(j.at("timing").at("stopped_by") == "0.3 s without a command");
  CHECK(j.at("final").at("standing") == false);
}

TEST_CASE("dlc_sim serve counts and drops malformed datagrams and keeps serving", "[sim][udp]") {
  dlc_test::TempDir dir("serve_malformed");
  ServeProcess server(dir, {"--lockstep"});
  {
    const int fd = ::socket(AF_INET, SOCK_DGRAM, 0);
    REQUIRE(fd >= 0);
    sockaddr_in to{};
    to.sin_family = AF_INET;
    to.sin_port = htons(server.port());
    to.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    lowlevel::Buffer buf;
    lowlevel::CommandMessage bad;
    bad.command.kp[0] = -5;  // encoded as is: refused by the server's decoder
    const std::size_t n = lowlevel::encode_command(bad, &buf);
    const std::vector<std::vector<std::uint8_t>> garbage{
        {},
        {1, 2, 3},
        std::vector<std::uint8_t>(600, 0xAB),
        std::vector<std::uint8_t>(buf.begin(), buf.begin() + static_cast<long>(n))};
    for (const auto& g : garbage)
      ::sendto(fd, g.data(), g.size(), 0, reinterpret_cast<const sockaddr*>(&to), sizeof to);
    ::close(fd);
  }
  SimRobotIO io("127.0.0.1", server.port());
  SensorData s;
  REQUIRE(io.read(&s, 5.0) == ReadStatus::ok);  // still serving
  CHECK(s.time == 0.0);                         // and none of them advanced the robot
  REQUIRE(io.write(damping_command(1.0)));
  REQUIRE(io.read(&s, 5.0) == ReadStatus::ok);
  CHECK(s.time == Approx(0.002));
  REQUIRE(server.terminate() == 0);
  const nlohmann::json j = truth(dir);
  INFO(j.dump(1));
  CHECK(j.at("timing").at("malformed_datagrams") == 4);
  CHECK(j.at("timing").at("malformed_by_reason").at("gain out of range") == 1);
  CHECK(j.at("timing").at("commands_received") == 1);
}

TEST_CASE("dlc_sim serve --lockstep is deterministic given the seed, noise and latency included",
          "[sim][udp]") {
  auto run = [](const std::string& seed) {
    dlc_test::TempDir dir("serve_seed");
    ServeProcess server(dir, {"--lockstep", "--seed", seed, "--imu-noise", "0.01,0.005,0.1",
                              "--encoder-noise", "0.001,0.01", "--sensor-latency-ms", "10"});
    SimRobotIO io("127.0.0.1", server.port());
    std::vector<SensorData> got;
    SensorData s;
    REQUIRE(io.read(&s, 5.0) == ReadStatus::ok);
    got.push_back(s);
    const Joints stand = dlc_test::stand_pose(dlc_test::context().model);
    for (int k = 0; k < 100; ++k) {
      MotorCommand c;
      c.q_des = stand;
      c.kp.fill(20);
      c.kd.fill(1);
      REQUIRE(io.write(c));
      REQUIRE(io.read(&s, 5.0) == ReadStatus::ok);
      got.push_back(s);
    }
    CHECK(server.terminate() == 0);
    return got;
  };
  const std::vector<SensorData> a = run("7"), b = run("7"), c = run("8");
  REQUIRE(a.size() == 101);
  REQUIRE(b.size() == 101);
  bool same = true, differs = false;
  for (std::size_t k = 0; k < a.size(); ++k) {
    same = same && a[k].q == b[k].q && a[k].gyro == b[k].gyro && a[k].accel == b[k].accel &&
           a[k].quat == b[k].quat && a[k].time == b[k].time;
    differs = differs || a[k].q != c[k].q;
  }
  CHECK(same);
  CHECK(differs);
  // 10 ms late: the first 5 samples after the start are still the resting start's.
  for (int k = 0; k <= 5; ++k) CHECK(a[k].time == 0.0);
  CHECK(a[6].time == Approx(0.002));
  CHECK(a[100].time == Approx(0.190));
}
#endif
