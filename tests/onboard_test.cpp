// dlc_onboard: its script parser, state estimator and posture feed-forward (physical facts on
// synthetic sensor data), and whole sessions: dlc_server + dlc_sim serve --lockstep + dlc_onboard
// as three processes over loopback UDP, the robot starting on the floor.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dlc_client/plan_conversion.hpp"
#include "dlc_onboard/jump_script.hpp"
#include "dlc_onboard/posture.hpp"
#include "dlc_onboard/restep.hpp"
#include "dlc_onboard/state_estimator.hpp"
#include "dlc_robot/rotation_math.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "listening_process.hpp"
#include "test_support.hpp"

using namespace dlc::onboard;
using Catch::Matchers::Contains;

namespace {

// The Mini Cheetah's legs as the server sends them and the robot program reads them.
dlc::robot::LegGeometry mini_cheetah_legs() {
  dlc::v1::RobotLimits wire;
  dlc::server::encode_robot(dlc_test::context().model, &wire);
  dlc::robot::RobotDescription robot;
  REQUIRE(dlc::client::read_robot(wire, &robot).empty());
  REQUIRE(robot.complete());
  return robot.geometry;
}

dlc::robot::SensorData standing_sample(double t) {
  dlc::robot::SensorData s;
  s.time = t;
  s.q = all_legs({0.0, -0.8, 1.6});
  s.accel = {0, 0, 9.81};
  return s;
}

}  // namespace

