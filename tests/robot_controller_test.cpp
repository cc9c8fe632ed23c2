// dlc_robot: the robot-side trajectory (lookup, validation, plan file reader) and the jump
// controller (modes, torque law, clamping, faults, double-buffered plans, soft landing).
#include <algorithm>
#include <array>
#include <atomic>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "dlc_robot/controller.hpp"
#include "dlc_robot/trajectory.hpp"
#include "test_support.hpp"

namespace {

using Catch::Matchers::Contains;
using dlc::robot::ControllerMode;
using dlc::robot::ControllerParameters;
using dlc::robot::JointCommand;
using dlc::robot::Joints;
using dlc::robot::JointTrajectory;
using dlc::robot::JumpController;
using dlc::robot::kJoints;
using dlc::robot::PlanSample;
using dlc::robot::SensorData;

constexpr double kPi = 3.14159265358979323846;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kDt = 0.002;
const std::array<double, 3> kTorqueLimit{17.0, 17.0, 26.0};
const std::array<double, 3> kStand{0.0, -0.8, 1.6};

Joints per_joint(const std::array<double, 3>& v) {
  Joints out{};
  for (int j = 0; j < kJoints; ++j) out[j] = v[j % 3];
  return out;
}

// n samples of a sinusoid around the stand pose, dt apart except the last, which is `last_gap`
// after its predecessor. q, qd are consistent (qd = dq/dt); all four feet leave the ground at
// sample n/2.
JointTrajectory sine_plan(int n = 100, double last_gap = 0.0005, double tau_offset = 0.0) {
  JointTrajectory tr;
  tr.motion = "sine";
  tr.dt = kDt;
  tr.feasible = true;
  tr.robot.torque_limit = per_joint(kTorqueLimit);
  tr.robot.velocity_limit = 27.0;
  tr.robot.joint_min = per_joint({-1.0, -2.8, 0.3});
  tr.robot.joint_max = per_joint({1.0, 1.7, 2.7});
  const double w = 2.0 * kPi * 2.0;
  const std::array<double, 3> amp{0.1, 0.3, 0.4};
  for (int i = 0; i < n; ++i) {
    PlanSample s;
    s.t = (i + 1 < n) ? i * kDt : (n - 2) * kDt + last_gap;
    for (int j = 0; j < kJoints; ++j) {
      const double phase = 0.3 * j;
      s.q[j] = kStand[j % 3] + amp[j % 3] * std::sin(w * s.t + phase);
      s.qd[j] = amp[j % 3] * w * std::cos(w * s.t + phase);
      s.tau[j] = 5.0 * std::sin(w * s.t + phase) + tau_offset;
    }
    s.contact.fill(i < n / 2);
    tr.samples.push_back(s);
  }
  return tr;
}

ControllerParameters test_params() {
  ControllerParameters p;
  p.kp_track = {40.0, 50.0, 60.0};
  p.kd_track = {1.0, 1.5, 2.0};
  p.kp_land = {20.0, 25.0, 30.0};
  p.kd_land = {0.5, 0.8, 1.1};
  p.torque_limit = per_joint(kTorqueLimit);
  p.landing_pose = per_joint(kStand);
  return p;
}

// Sensors that follow a reference sample exactly: joints, and the IMU on the plan's body state
// (gyro in the body frame).
SensorData sensors_at(double time, const PlanSample& ref) {
  SensorData s;
  s.time = time;
  s.q = ref.q;
  s.qd = ref.qd;
  s.rpy = ref.base_rpy;
  const double cr = std::cos(ref.base_rpy[0]), sr = std::sin(ref.base_rpy[0]);
  const double cp = std::cos(ref.base_rpy[1]), sp = std::sin(ref.base_rpy[1]);
  const double cy = std::cos(ref.base_rpy[2]), sy = std::sin(ref.base_rpy[2]);
  const double R[3][3] = {{cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr},
                          {sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr},
                          {-sp, cp * sr, cp * cr}};
  for (int a = 0; a < 3; ++a)
    s.gyro[a] =
        R[0][a] * ref.base_omega[0] + R[1][a] * ref.base_omega[1] + R[2][a] * ref.base_omega[2];
  return s;
}

SensorData sensors_q(double time, const Joints& q, const Joints& qd = Joints{}) {
  SensorData s;
  s.time = time;
  s.q = q;
  s.qd = qd;
  return s;
}

void check_damping(const JointCommand& cmd, const SensorData& s, double kd) {
  REQUIRE(cmd.mode == ControllerMode::safe_damping);
  for (int j = 0; j < kJoints; ++j) {
    INFO("joint " << j);
    CHECK(cmd.tau[j] == Approx(-kd * s.qd[j]).margin(1e-12));
  }
}

void check_sample_equal(const PlanSample& a, const PlanSample& b) {
  for (int j = 0; j < kJoints; ++j) {
    INFO("joint " << j);
    CHECK(a.q[j] == Approx(b.q[j]).margin(1e-12));
    CHECK(a.qd[j] == Approx(b.qd[j]).margin(1e-12));
    CHECK(a.tau[j] == Approx(b.tau[j]).margin(1e-12));
  }
}

}  // namespace

// ---- trajectory -------------------------------------------------------------------------------

TEST_CASE("JointTrajectory::at interpolates linearly by time, clamped to the plan", "[robot]") {
  const JointTrajectory tr = sine_plan();
  REQUIRE(tr.validate().empty());
  const auto& S = tr.samples;
  REQUIRE(tr.duration() == Approx(98 * kDt + 0.0005));

  SECTION("at the samples: the samples themselves") {
    for (std::size_t i = 0; i < S.size(); ++i) {
      INFO("sample " << i);
      const PlanSample s = tr.at(S[i].t);
      CHECK(s.t == S[i].t);
      check_sample_equal(s, S[i]);
      CHECK(s.contact == S[i].contact);
    }
  }
  SECTION("between samples: the linear blend") {
    for (int i : {0, 10, 49, 50, 97}) {
      for (double w : {0.25, 0.5, 0.9}) {
        INFO("sample " << i << " + " << w);
        const double t = S[i].t + w * (S[i + 1].t - S[i].t);
        const PlanSample s = tr.at(t);
        for (int j = 0; j < kJoints; ++j) {
          CHECK(s.q[j] == Approx((1 - w) * S[i].q[j] + w * S[i + 1].q[j]).margin(1e-12));
          CHECK(s.qd[j] == Approx((1 - w) * S[i].qd[j] + w * S[i + 1].qd[j]).margin(1e-12));
          CHECK(s.tau[j] == Approx((1 - w) * S[i].tau[j] + w * S[i + 1].tau[j]).margin(1e-12));
        }
        // Contact of the sample at or before t.
        CHECK(s.contact == S[i].contact);
      }
    }
  }
  SECTION("in the shorter last interval: weights from its real length, not dt") {
    const std::size_t a = S.size() - 2, b = S.size() - 1;
    REQUIRE(S[b].t - S[a].t == Approx(0.0005));
    const double t = S[a].t + 0.0004;  // 80 % of the last interval (20 % of dt)
    const PlanSample s = tr.at(t);
    for (int j = 0; j < kJoints; ++j) {
      CHECK(s.q[j] == Approx(0.2 * S[a].q[j] + 0.8 * S[b].q[j]).margin(1e-12));
      CHECK(s.tau[j] == Approx(0.2 * S[a].tau[j] + 0.8 * S[b].tau[j]).margin(1e-12));
    }
  }
  SECTION("the trunk, the feet, the whole robot and the forces: the same blend") {
    JointTrajectory body = tr;
    for (std::size_t i = 0; i < body.samples.size(); ++i) {
      PlanSample& s = body.samples[i];
      const double x = 0.01 * static_cast<double>(i), pitch = 0.05 * static_cast<double>(i);
      s.base_pos = {x, 0.1 * x, 0.3 + x};
      s.base_rpy = {0.0, pitch, 0.0};
      s.base_quat = {std::cos(pitch / 2), 0.0, std::sin(pitch / 2), 0.0};
      s.base_vel = s.base_omega = s.com_pos = s.com_vel = s.h_ang = {x, 2 * x, 3 * x};
      for (int leg = 0; leg < 4; ++leg) s.foot_pos[leg] = s.grf[leg] = {x + leg, 0.0, -x};
    }
    // q and -q are the same rotation: the blend takes the nearer one.
    for (double& c : body.samples[11].base_quat) c = -c;
    const auto& B = body.samples;
    for (int i : {0, 10, 49}) {
      const double w = 0.25;
      const PlanSample s = body.at(B[i].t + w * (B[i + 1].t - B[i].t));
      // The weight at() finds from the times is w up to rounding.
      const auto check_blend = [w](const std::array<double, 3>& got, const std::array<double, 3>& a,
                                   const std::array<double, 3>& b) {
        for (int k = 0; k < 3; ++k) CHECK(got[k] == Approx(a[k] + w * (b[k] - a[k])).margin(1e-12));
      };
      INFO("sample " << i);
      check_blend(s.base_pos, B[i].base_pos, B[i + 1].base_pos);
      check_blend(s.base_rpy, B[i].base_rpy, B[i + 1].base_rpy);
      check_blend(s.base_vel, B[i].base_vel, B[i + 1].base_vel);
      check_blend(s.base_omega, B[i].base_omega, B[i + 1].base_omega);
      check_blend(s.com_pos, B[i].com_pos, B[i + 1].com_pos);
      check_blend(s.com_vel, B[i].com_vel, B[i + 1].com_vel);
      check_blend(s.h_ang, B[i].h_ang, B[i + 1].h_ang);
      for (int leg = 0; leg < 4; ++leg) {
        check_blend(s.foot_pos[leg], B[i].foot_pos[leg], B[i + 1].foot_pos[leg]);
        check_blend(s.grf[leg], B[i].grf[leg], B[i + 1].grf[leg]);
      }
      // The attitude quaternion: a unit one, at the blended pitch to first order.
      const double pitch = s.base_rpy[1];
      CHECK(std::hypot(s.base_quat[0], s.base_quat[2]) == Approx(1.0).margin(1e-12));
      CHECK(s.base_quat[0] == Approx(std::cos(pitch / 2)).margin(1e-5));
      CHECK(s.base_quat[2] == Approx(std::sin(pitch / 2)).margin(1e-5));
      CHECK(s.base_quat[1] == 0.0);
      CHECK(s.base_quat[3] == 0.0);
    }
  }
  SECTION("outside [0, duration]: clamped to the first and last sample") {
    check_sample_equal(tr.at(-1.0), S.front());
    check_sample_equal(tr.at(kNaN), S.front());
    check_sample_equal(tr.at(tr.duration() + 0.5), S.back());
    CHECK(tr.at(10.0).t == tr.duration());
    CHECK(tr.at(10.0).contact == S.back().contact);
  }
  SECTION("contact switches at the sample where it changes") {
    CHECK(tr.at(S[50].t - 1e-6).contact[0]);
    CHECK_FALSE(tr.at(S[50].t).contact[0]);
  }
  SECTION("degenerate trajectories") {
    JointTrajectory one = tr;
    one.samples.resize(1);
    check_sample_equal(one.at(0.3), S.front());
    const JointTrajectory none;
    CHECK(none.at(0.1).q == Joints{});
    CHECK(none.duration() == 0.0);
  }
}

TEST_CASE("JointTrajectory::validate refuses unplayable data and names the problem", "[robot]") {
  const JointTrajectory good = sine_plan();
  REQUIRE(good.validate().empty());

  struct Case {
    const char* what;
    std::function<void(JointTrajectory&)> spoil;
    std::vector<std::string> mentions;
  };
  const std::vector<Case> cases = {
      {"no samples", [](JointTrajectory& t) { t.samples.clear(); }, {"no samples"}},
      {"NaN q",
       [](JointTrajectory& t) { t.samples[5].q[2] = kNaN; },
       {"sample 5", "joint 2", "FR knee", "q", "finite"}},
      {"NaN tau",
       [](JointTrajectory& t) { t.samples[6].tau[11] = kNaN; },
       {"sample 6", "HL knee", "tau", "finite"}},
      {"infinite qd",
       [](JointTrajectory& t) { t.samples[8].qd[0] = INFINITY; },
       {"sample 8", "qd", "finite"}},
      {"NaN t", [](JointTrajectory& t) { t.samples[9].t = kNaN; }, {"sample 9", "finite"}},
      {"torque over the limit",
       [](JointTrajectory& t) { t.samples[7].tau[4] = 17.5; },
       {"sample 7", "FL hip", "torque limit", "17.5"}},
      {"negative torque over the limit",
       [](JointTrajectory& t) { t.samples[7].tau[5] = -26.1; },
       {"sample 7", "FL knee", "torque limit"}},
      {"speed over the limit",
       [](JointTrajectory& t) { t.samples[3].qd[1] = 28.0; },
       {"sample 3", "FR hip", "velocity limit"}},
      {"q above the joint range",
       [](JointTrajectory& t) { t.samples[12].q[2] = 2.8; },
       {"sample 12", "FR knee", "joint range"}},
      {"q below the joint range",
       [](JointTrajectory& t) { t.samples[12].q[8] = 0.2; },
       {"sample 12", "HR knee", "joint range"}},
      {"time goes backwards",
       [](JointTrajectory& t) { t.samples[4].t = t.samples[2].t; },
       {"sample 4", "not increase"}},
      {"time stands still",
       [](JointTrajectory& t) { t.samples[4].t = t.samples[3].t; },
       {"sample 4", "not increase"}},
      {"first sample not at 0",
       [](JointTrajectory& t) { t.samples[0].t = 0.001; },
       {"sample 0", "t = 0"}},
      {"samples off the dt grid",
       [](JointTrajectory& t) { t.samples[20].t += 0.0007; },
       {"sample 20", "grid"}},
      {"last interval longer than dt",
       [](JointTrajectory& t) { t.samples.back().t += 0.003; },
       {"sample 99", "last"}},
      {"dt zero", [](JointTrajectory& t) { t.dt = 0.0; }, {"dt"}},
      {"dt negative", [](JointTrajectory& t) { t.dt = -0.002; }, {"dt"}},
      {"no torque limits",
       [](JointTrajectory& t) { t.robot.torque_limit = Joints{}; },
       {"torque limit"}},
  };
  for (const Case& c : cases) {
    JointTrajectory tr = good;
    c.spoil(tr);
    const JointTrajectory before = tr;
    const std::string why = tr.validate();
    INFO(c.what << ": " << why);
    CHECK_FALSE(why.empty());
    for (const std::string& m : c.mentions) CHECK_THAT(why, Contains(m));
    // Refused, never repaired: the data is unchanged.
    REQUIRE(tr.samples.size() == before.samples.size());
    for (std::size_t i = 0; i < tr.samples.size(); ++i) {
      // Byte for byte: an untouched trajectory (padding included, it was copied).
      // NOLINTNEXTLINE(bugprone-suspicious-memory-comparison)
      CHECK(std::memcmp(&tr.samples[i], &before.samples[i], sizeof(PlanSample)) == 0);
    }
  }
  // Values exactly at the limits and within the tolerance pass.
  JointTrajectory edge = good;
  edge.samples[7].tau[4] = 17.0 * (1 + 1e-7);
  edge.samples[3].qd[1] = -27.0;
  edge.samples[12].q[2] = 2.7 + 1e-7;
  CHECK(edge.validate().empty());
}