TEST_CASE("A jump script is read, and a bad one is refused with where and why", "[onboard]") {
  const auto jumps = parse_script(
      R"({"jumps": [{"motion": "front_jump", "target": {"x": 0.5}},
                    {"motion": "yaw_spin", "target": {"yaw": 1.57}, "heading": 0.1, "seed": 4}]})",
      "s.json");
  REQUIRE(jumps.size() == 2);
  CHECK(jumps[0].motion == "front_jump");
  CHECK(*jumps[0].target.x == 0.5);
  CHECK_FALSE(jumps[0].target.y);
  CHECK(*jumps[1].target.yaw == 1.57);
  CHECK(*jumps[1].heading == 0.1);
  CHECK(*jumps[1].seed == 4u);

  auto refused = [](const std::string& text) {
    try {
      parse_script(text, "s.json");
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  CHECK_THAT(refused("{"), Contains("s.json: not JSON"));
  CHECK_THAT(refused(R"({"jumps": []})"), Contains("non-empty list"));
  CHECK_THAT(refused(R"({"jumps": [{"target": {"x": 1}}]})"), Contains("jump 1: a jump needs"));
  CHECK_THAT(refused(R"({"jumps": [{"motion": "front_jump", "target": {"q": 1}}]})"),
             Contains("unknown target field \"q\""));
  CHECK_THAT(refused(R"({"jumps": [{"motion": "front_jump", "target": {"x": "far"}}]})"),
             Contains("\"target.x\" must be a number"));
  CHECK_THAT(refused(R"({"jumps": [{"motion": "Front Jump"}]})"), Contains("motion name"));
  CHECK_THAT(refused(R"({"jumps": [{"motion": "front_jump"}], "loop": true})"),
             Contains("unknown key \"loop\""));
  CHECK_FALSE(parse_command_line("  # a comment", "stdin line 1"));
  CHECK(parse_command_line(R"({"motion": "backflip"})", "stdin line 2")->motion == "backflip");
}

TEST_CASE(
    "The weight feed-forward makes the feet push the robot's weight, as the estimator reads "
    "it back from the torques",
    "[onboard]") {
  const dlc::robot::LegGeometry legs = mini_cheetah_legs();
  dlc::robot::SensorData s = standing_sample(0);
  const dlc::robot::Mat3 R = dlc::robot::rotation_math::from_quaternion(s.quat);
  const double weight = 8.25 * 9.81;
  std::array<bool, dlc::robot::kLegs> feet{};
  feet.fill(true);
  s.tau_est = weight_torques(legs, R, s.q, feet, weight);
  StateEstimator est(legs);
  est.reset(s);
  const BodyEstimate& e = est.update(s);
  double total = 0;
  for (int leg = 0; leg < dlc::robot::kLegs; ++leg) {
    CHECK(e.foot_force_z[leg] == Approx(weight / 4).epsilon(1e-9));
    CHECK(e.contact[leg]);
    total += e.foot_force_z[leg];
  }
  CHECK(total == Approx(weight).epsilon(1e-9));
  // Standing: the trunk is the legs' height above the ground, and stays at rest.
  CHECK(e.pos[2] > 0.2);
  CHECK(e.pos[2] < 0.35);
  CHECK(std::hypot(e.vel[0], std::hypot(e.vel[1], e.vel[2])) < 1e-9);
}

TEST_CASE("In flight the estimate is ballistic, and at touchdown the legs take over", "[onboard]") {
  const dlc::robot::LegGeometry legs = mini_cheetah_legs();
  StateEstimator est(legs);
  dlc::robot::SensorData s = standing_sample(0);
  est.reset(s);
  const double z0 = est.estimate().pos[2];
  // Free fall: the accelerometer reads no specific force and the motors push nothing, so no
  // foot is on the ground and the trunk falls at g (legs rigid, so no kinematic velocity).
  s.accel = {0, 0, 0};
  const double dt = 0.002;
  for (int k = 1; k <= 100; ++k) {
    s.time = k * dt;
    est.update(s);
  }
  const BodyEstimate& e = est.estimate();
  CHECK(e.feet_on_ground == 0);
  CHECK(e.vel[2] == Approx(-9.81 * 0.2).epsilon(1e-6));
  CHECK(z0 - e.pos[2] == Approx(0.5 * 9.81 * 0.2 * 0.2).epsilon(1e-3));
  // The ground expected 0.8 m below the feet: no contact even when the legs push hard (a torque
  // spike in the air is not a touchdown).
  s.accel = {0, 0, 9.81};
  std::array<bool, dlc::robot::kLegs> feet{};
  feet.fill(true);
  s.tau_est = weight_torques(legs, e.R, s.q, feet, 8.25 * 9.81);
  est.set_ground(-1.0);
  s.time += dt;
  CHECK(est.update(s).feet_on_ground == 0);
  // On the ground it fell to: contact, and the legs stop the fall within a few samples.
  est.set_ground(est.estimate().pos[2] - z0);
  for (int k = 0; k < 50; ++k) {
    s.time += dt;
    est.update(s);
  }
  CHECK(est.estimate().feet_on_ground == 4);
  CHECK(std::abs(est.estimate().vel[2]) < 0.05);
}

TEST_CASE("A joint ramp starts and ends at rest and reaches its goal", "[onboard]") {
  const Joints from = all_legs({0.0, -1.4, 2.7}), to = all_legs({0.0, -0.8, 1.6});
  const JointRamp ramp(from, to, 1.0, 0.5);
  Joints qd{};
  CHECK(ramp.at(1.0, &qd)[2] == Approx(2.7));
  CHECK(qd[2] == Approx(0.0));
  CHECK(ramp.at(1.25, &qd)[2] == Approx(2.15));
  CHECK(qd[2] < 0);
  CHECK(ramp.at(1.5, &qd)[2] == Approx(1.6));
  CHECK(qd[2] == Approx(0.0).margin(1e-12));
  CHECK(ramp.done(1.5));
  CHECK_FALSE(ramp.done(1.49));
}

TEST_CASE("A leg's inverse kinematics reaches the feet its forward kinematics gives", "[onboard]") {
  const dlc::robot::LegGeometry legs = mini_cheetah_legs();
  for (int leg = 0; leg < dlc::robot::kLegs; ++leg) {
    const dlc::robot::Vec3 q_true{0.15, -0.6, 1.3};
    const dlc::robot::Vec3 foot = legs.foot_from_trunk(leg, q_true);
    dlc::robot::Vec3 q{0.0, -0.8, 1.6};  // the stand pose's branch
    REQUIRE(legs.joints_for_foot(leg, foot, q));
    for (int j = 0; j < 3; ++j) CHECK(q[j] == Approx(q_true[j]).margin(1e-3));
    // A foot a metre away is out of reach: refused, the guess left alone.
    dlc::robot::Vec3 guess{0.0, -0.8, 1.6};
    CHECK_FALSE(legs.joints_for_foot(leg, {foot[0], foot[1], foot[2] - 1.0}, guess));
    CHECK(guess[1] == -0.8);
  }
}

namespace {

// Joint angles with the feet moved (x, y) from where the stand pose has them, trunk level.
Joints feet_moved(const dlc::robot::LegGeometry& legs, const Joints& stand,
                  const std::array<std::array<double, 2>, dlc::robot::kLegs>& moved) {
  Joints q = stand;
  for (int leg = 0; leg < dlc::robot::kLegs; ++leg) {
    dlc::robot::Vec3 foot = legs.foot_from_trunk(leg, dlc::robot::leg_joints(stand, leg));
    foot[0] += moved[leg][0];
    foot[1] += moved[leg][1];
    dlc::robot::Vec3 leg_q = dlc::robot::leg_joints(stand, leg);
    REQUIRE(legs.joints_for_foot(leg, foot, leg_q));
    for (int j = 0; j < 3; ++j) q[3 * leg + j] = leg_q[j];
  }
  return q;
}

// Signed distance of p from the line a → b (positive on the left).
double left_of(const dlc::robot::Vec3& a, const dlc::robot::Vec3& b, double px, double py) {
  const double dx = b[0] - a[0], dy = b[1] - a[1];
  return (dx * (py - a[1]) - dy * (px - a[0])) / std::hypot(dx, dy);
}

}  // namespace

TEST_CASE(
    "Stepping back to the stand footprint moves one foot at a time, with the trunk inside the "
    "other three, and ends in the stand pose",
    "[onboard]") {
  const dlc::robot::LegGeometry legs = mini_cheetah_legs();
  const Joints stand = all_legs({0.0, -0.8, 1.6});
  // After a back-flip: the front feet 2.3 cm back, the hind feet 2 cm forward.
  const Joints q =
      feet_moved(legs, stand, {{{-0.023, 0.0}, {-0.023, 0.0}, {0.02, 0.0}, {0.02, 0.0}}});
  CHECK(footprint_error(legs, q, stand) == Approx(0.023).margin(1e-3));
  const RestepParameters p;
  const Restep restep(legs, q, stand, p, 2.0);
  REQUIRE(restep.steps() == 4);
  CHECK(restep.duration() == Approx(4 * (p.shift_time + p.swing_time) + p.shift_time));
  int swings_seen = 0;
  double least_margin = 1.0;
  for (double t = 2.0; t <= 2.0 + restep.duration(); t += 0.002) {
    const Restep::Target target = restep.at(t, q);
    REQUIRE(target.reachable);
    const auto stance =
        static_cast<int>(std::count(target.stance.begin(), target.stance.end(), true));
    REQUIRE(stance >= 3);
    if (stance == 4) continue;
    ++swings_seen;
    // Statically stable: the trunk (the CoM, standing) is inside the triangle of the three
    // stance feet, by a margin. Their order around the triangle: FR FL HL HR without the swing.
    std::vector<dlc::robot::Vec3> ring;
    for (const int leg : {0, 1, 3, 2})
      if (target.stance[leg])
        ring.push_back(legs.foot_from_trunk(leg, dlc::robot::leg_joints(target.q, leg)));
    for (std::size_t i = 0; i < 3; ++i)
      least_margin = std::min(least_margin, left_of(ring[i], ring[(i + 1) % 3], 0.0, 0.0));
  }
  CHECK(swings_seen > 0);
  CHECK(least_margin > 0.02);
  // The end: the stand pose, at rest.
  const Restep::Target end = restep.at(2.0 + restep.duration() + 0.01, q);
  for (int j = 0; j < dlc::robot::kJoints; ++j) {
    CHECK(end.q[j] == Approx(stand[j]).margin(1e-3));
    CHECK(end.qd[j] == Approx(0.0).margin(1e-3));
  }
  // Feet within the tolerance are not stepped.
  const Joints close =
      feet_moved(legs, stand, {{{0.005, 0.0}, {0.0, 0.0}, {0.0, -0.005}, {0.0, 0.0}}});
  CHECK(Restep(legs, close, stand, p, 0.0).steps() == 0);
}

#ifdef DLC_HAVE_SIM
namespace {

struct Session {
  int exit_code = -1;
  std::string out, err;
  nlohmann::json session, truth;
};

// dlc_server and dlc_sim serve --lockstep on free ports, then dlc_onboard with script.
Session run_session(const dlc_test::TempDir& dir, const std::string& script,
                    const std::string& extra = "") {
  const std::string key = dir.file("robot.key");
  dlc_test::ListeningProcess server(dir, "server", "dlc_server",
                                    {"--port", "0", "--key-file", key, "--create-key"});
  dlc_test::ListeningProcess sim(dir, "sim", "dlc_sim",
                                 {"serve", "--port", "0", "--lockstep", "--out", dir.file("sim")});
  dlc_test::write_text(dir.file("script.json"), script);
  const dlc_test::ToolRun run = dlc_test::run_tool(
      dir, "dlc_onboard",
      "--robot sim:127.0.0.1:" + std::to_string(sim.port()) +
          " --server 127.0.0.1:" + std::to_string(server.port()) + " --key-file '" + key +
          "' --script '" + dir.file("script.json") + "' --out '" + dir.file("session") +
          "' --realtime-priority 0 " + extra);
  Session s;
  s.exit_code = run.exit_code;
  s.out = run.out;
  s.err = run.err;
  CHECK(sim.terminate() == 0);
  s.session = nlohmann::json::parse(dlc_test::read_text(dir.file("session/session.json")));
  s.truth = nlohmann::json::parse(dlc_test::read_text(dir.file("sim/truth.json")));
  return s;
}

}  // namespace

TEST_CASE(
    "dlc_onboard: from lying on the floor, three planned jumps in one continuous lock-step "
    "run, ending where the targets say",
    "[sim][udp]") {
  dlc_test::TempDir dir("onboard_session");
  // The second command is out of the front jump's range: refused by the server, the robot stays
  // standing and goes on with the next.
  const Session s = run_session(dir, R"({"jumps": [
      {"motion": "front_jump", "target": {"x": 0.5}},
      {"motion": "front_jump", "target": {"x": 5.0}},
      {"motion": "yaw_spin", "target": {"yaw": 1.57}},
      {"motion": "rear_jump", "target": {"x": -0.3}}]})");
  INFO(s.out << s.err);
  REQUIRE(s.exit_code == 0);
  const auto& jumps = s.session["jumps"];
  REQUIRE(jumps.size() == 4);
  CHECK(jumps[1]["jumped"] == false);
  CHECK(jumps[1]["landed"] == false);
  CHECK_THAT(jumps[1]["fault"].get<std::string>(), Contains("refused"));
  // The simulator's ground truth is the judge: three flights, each landed on the feet, no reset,
  // standing at the end.
  CHECK(s.truth["resets"] == 0);
  REQUIRE(s.truth["touchdowns"].size() == 3);
  for (const auto& td : s.truth["touchdowns"]) CHECK(td["landed"] == true);
  CHECK(s.truth["final"]["standing"] == true);
  for (const int i : {0, 2, 3}) {
    const auto& j = jumps[i];
    INFO(j.dump());
    CHECK(j["landed"] == true);
    CHECK(j["fault"].is_null());
    // Where it touched down, by ground truth, against the plan's touchdown in the world.
    CHECK(j["landing_error_truth"].get<double>() < 0.1);
    // The motors never exceed their limits (the measured torque; the knee's is the largest).
    CHECK(j["peak_tau"].get<double>() <= dlc_test::context().model.torque_limit.maxCoeff() + 1e-6);
  }
  // Its own position estimate stays within centimetres of the truth over the whole session.
  CHECK(s.session["estimator"]["samples"].get<int>() > 1000);
  CHECK(s.session["estimator"]["position_rms_m"].get<double>() < 0.05);
  CHECK(s.session["estimator"]["height_rms_m"].get<double>() < 0.02);
  // Where the three targets put it, composed from where it stood up (x 0.5, then −0.3 along a
  // heading turned by π/2: (0.5, −0.3)), against where the simulator says it ended.
  CHECK(s.session["start_to_end_error_truth"].get<double>() < 0.3);
  CHECK(s.session["loop"]["samples"].get<int>() > 3000);
}