TEST_CASE("load_plan_file reads a plan written by dlc_plan", "[robot][cli]") {
  dlc_test::TempDir dir("robot_plan");
  const std::string path = dir.file("p.json");
  const dlc_test::ToolRun r =
      dlc_test::run_tool(dir, "dlc_plan", "--motion vertical_jump --no-library --out " + path);
  INFO("stderr: " << r.err);
  REQUIRE(r.exit_code == 0);

  JointTrajectory tr;
  const std::string err = dlc::robot::load_plan_file(path, &tr);
  INFO(err);
  REQUIRE(err.empty());
  CHECK(tr.validate().empty());

  const nlohmann::json j = nlohmann::json::parse(dlc_test::read_text(path));
  CHECK(tr.motion == "vertical_jump");
  CHECK(tr.feasible == j.at("feasible").get<bool>());
  CHECK(tr.dt == j.at("dt").get<double>());
  CHECK(tr.robot.velocity_limit == j.at("robot").at("velocity_limit").get<double>());
  for (int joint = 0; joint < kJoints; ++joint) {
    CHECK(tr.robot.torque_limit[joint] == j["robot"]["torque_limits"][joint % 3].get<double>());
    CHECK(tr.robot.joint_min[joint] == j["robot"]["joint_min"][joint % 3].get<double>());
    CHECK(tr.robot.joint_max[joint] == j["robot"]["joint_max"][joint % 3].get<double>());
  }
  REQUIRE(tr.samples.size() == j.at("samples").size());
  REQUIRE(tr.samples.size() > 100);
  for (std::size_t i : {std::size_t{0}, std::size_t{137}, tr.samples.size() - 1}) {
    const nlohmann::json& js = j["samples"][i];
    CHECK(tr.samples[i].t == js.at("t").get<double>());
    for (int joint = 0; joint < kJoints; ++joint) {
      CHECK(tr.samples[i].q[joint] == js["q"][joint].get<double>());
      CHECK(tr.samples[i].qd[joint] == js["qd"][joint].get<double>());
      CHECK(tr.samples[i].tau[joint] == js["tau"][joint].get<double>());
    }
    for (int leg = 0; leg < 4; ++leg)
      CHECK(tr.samples[i].contact[leg] == (js["contact"][leg].get<int>() == 1));
  }
  CHECK(tr.duration() == Approx(j["samples"].back()["t"].get<double>()));

  // The controller plays it: with sensors on the reference, the command is the feed-forward
  // torque, and the landing controller takes over at touchdown.
  ControllerParameters p = test_params();
  p.torque_limit = Joints{};  // the plan's limits
  // Without the stance feedback: it sees the feet roll (their ground points at rest), which the
  // plan's fixed foot centres leave out, so even on the reference it is not exactly zero.
  p.four_feet_feedback = p.end_pair_feedback = p.side_pair_feedback =
      dlc::robot::StanceFeedbackGains{};
  JumpController c(p);
  c.publish(std::make_shared<const JointTrajectory>(tr));
  const double t0 = 100.0;
  REQUIRE(c.start(sensors_at(t0, tr.samples[0])));
  CHECK(c.touchdown_time() == tr.duration());
  for (std::size_t i = 0; i + 1 < tr.samples.size(); ++i) {
    const JointCommand cmd = c.update(sensors_at(t0 + tr.samples[i].t, tr.samples[i]));
    REQUIRE(cmd.mode == ControllerMode::tracking);
    CHECK_FALSE(cmd.saturated);
    for (int joint = 0; joint < kJoints; ++joint)
      REQUIRE(cmd.tau[joint] == Approx(tr.samples[i].tau[joint]).margin(1e-9));
  }
  const JointCommand last = c.update(sensors_at(t0 + tr.duration(), tr.samples.back()));
  CHECK(last.mode == ControllerMode::landing);
  CHECK(c.fault().empty());
}

TEST_CASE("load_plan_file refuses broken files with the file and key named", "[robot]") {
  dlc_test::TempDir dir("robot_bad");
  // A small valid plan file written by hand from the synthetic trajectory.
  const JointTrajectory src = sine_plan(10, kDt);
  nlohmann::json j;
  j["schema"] = "dlc.plan/1";
  j["motion"] = "sine";
  j["feasible"] = true;
  j["dt"] = kDt;
  j["robot"] = {{"torque_limits", {17.0, 17.0, 26.0}},
                {"velocity_limit", 27.0},
                {"joint_min", {-1.0, -2.8, 0.3}},
                {"joint_max", {1.0, 1.7, 2.7}}};
  j["samples"] = nlohmann::json::array();
  for (const PlanSample& s : src.samples)
    j["samples"].push_back({{"t", s.t},
                            {"q", s.q},
                            {"qd", s.qd},
                            {"tau", s.tau},
                            {"contact", {s.contact[0], s.contact[1], s.contact[2], s.contact[3]}},
                            {"com_pos", {0, 0, 0.3}}});
  {
    const std::string ok = dir.file("ok.json");
    dlc_test::write_text(ok, j.dump(1));
    JointTrajectory tr;
    const std::string err = dlc::robot::load_plan_file(ok, &tr);
    INFO(err);
    REQUIRE(err.empty());
    CHECK(tr.validate().empty());
    CHECK(tr.samples.size() == 10);
    check_sample_equal(tr.samples[4], src.samples[4]);
  }

  struct Case {
    const char* what;
    std::string text;
    std::vector<std::string> mentions;
  };
  auto edited = [&](const std::function<void(nlohmann::json&)>& f) {
    nlohmann::json k = j;
    f(k);
    return k.dump();
  };
  const std::string full = j.dump();
  const std::vector<Case> cases = {
      {"wrong schema",
       edited([](auto& k) { k["schema"] = "dlc.plan/3"; }),
       {"schema", "dlc.plan/3"}},
      {"no schema", edited([](auto& k) { k.erase("schema"); }), {"schema", "missing"}},
      {"truncated JSON", full.substr(0, full.size() / 2), {"malformed JSON"}},
      {"empty file", "", {"malformed JSON"}},
      {"not an object", "[1, 2, 3]", {"schema"}},
      {"missing velocity_limit",
       edited([](auto& k) { k["robot"].erase("velocity_limit"); }),
       {"robot.velocity_limit", "missing"}},
      {"missing robot", edited([](auto& k) { k.erase("robot"); }), {"robot", "missing"}},
      {"missing dt", edited([](auto& k) { k.erase("dt"); }), {"dt", "missing"}},
      {"missing samples", edited([](auto& k) { k.erase("samples"); }), {"samples", "missing"}},
      {"missing tau",
       edited([](auto& k) { k["samples"][3].erase("tau"); }),
       {"samples[3].tau", "missing"}},
      {"short q", edited([](auto& k) { k["samples"][2]["q"].erase(11); }), {"samples[2].q", "12"}},
      {"two torque limits",
       edited([](auto& k) { k["robot"]["torque_limits"].erase(2); }),
       {"robot.torque_limits", "3"}},
      {"null (NaN) in qd",
       edited([](auto& k) { k["samples"][1]["qd"][4] = nullptr; }),
       {"samples[1].qd[4]", "number"}},
      {"string dt", edited([](auto& k) { k["dt"] = "2ms"; }), {"dt", "number"}},
      {"contact 2",
       edited([](auto& k) { k["samples"][0]["contact"][1] = 2; }),
       {"samples[0].contact[1]"}},
      {"feasible not a bool", edited([](auto& k) { k["feasible"] = "yes"; }), {"feasible"}},
      {"lift-off lead too long",
       edited([](auto& k) {
         k["controller"] = {{"liftoff_lead_s", 0.5}};
       }),
       {"controller.liftoff_lead_s", "0.5"}},
      {"negative lift-off lead",
       edited([](auto& k) {
         k["controller"] = {{"liftoff_lead_s", -0.001}};
       }),
       {"controller.liftoff_lead_s"}},
      {"controller not an object", edited([](auto& k) { k["controller"] = 3; }), {"controller"}},
      {"unknown landing mode",
       edited([](auto& k) {
         k["controller"] = {{"landing_mode", "sideways"}};
       }),
       {"controller.landing_mode", "sideways"}},
      {"stand pose outside the joint range",
       edited([](auto& k) {
         k["robot"]["stand_joints"] = {0.0, -0.8, 99.0};
       }),
       {"robot.stand_joints", "99"}},
  };
  int k = 0;
  for (const Case& c : cases) {
    const std::string path = dir.file("bad_" + std::to_string(k++) + ".json");
    dlc_test::write_text(path, c.text);
    JointTrajectory tr;
    tr.motion = "untouched";
    std::string err;
    REQUIRE_NOTHROW(err = dlc::robot::load_plan_file(path, &tr));
    INFO(c.what << ": " << err);
    CHECK_FALSE(err.empty());
    CHECK_THAT(err, Contains(path));
    for (const std::string& m : c.mentions) CHECK_THAT(err, Contains(m));
    CHECK(tr.motion == "untouched");  // the output is only written on success
    CHECK(tr.samples.empty());
  }
  JointTrajectory tr;
  const std::string missing = dir.file("no_such_plan.json");
  const std::string err = dlc::robot::load_plan_file(missing, &tr);
  CHECK_THAT(err, Contains(missing));
  CHECK_THAT(err, Contains("cannot be opened"));
}

// ---- controller -------------------------------------------------------------------------------

TEST_CASE("JumpController: idle holds softly, then tracking, then landing at touchdown",
          "[robot]") {
  const ControllerParameters p = test_params();
  JumpController c(p);
  CHECK(c.mode() == ControllerMode::idle);
  CHECK(std::string(dlc::robot::to_string(c.mode())) == "idle");
  CHECK(c.touchdown_time() == -1.0);

  // Idle: PD (landing gains) to the posture measured at the first idle update.
  const auto plan = std::make_shared<const JointTrajectory>(sine_plan());
  const Joints q0 = plan->samples[0].q;
  JointCommand cmd = c.update(sensors_q(10.0, q0));
  CHECK(cmd.mode == ControllerMode::idle);
  for (double v : cmd.tau) CHECK(v == Approx(0.0).margin(1e-12));
  Joints q = q0, qd{};
  for (int j = 0; j < kJoints; ++j) {
    q[j] += 0.01 * (j + 1);
    qd[j] = 0.1 * (j - 6);
  }
  cmd = c.update(sensors_q(10.5, q, qd));  // idle is not timed: a long gap is fine
  CHECK(cmd.mode == ControllerMode::idle);
  for (int j = 0; j < kJoints; ++j)
    CHECK(cmd.tau[j] ==
          Approx(p.kp_land[j % 3] * (q0[j] - q[j]) - p.kd_land[j % 3] * qd[j]).margin(1e-12));

  c.publish(plan);
  CHECK(c.touchdown_time() == plan->duration());
  const double t0 = 11.0;
  REQUIRE(c.start(sensors_q(t0, q0)));
  CHECK(c.mode() == ControllerMode::tracking);
  CHECK(c.fault().empty());

  // Tracking until the plan's duration, then landing, at 2 ms.
  int tracking = 0, landing = 0;
  for (int k = 1; k <= 150; ++k) {
    const double tp = k * kDt;
    cmd = c.update(sensors_at(t0 + tp, plan->at(tp)));
    INFO("plan time " << tp << " fault " << c.fault());
    if (tp < plan->duration()) {
      REQUIRE(cmd.mode == ControllerMode::tracking);
      ++tracking;
    } else {
      REQUIRE(cmd.mode == ControllerMode::landing);
      ++landing;
    }
  }
  CHECK(tracking == 98);
  CHECK(landing == 52);
  CHECK(c.mode() == ControllerMode::landing);
  CHECK(c.fault().empty());
}