TEST_CASE(
    "dlc_onboard: after a back-flip the feet are stepped back to the stand footprint, and the "
    "rear jump from there lands where it was planned",
    "[sim][udp]") {
  dlc_test::TempDir dir("onboard_restep");
  // The first three jumps of library_data/sessions/flips.json.
  const Session s = run_session(dir, R"({"jumps": [
      {"motion": "front_jump", "target": {"x": 0.6}},
      {"motion": "backflip", "target": {"x": -0.1}},
      {"motion": "rear_jump", "target": {"x": -0.4}}]})");
  INFO(s.out << s.err);
  REQUIRE(s.exit_code == 0);
  const auto& jumps = s.session["jumps"];
  REQUIRE(jumps.size() == 3);
  for (const auto& td : s.truth["touchdowns"]) CHECK(td["landed"] == true);
  const auto& rear = jumps[2];
  INFO(rear.dump());
  // The back-flip lands with the front and hind feet about 2 cm each closer together; without
  // the steps the rear jump from that footprint landed 0.12 m off.
  CHECK(rear["landed_footprint_error"].get<double>() > 0.015);
  CHECK(rear["feet_stepped"].get<int>() >= 2);
  CHECK(rear["stand_footprint_error"].get<double>() < rear["landed_footprint_error"].get<double>());
  CHECK(rear["landed"] == true);
  CHECK(rear["landing_error_truth"].get<double>() < 0.05);
}