TEST_CASE(
    "JumpController: a touchdown reported in the flight lands at once, one in stance is "
    "ignored",
    "[robot]") {
  const auto plan = std::make_shared<const JointTrajectory>(sine_plan());  // flight from sample 50
  JumpController c(test_params());
  c.publish(plan);
  const double t0 = 3.0;
  REQUIRE(c.start(sensors_q(t0, plan->samples[0].q)));
  // In stance (sample 20): reported, but the plan goes on.
  for (int k = 1; k <= 20; ++k) c.update(sensors_at(t0 + k * kDt, plan->at(k * kDt)));
  c.touchdown();
  for (int k = 21; k <= 60; ++k) {
    const JointCommand cmd = c.update(sensors_at(t0 + k * kDt, plan->at(k * kDt)));
    REQUIRE(cmd.mode == ControllerMode::tracking);
  }
  // In the flight (sample 60 of 100): landing at the next update, from the plan's pose of now.
  c.touchdown();
  const JointCommand cmd = c.update(sensors_at(t0 + 61 * kDt, plan->at(61 * kDt)));
  CHECK(cmd.mode == ControllerMode::landing);
  for (int k = 62; k <= 70; ++k)
    CHECK(c.update(sensors_at(t0 + k * kDt, plan->at(k * kDt))).mode == ControllerMode::landing);
  // The next jump starts without it.
  c.reset();
  REQUIRE(c.start(sensors_q(t0 + 1.0, plan->samples[0].q)));
  for (int k = 1; k <= 60; ++k)
    CHECK(c.update(sensors_at(t0 + 1.0 + k * kDt, plan->at(k * kDt))).mode ==
          ControllerMode::tracking);
}

TEST_CASE("JumpController: tracking torque is kp·e + kd·ė + ff, clamped at the limits", "[robot]") {
  const auto plan = std::make_shared<const JointTrajectory>(sine_plan());
  SECTION("unsaturated: the PD + feed-forward law per joint, between samples") {
    const ControllerParameters p = test_params();
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
    for (double tp : {0.0011, 0.0123, 0.03, 0.045, 0.0601}) {  // gaps < max_period
      const PlanSample ref = plan->at(tp);
      SensorData s = sensors_at(tp, ref);
      Joints e{}, ed{};
      for (int j = 0; j < kJoints; ++j) {
        e[j] = 0.02 * ((j % 5) - 2);
        ed[j] = 0.3 * ((j % 3) - 1);
        s.q[j] -= e[j];
        s.qd[j] -= ed[j];
      }
      const JointCommand cmd = c.update(s);
      INFO("plan time " << tp);
      REQUIRE(cmd.mode == ControllerMode::tracking);
      CHECK_FALSE(cmd.saturated);
      for (int j = 0; j < kJoints; ++j) {
        INFO("joint " << j);
        const double expected = p.kp_track[j % 3] * e[j] + p.kd_track[j % 3] * ed[j] + ref.tau[j];
        CHECK(cmd.tau[j] == Approx(expected).margin(1e-12));
      }
    }
  }
  SECTION("saturated: clamped to ±limit with the flag set; the plan's limits by default") {
    for (bool own_limits : {true, false}) {
      ControllerParameters p = test_params();
      if (!own_limits) p.torque_limit = Joints{};  // all zero: the plan's limits
      JumpController c(p);
      c.publish(plan);
      REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
      const double tp = 0.01;
      const PlanSample ref = plan->at(tp);
      SensorData s = sensors_at(tp, ref);
      s.q[1] = ref.q[1] - 1.0;  // FR hip: 50·1 + ff > 17
      s.q[5] = ref.q[5] + 1.0;  // FL knee: −60·1 + ff < −26
      const JointCommand cmd = c.update(s);
      INFO("own limits " << own_limits);
      REQUIRE(cmd.mode == ControllerMode::tracking);
      CHECK(cmd.saturated);
      CHECK(cmd.tau[1] == 17.0);
      CHECK(cmd.tau[5] == -26.0);
      for (int j : {0, 2, 3, 4, 6, 7, 8, 9, 10, 11})
        CHECK(cmd.tau[j] == Approx(ref.tau[j]).margin(1e-12));
    }
  }
  SECTION("lower limits in the parameters win over the plan's") {
    ControllerParameters p = test_params();
    p.torque_limit = per_joint({2.0, 2.0, 2.0});
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
    const JointCommand cmd = c.update(sensors_at(0.02, plan->at(0.02)));
    CHECK(cmd.saturated);
    for (int j = 0; j < kJoints; ++j) CHECK(std::abs(cmd.tau[j]) <= 2.0);
  }
}

TEST_CASE("JumpController: a leg plays its swing the plan's lift-off lead before lift-off",
          "[robot]") {
  // sine_plan: every foot leaves the ground at sample 50 (t = 0.1 s).
  JointTrajectory tr = sine_plan();
  const double liftoff = tr.samples[50].t;
  for (const double lead : {0.0, 0.004}) {
    tr.liftoff_lead_s = lead;
    const auto plan = std::make_shared<const JointTrajectory>(tr);
    const ControllerParameters p = test_params();  // liftoff_lead_s < 0: the plan's
    REQUIRE(p.liftoff_lead_s < 0);
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
    for (double tp = 0.002; tp < liftoff - 0.0015; tp += 0.002)
      c.update(sensors_at(tp, plan->at(tp)));
    // 1 ms before lift-off the robot stands where the plan is then.
    const double tp = liftoff - 0.001;
    const PlanSample now = plan->at(tp), ahead = plan->at(tp + lead);
    REQUIRE(now.contact[0]);
    const JointCommand cmd = c.update(sensors_at(tp, now));
    INFO("lead " << lead);
    REQUIRE(cmd.mode == ControllerMode::tracking);
    for (int j = 0; j < kJoints; ++j) {
      INFO("joint " << j);
      // With the lead the reference is the swing `lead` ahead; without, the stance now.
      const PlanSample& ref = lead > 0 ? ahead : now;
      const double expected = p.kp_track[j % 3] * (ref.q[j] - now.q[j]) +
                              p.kd_track[j % 3] * (ref.qd[j] - now.qd[j]) + ref.tau[j];
      CHECK(cmd.tau[j] == Approx(expected).margin(1e-9));
    }
  }
  // The parameters' lead, when set, wins over the plan's.
  tr.liftoff_lead_s = 0.004;
  ControllerParameters p = test_params();
  p.liftoff_lead_s = 0.0;
  const auto plan = std::make_shared<const JointTrajectory>(tr);
  JumpController c(p);
  c.publish(plan);
  REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
  for (double tp = 0.002; tp < liftoff - 0.0015; tp += 0.002)
    c.update(sensors_at(tp, plan->at(tp)));
  const PlanSample now = plan->at(liftoff - 0.001);
  const JointCommand cmd = c.update(sensors_at(liftoff - 0.001, now));
  for (int j = 0; j < kJoints; ++j) CHECK(cmd.tau[j] == Approx(now.tau[j]).margin(1e-9));
}