TEST_CASE("dlc_onboard: without a plan in time the robot stays standing and takes the next command",
          "[sim][udp]") {
  dlc_test::TempDir dir("onboard_timeout");
  // A plan timeout of 1 ms: no answer can make it.
  const Session s = run_session(dir,
                                R"({"jumps": [{"motion": "front_jump", "target": {"x": 0.5}},
                                              {"motion": "vertical_jump"}]})",
                                "--plan-timeout 0.001");
  INFO(s.out << s.err);
  REQUIRE(s.exit_code == 0);
  REQUIRE(s.session["jumps"].size() == 2);
  for (const auto& j : s.session["jumps"]) {
    CHECK(j["jumped"] == false);
    CHECK_THAT(j["fault"].get<std::string>(), Contains("no answer") || Contains("no plan within"));
  }
  CHECK(s.truth["touchdowns"].empty());
  CHECK(s.truth["final"]["standing"] == true);
}

TEST_CASE(
    "dlc_onboard: bad input is refused before the robot moves, and a silent server keeps "
    "it down",
    "[cli]") {
  dlc_test::TempDir dir("onboard_bad_input");
  dlc_test::write_text(dir.file("bad.json"), R"({"jumps": [{"motion": "front_jump", "x": 1}]})");
  const dlc_test::ToolRun bad = dlc_test::run_tool(
      dir, "dlc_onboard",
      "--robot loopback --script '" + dir.file("bad.json") + "' --out '" + dir.file("o") + "'");
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("jump 1: unknown key \"x\""));
  const dlc_test::ToolRun neither =
      dlc_test::run_tool(dir, "dlc_onboard", "--robot loopback --out '" + dir.file("o") + "'");
  CHECK(neither.exit_code == 2);
  CHECK_THAT(neither.err, Contains("--script FILE or --stdin"));
  // No server on that port: the program says so and exits 1 without driving the robot.
  dlc_test::write_text(dir.file("key"), std::string(64, 'a') + "\n");
  std::filesystem::permissions(
      dir.file("key"), std::filesystem::perms::owner_read | std::filesystem::perms::owner_write);
  dlc_test::write_text(dir.file("ok.json"), R"({"jumps": [{"motion": "front_jump"}]})");
  const dlc_test::ToolRun silent = dlc_test::run_tool(
      dir, "dlc_onboard",
      "--robot loopback --server 127.0.0.1:9 --plan-timeout 0.5 --key-file '" + dir.file("key") +
          "' --script '" + dir.file("ok.json") + "' --out '" + dir.file("o") + "'");
  CHECK(silent.exit_code == 1);
  CHECK_THAT(silent.err, Contains("did not answer the status request"));
}
#endif