TEST_CASE("JumpController: faults switch to safe damping τ = −kd·q̇ until reset()", "[robot]") {
  const ControllerParameters p = test_params();
  const auto plan = std::make_shared<const JointTrajectory>(sine_plan());
  const PlanSample& s0 = plan->samples[0];

  SensorData moving = sensors_q(1.0, s0.q);
  for (int j = 0; j < kJoints; ++j) moving.qd[j] = 0.7 * (j - 5);

  auto expect_fault = [&](JumpController& c, const std::string& mention) {
    INFO("fault: " << c.fault());
    CHECK(c.mode() == ControllerMode::safe_damping);
    CHECK_THAT(c.fault(), Contains(mention));
    // Damping only, whatever the sensors say, and start() stays refused until reset().
    SensorData s = moving;
    s.time = 50.0;
    check_damping(c.update(s), s, p.damping_kd);
    s.time = 50.002;
    check_damping(c.update(s), s, p.damping_kd);
    CHECK_FALSE(c.start(sensors_q(50.004, s0.q)));
    CHECK(c.mode() == ControllerMode::safe_damping);
    // reset(): back to idle, fault cleared, and the next jump can start.
    c.reset();
    CHECK(c.mode() == ControllerMode::idle);
    CHECK(c.fault().empty());
    CHECK(c.update(sensors_q(60.0, s0.q)).mode == ControllerMode::idle);
    if (c.touchdown_time() > 0) {
      c.publish(plan);
      CHECK(c.start(sensors_q(60.002, s0.q)));
      CHECK(c.mode() == ControllerMode::tracking);
    }
  };

  SECTION("no plan") {
    JumpController c(p);
    CHECK_FALSE(c.start(sensors_q(0.0, s0.q)));
    expect_fault(c, "no plan");
  }
  SECTION("invalid plan") {
    auto bad = std::make_shared<JointTrajectory>(*plan);
    bad->samples[10].tau[3] = kNaN;
    JumpController c(p);
    c.publish(bad);
    CHECK_FALSE(c.start(sensors_q(0.0, s0.q)));
    CHECK_THAT(c.fault(), Contains("invalid plan"));
    expect_fault(c, "sample 10");
  }
  SECTION("start pose far from the plan's first sample") {
    JumpController c(p);
    c.publish(plan);
    Joints q = s0.q;
    q[5] += 1.5;
    CHECK_FALSE(c.start(sensors_q(0.0, q)));
    CHECK_THAT(c.fault(), Contains("start"));
    expect_fault(c, "FL knee");
  }
  SECTION("a start pose within the tolerance is accepted") {
    JumpController c(p);
    c.publish(plan);
    Joints q = s0.q;
    q[5] += 1.0;
    CHECK(c.start(sensors_q(0.0, q)));
  }
  SECTION("late update while tracking") {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, s0)));
    REQUIRE(c.update(sensors_at(0.002, plan->at(0.002))).mode == ControllerMode::tracking);
    REQUIRE(c.update(sensors_at(0.0215, plan->at(0.0215))).mode == ControllerMode::tracking);
    SensorData late = sensors_at(0.0436, plan->at(0.0436));  // 22.1 ms > max_period 20 ms
    check_damping(c.update(late), late, p.damping_kd);
    expect_fault(c, "late");
  }
  SECTION("late first update after start") {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, s0)));
    c.update(sensors_at(0.03, plan->at(0.03)));
    expect_fault(c, "late");
  }
  SECTION("late update while landing") {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, s0)));
    double t = 0;
    while (c.mode() == ControllerMode::tracking) {
      t += kDt;
      c.update(sensors_at(t, plan->at(t)));
    }
    REQUIRE(c.mode() == ControllerMode::landing);
    c.update(sensors_q(t + 0.05, plan->samples.back().q));
    expect_fault(c, "late");
  }
  SECTION("time going backwards") {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(1.0, s0)));
    c.update(sensors_at(0.999, s0));
    expect_fault(c, "backwards");
  }
  SECTION("NaN sensor while tracking") {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, s0)));
    SensorData s = sensors_at(0.002, plan->at(0.002));
    s.qd[3] = kNaN;
    s.qd[4] = 2.0;
    const JointCommand cmd = c.update(s);
    CHECK(cmd.mode == ControllerMode::safe_damping);
    CHECK(cmd.tau[3] == 0.0);  // no measurement, no damping torque on that joint
    CHECK(cmd.tau[4] == Approx(-p.damping_kd * 2.0));
    for (double v : cmd.tau) CHECK(std::isfinite(v));
    expect_fault(c, "sensor");
  }
  SECTION("NaN in the IMU while idle") {
    JumpController c(p);
    SensorData s = sensors_q(0.0, s0.q);
    s.gyro[1] = kNaN;
    CHECK(c.update(s).mode == ControllerMode::safe_damping);
    expect_fault(c, "sensor");
  }
  SECTION("tracking error too big") {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, s0)));
    SensorData s = sensors_at(0.004, plan->at(0.004));
    s.q[7] += 1.25;  // max_tracking_error 1.2
    check_damping(c.update(s), s, p.damping_kd);
    CHECK_THAT(c.fault(), Contains("tracking error"));
    expect_fault(c, "HR hip");
  }
  SECTION("damping torque is clamped at the limits too") {
    JumpController c(p);
    CHECK_FALSE(c.start(sensors_q(0.0, s0.q)));
    SensorData s = sensors_q(0.002, s0.q);
    s.qd[2] = -100.0;
    const JointCommand cmd = c.update(s);
    CHECK(cmd.saturated);
    CHECK(cmd.tau[2] == 26.0);
  }
}

TEST_CASE("JumpController: without any torque limit known the command is zero", "[robot]") {
  ControllerParameters p = test_params();
  p.torque_limit = Joints{};
  JumpController c(p);
  const Joints q = per_joint(kStand);
  c.update(sensors_q(0.0, q));
  Joints q2 = q;
  q2[1] += 0.2;
  const JointCommand cmd = c.update(sensors_q(0.002, q2));
  CHECK(cmd.saturated);
  for (double v : cmd.tau) CHECK(v == 0.0);
  // Once a plan is published, idle uses its limits.
  c.publish(std::make_shared<const JointTrajectory>(sine_plan()));
  const JointCommand cmd2 = c.update(sensors_q(0.004, q2));
  CHECK_FALSE(cmd2.saturated);
  CHECK(cmd2.tau[1] == Approx(-p.kp_land[1] * 0.2));
}

TEST_CASE("JumpController: a plan published during a jump waits for the next start()", "[robot]") {
  const ControllerParameters p = test_params();
  const auto a = std::make_shared<const JointTrajectory>(sine_plan(100));
  const auto b = std::make_shared<const JointTrajectory>(sine_plan(130, kDt, 1.5));
  JumpController c(p);
  c.publish(a);
  REQUIRE(c.start(sensors_at(0.0, a->samples[0])));
  CHECK(c.touchdown_time() == a->duration());
  double t = 0;
  for (int k = 0; k < 20; ++k) {
    t += kDt;
    c.update(sensors_at(t, a->at(t)));
  }
  c.publish(b);
  CHECK(c.touchdown_time() == a->duration());
  CHECK_FALSE(c.start(sensors_at(t, a->at(t))));  // no restart in the middle of a jump
  CHECK(c.mode() == ControllerMode::tracking);
  while (t + kDt < a->duration()) {
    t += kDt;
    const JointCommand cmd = c.update(sensors_at(t, a->at(t)));
    REQUIRE(cmd.mode == ControllerMode::tracking);
    for (int j = 0; j < kJoints; ++j) REQUIRE(cmd.tau[j] == Approx(a->at(t).tau[j]).margin(1e-9));
  }
  t += kDt;
  CHECK(c.update(sensors_q(t, a->samples.back().q)).mode == ControllerMode::landing);

  // The next start() (from landing, or after a reset) plays b.
  const double t1 = t + kDt;
  REQUIRE(c.start(sensors_at(t1, b->samples[0])));
  CHECK(c.touchdown_time() == b->duration());
  const JointCommand cmd = c.update(sensors_at(t1 + 0.01, b->at(0.01)));
  REQUIRE(cmd.mode == ControllerMode::tracking);
  for (int j = 0; j < kJoints; ++j) CHECK(cmd.tau[j] == Approx(b->at(0.01).tau[j]).margin(1e-9));
  // b's feed-forward differs from a's by the offset: the test sees which plan plays.
  CHECK(cmd.tau[0] - a->at(0.01).tau[0] == Approx(1.5));
}

TEST_CASE("JumpController: publish() from another thread during jumps", "[robot]") {
  const ControllerParameters p = test_params();
  const auto a = std::make_shared<const JointTrajectory>(sine_plan(100));
  const auto b = std::make_shared<const JointTrajectory>(sine_plan(130, kDt, 1.5));
  JumpController c(p);
  c.publish(a);
  std::atomic<bool> stop{false};
  std::thread publisher([&] {
    for (int k = 0; !stop.load(); ++k) c.publish(k % 2 ? a : b);
  });
  double t = 0;
  int jumps_a = 0, jumps_b = 0;
  for (int jump = 0; jump < 40; ++jump) {
    t += kDt;
    REQUIRE(c.start(sensors_at(t, a->samples[0])));
    const double t0 = t;
    const bool is_a = c.touchdown_time() == a->duration();
    const JointTrajectory& plan = is_a ? *a : *b;
    (is_a ? jumps_a : jumps_b)++;
    for (int k = 0; k < 30; ++k) {
      t += kDt;
      const JointCommand cmd = c.update(sensors_at(t, plan.at(t - t0)));
      REQUIRE(cmd.mode == ControllerMode::tracking);
      REQUIRE(cmd.tau[0] == Approx(plan.at(t - t0).tau[0]).margin(1e-9));
    }
    c.reset();
  }
  stop = true;
  publisher.join();
  CHECK(jumps_a + jumps_b == 40);
}

TEST_CASE("JumpController: landing starts without a torque step and settles at landing_pose",
          "[robot]") {
  const auto plan = std::make_shared<const JointTrajectory>(sine_plan());
  const Joints& q_last = plan->samples.back().q;

  SECTION("continuity at touchdown") {
    const ControllerParameters p = test_params();
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
    JointCommand prev;
    double t = 0;
    SensorData s;
    JointCommand cmd;
    do {
      prev = cmd;
      t += kDt;
      s = sensors_at(t, plan->at(t));
      cmd = c.update(s);
    } while (cmd.mode == ControllerMode::tracking);
    REQUIRE(cmd.mode == ControllerMode::landing);
    REQUIRE(prev.mode == ControllerMode::tracking);
    // Without the filter the command would jump from the tracking torque to the landing PD.
    const double alpha = 1.0 - std::exp(-2.0 * kPi * p.landing_tau_cutoff_hz * kDt);
    double unfiltered_step = 0, step = 0;
    for (int j = 0; j < kJoints; ++j) {
      const double goal_step = p.landing_pose[j] - q_last[j];
      const double aq = 1.0 - std::exp(-2.0 * kPi * p.landing_q_cutoff_hz * kDt);
      const double raw =
          p.kp_land[j % 3] * (q_last[j] + aq * goal_step - s.q[j]) - p.kd_land[j % 3] * s.qd[j];
      unfiltered_step = std::max(unfiltered_step, std::abs(raw - prev.tau[j]));
      step = std::max(step, std::abs(cmd.tau[j] - prev.tau[j]));
      INFO("joint " << j);
      CHECK(cmd.tau[j] == Approx(prev.tau[j] + alpha * (raw - prev.tau[j])).margin(1e-9));
    }
    INFO("step " << step << " N·m, unfiltered " << unfiltered_step << " N·m");
    REQUIRE(unfiltered_step > 3.0);  // the test setting has something to smooth
    CHECK(step < 0.15 * unfiltered_step);
    CHECK(step < 1.0);
    // ... and the following steps stay small too: the step fades (by alpha of what is left per
    // period), and the PD changes only as its target moves towards the stand.
    const JointCommand next = c.update(sensors_q(t + kDt, s.q, s.qd));
    for (int j = 0; j < kJoints; ++j)
      CHECK(std::abs(next.tau[j] - cmd.tau[j]) < 0.2 * unfiltered_step);
  }

  SECTION("the landing PD's damping acts at once: only the touchdown step fades") {
    // Two controllers see the same sensors until a few periods into the landing, then one of them
    // sees the joints moving at 1 rad/s: its command differs by exactly −kd_land at that period
    // (a low-pass on the whole command would pass a tenth of it and build up the rest later).
    const ControllerParameters p = test_params();
    REQUIRE(p.landing_tau_cutoff_hz > 0);
    JumpController still(p), moving(p);
    for (JumpController* c : {&still, &moving}) {
      c->publish(plan);
      REQUIRE(c->start(sensors_at(0.0, plan->samples[0])));
    }
    double t = 0;
    int landing_updates = 0;
    while (landing_updates < 5) {
      t += kDt;
      const SensorData s = t < plan->duration() ? sensors_at(t, plan->at(t))
                                                : sensors_q(t, plan->samples.back().q, Joints{});
      const JointCommand a = still.update(s), b = moving.update(s);
      REQUIRE(a.mode == b.mode);
      if (a.mode == ControllerMode::landing) ++landing_updates;
    }
    t += kDt;
    Joints qd{};
    qd.fill(1.0);
    const JointCommand a = still.update(sensors_q(t, plan->samples.back().q, Joints{}));
    const JointCommand b = moving.update(sensors_q(t, plan->samples.back().q, qd));
    for (int j = 0; j < kJoints; ++j) CHECK(b.tau[j] - a.tau[j] == Approx(-p.kd_land[j % 3]));
  }
  // Runs the plan to touchdown at period h, then holds the sensors at q_hold for `landing_s`;
  // returns the robot time of the last tracking update and the commands of the landing phase.
  auto land = [&](const ControllerParameters& p, double h, const Joints& q_hold, double landing_s,
                  double* last_tracking, std::vector<std::pair<double, JointCommand>>* out) {
    JumpController c(p);
    c.publish(plan);
    REQUIRE(c.start(sensors_at(0.0, plan->samples[0])));
    double t = 0;
    *last_tracking = 0;
    while (true) {
      t += h;
      SensorData s = t < plan->duration() ? sensors_at(t, plan->at(t)) : sensors_q(t, q_hold);
      const JointCommand cmd = c.update(s);
      if (cmd.mode == ControllerMode::tracking) {
        *last_tracking = t;
        continue;
      }
      REQUIRE(cmd.mode == ControllerMode::landing);
      out->emplace_back(t, cmd);
      if (t > *last_tracking + landing_s) break;
    }
  };

  SECTION("the target converges to landing_pose") {
    const ControllerParameters p = test_params();
    double tl = 0;
    std::vector<std::pair<double, JointCommand>> cmds;
    land(p, kDt, p.landing_pose, 2.0, &tl, &cmds);
    // Held at the landing pose: the torque first pulls towards the plan's last pose, then
    // vanishes as the target reaches landing_pose.
    double early = 0;
    for (double v : cmds[10].second.tau) early = std::max(early, std::abs(v));
    CHECK(early > 1.0);
    for (double v : cmds.back().second.tau) CHECK(v == Approx(0.0).margin(1e-6));

    // Held elsewhere: the torque settles at kp_land·(landing_pose − q).
    Joints q_hold = p.landing_pose;
    for (int j = 0; j < kJoints; ++j) q_hold[j] += 0.05 * ((j % 4) - 1.5);
    cmds.clear();
    land(p, kDt, q_hold, 2.0, &tl, &cmds);
    for (int j = 0; j < kJoints; ++j)
      CHECK(cmds.back().second.tau[j] ==
            Approx(p.kp_land[j % 3] * (p.landing_pose[j] - q_hold[j])).margin(1e-6));
  }
  SECTION("landing_pose unset (all zero): the target stays at the plan's last pose") {
    ControllerParameters p = test_params();
    p.landing_pose = Joints{};
    double tl = 0;
    std::vector<std::pair<double, JointCommand>> cmds;
    const Joints q_hold = per_joint(kStand);
    land(p, kDt, q_hold, 2.0, &tl, &cmds);
    for (int j = 0; j < kJoints; ++j)
      CHECK(cmds.back().second.tau[j] ==
            Approx(p.kp_land[j % 3] * (q_last[j] - q_hold[j])).margin(1e-6));
  }
  SECTION("landing_hold_s keeps the target at the touchdown pose, then the filter runs") {
    ControllerParameters p = test_params();
    p.landing_tau_cutoff_hz = 0;
    p.landing_hold_s = 0.05;
    const Joints q_hold = per_joint(kStand);
    double tl = 0;
    std::vector<std::pair<double, JointCommand>> cmds;
    land(p, kDt, q_hold, 0.3, &tl, &cmds);
    int held = 0, moved = 0;
    for (const auto& [t, cmd] : cmds) {
      const double since = t - plan->duration();
      for (int j = 0; j < kJoints; ++j) {
        const double at_touchdown = p.kp_land[j % 3] * (q_last[j] - q_hold[j]);
        INFO("t " << t << " joint " << j);
        if (since < p.landing_hold_s - 1e-9)
          REQUIRE(cmd.tau[j] == Approx(at_touchdown).margin(1e-9));
      }
      if (since < p.landing_hold_s - 1e-9) ++held;
      if (since > p.landing_hold_s + 0.1) {
        ++moved;
        // The target has moved most of the way to landing_pose by then.
        for (int j = 0; j < kJoints; ++j)
          if (std::abs(q_last[j] - p.landing_pose[j]) > 0.05)
            CHECK(std::abs(cmd.tau[j] - p.kp_land[j % 3] * (p.landing_pose[j] - q_hold[j])) <
                  0.2 * std::abs(p.kp_land[j % 3] * (q_last[j] - p.landing_pose[j])));
      }
    }
    CHECK(held >= 20);
    CHECK(moved > 0);
  }
  SECTION("the target filter runs on the actual period") {
    ControllerParameters p = test_params();
    p.landing_tau_cutoff_hz = 0;  // no torque filter: the command shows the target directly
    const Joints q_hold = per_joint(kStand);
    for (double h : {0.002, 0.005, 0.0125}) {
      double tl = 0;
      std::vector<std::pair<double, JointCommand>> cmds;
      land(p, h, q_hold, 0.3, &tl, &cmds);
      for (const auto& [t, cmd] : cmds) {
        const double decay = std::exp(-2.0 * kPi * p.landing_q_cutoff_hz * (t - tl));
        for (int j = 0; j < kJoints; ++j) {
          const double target = p.landing_pose[j] + (q_last[j] - p.landing_pose[j]) * decay;
          INFO("period " << h << " t " << t << " joint " << j);
          REQUIRE(cmd.tau[j] == Approx(p.kp_land[j % 3] * (target - q_hold[j])).margin(1e-9));
        }
      }
    }
  }
  SECTION("landing_pose outside the joint range is refused at start") {
    ControllerParameters p = test_params();
    p.landing_pose[2] = 0.0;  // FR knee below 0.3
    JumpController c(p);
    c.publish(plan);
    CHECK_FALSE(c.start(sensors_at(0.0, plan->samples[0])));
    CHECK_THAT(c.fault(), Contains("landing_pose"));
  }
}
