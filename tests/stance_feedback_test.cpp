// The robot side's leg kinematics and its stance feedback: the kinematics agree with the
// planner's, the feedback is zero on the plan, its foot forces carry the wrench it asks for, and
// the controller applies it only on a side pair of feet.
#include "dlc_robot/stance_feedback.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <memory>
#include <nlohmann/json.hpp>

#include "dlc/kinematics.hpp"
#include "dlc/plan_file.hpp"
#include "dlc/robot_model.hpp"
#include "dlc_robot/controller.hpp"
#include "dlc_robot/leg_geometry.hpp"
#include "test_support.hpp"

namespace {

using dlc::robot::Joints;
using dlc::robot::kJoints;
using dlc::robot::kLegs;
using dlc::robot::LegGeometry;
using dlc::robot::PlanSample;
using dlc::robot::Vec3;

const dlc::RobotModel& model() {
  static const dlc::RobotModel m = dlc::load_robot_model(dlc::default_robot_path());
  return m;
}

LegGeometry geometry() {
  const dlc::RobotModel& m = model();
  LegGeometry g;
  g.hip_offset = {m.hip_offset.x(), m.hip_offset.y(), m.hip_offset.z()};
  g.abad_link = m.l1;
  g.knee_offset_y = m.l4;
  g.thigh = m.l2;
  g.shank = m.l3;
  return g;
}

Joints stand() {
  Joints q{};
  for (int j = 0; j < kJoints; ++j) q[j] = model().stand_joints[j % 3];
  return q;
}

// A plan sample standing level with the CoM 0.28 m above the feet, legs at the stand pose.
PlanSample standing_sample(std::array<bool, kLegs> contact) {
  const LegGeometry g = geometry();
  PlanSample s;
  s.q = stand();
  s.contact = contact;
  s.base_pos = {0.0, 0.0, 0.28};
  for (int leg = 0; leg < kLegs; ++leg) {
    const Vec3 a = g.abad_position(leg);
    const Vec3 f = g.foot_position(leg, {s.q[3 * leg], s.q[3 * leg + 1], s.q[3 * leg + 2]});
    for (int k = 0; k < 3; ++k) s.foot_pos[leg][k] = s.base_pos[k] + a[k] + f[k];
  }
  return s;
}

// The world-frame foot force changes behind joint torques τ = Jᵀ(−Rᵀ Δf) (level body: R = I).
std::array<Eigen::Vector3d, kLegs> forces_of(const Joints& tau, const Joints& q) {
  std::array<Eigen::Vector3d, kLegs> f;
  for (int leg = 0; leg < kLegs; ++leg) {
    const Eigen::Matrix3d J = dlc::foot_jacobian(
        model(), leg, Eigen::Vector3d(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2]));
    const Eigen::Vector3d t(tau[3 * leg], tau[3 * leg + 1], tau[3 * leg + 2]);
    f[leg] = -J.transpose().fullPivLu().solve(t);
  }
  return f;
}

}  // namespace

TEST_CASE("Robot-side leg kinematics agree with the planner's", "[robot][stance]") {
  const LegGeometry g = geometry();
  REQUIRE(g.valid());
  for (int leg = 0; leg < kLegs; ++leg)
    for (const Eigen::Vector3d& q :
         {Eigen::Vector3d(0.0, -0.8, 1.6), Eigen::Vector3d(0.3, -1.2, 2.1),
          Eigen::Vector3d(-0.4, 0.5, 0.9)}) {
      dlc::robot::Mat3 J{};
      const Vec3 p = g.foot_position(leg, {q[0], q[1], q[2]}, &J);
      const Eigen::Vector3d p_ref = dlc::foot_position(model(), leg, q);
      const Eigen::Matrix3d J_ref = dlc::foot_jacobian(model(), leg, q);
      const Eigen::Vector3d abad = model().hip_location(leg);
      const Vec3 a = g.abad_position(leg);
      for (int r = 0; r < 3; ++r) {
        CHECK(p[r] == Approx(p_ref[r]).margin(1e-12));
        CHECK(a[r] == Approx(abad[r]).margin(1e-12));
        for (int c = 0; c < 3; ++c) CHECK(J[r][c] == Approx(J_ref(r, c)).margin(1e-12));
      }
    }
}

TEST_CASE("Stance feedback: nothing on the plan, the asked wrench when off it", "[robot][stance]") {
  const LegGeometry g = geometry();
  dlc::robot::StanceFeedbackGains k;
  k.kp = 30.0;
  k.kd = 2.0;
  k.kp_com = 100.0;
  k.kd_com = 15.0;
  const double mass = model().mass;
  const Joints q = stand(), qd{};

  SECTION("measured state on the plan: zero torques") {
    const PlanSample s = standing_sample({false, true, false, true});
    const Joints tau =
        dlc::robot::stance_feedback_torques(g, k, mass, q, qd, {0, 0, 0}, {0, 0, 0}, s);
    for (double t : tau) CHECK(t == Approx(0.0).margin(1e-9));
  }
  SECTION("four feet: the foot forces sum to the CoM force and make the attitude moment") {
    PlanSample s = standing_sample({true, true, true, true});
    // The plan has the CoM 2 cm further left over its feet, and the body rolling left at
    // 0.5 rad/s; the robot is level and still.
    s.base_pos[1] += 0.02;
    s.base_omega = {0.5, 0.0, 0.0};
    const Joints tau =
        dlc::robot::stance_feedback_torques(g, k, mass, q, qd, {0, 0, 0}, {0, 0, 0}, s);
    const auto f = forces_of(tau, q);
    Eigen::Vector3d F = Eigen::Vector3d::Zero(), M = Eigen::Vector3d::Zero();
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d p(s.foot_pos[leg][0] - 0.0, s.foot_pos[leg][1] - 0.0,
                              s.foot_pos[leg][2] - 0.28);
      F += f[leg];
      M += p.cross(f[leg]);
    }
    // The CoM force: m·kp_com·Δc towards the plan (+y); the moment: kd·Δω about +x.
    CHECK(F.x() == Approx(0.0).margin(1e-3));
    CHECK(F.y() == Approx(mass * 100.0 * 0.02).epsilon(1e-3));
    CHECK(F.z() == Approx(0.0).margin(1e-3));
    CHECK(M.x() == Approx(2.0 * 0.5).epsilon(1e-3));
    CHECK(M.y() == Approx(0.0).margin(1e-3));
    CHECK(M.z() == Approx(0.0).margin(1e-3));
  }
  SECTION("a body rolled right of the plan gets a moment rolling it left") {
    const PlanSample s = standing_sample({true, true, true, true});
    dlc::robot::StanceFeedbackGains only_attitude = k;
    only_attitude.kp_com = only_attitude.kd_com = 0.0;
    only_attitude.kd = 0.0;
    // Measured roll −0.1 (right side down), plan level: the correction is +kp·0.1 about x. The
    // legs are re-expressed in the rolled body, so compare the forces in the world frame.
    const double roll = -0.1;
    const Joints tau = dlc::robot::stance_feedback_torques(g, only_attitude, mass, q, qd,
                                                           {roll, 0, 0}, {0, 0, 0}, s);
    const auto f_body = forces_of(tau, q);  // body frame: R = Rx(roll)
    const Eigen::Matrix3d R = Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()).toRotationMatrix();
    Eigen::Vector3d M = Eigen::Vector3d::Zero();
    for (int leg = 0; leg < kLegs; ++leg) {
      const Eigen::Vector3d p =
          R * (model().hip_location(leg) +
               dlc::foot_position(model(), leg,
                                  Eigen::Vector3d(q[3 * leg], q[3 * leg + 1], q[3 * leg + 2])));
      M += p.cross(R * f_body[leg]);
    }
    CHECK(M.x() == Approx(30.0 * 0.1).epsilon(1e-3));
    CHECK(M.y() == Approx(0.0).margin(1e-3));
  }
}

TEST_CASE("JumpController adds each pair's own stance feedback, none on four feet",
          "[robot][stance]") {
  using Contact = std::array<bool, kLegs>;
  for (const Contact contact :
       {Contact{false, true, false, true}, Contact{true, false, true, false},
        Contact{false, false, true, true}, Contact{true, true, false, false},
        Contact{true, true, true, true}}) {
    auto plan = std::make_shared<dlc::robot::JointTrajectory>();
    plan->motion = "stance";
    plan->dt = 0.002;
    plan->feasible = true;
    plan->robot.velocity_limit = 27.0;
    for (int j = 0; j < kJoints; ++j) {
      plan->robot.torque_limit[j] = 100.0;
      plan->robot.joint_min[j] = model().joint_min[j % 3];
      plan->robot.joint_max[j] = model().joint_max[j % 3];
    }
    plan->robot.geometry = geometry();
    plan->robot.mass = model().mass;
    plan->has_body_state = true;
    for (int i = 0; i < 50; ++i) {
      PlanSample s = standing_sample(contact);
      s.t = i * plan->dt;
      plan->samples.push_back(s);
    }
    REQUIRE(plan->validate().empty());
    dlc::robot::ControllerParameters p;
    p.landing_pose = stand();
    dlc::robot::JumpController c(p);
    c.publish(plan);
    dlc::robot::SensorData sensors;
    sensors.q = stand();
    REQUIRE(c.start(sensors));
    sensors.time = 0.01;
    sensors.rpy = {-0.1, 0.0, 0.0};  // rolled off the plan; joints on it
    const dlc::robot::JointCommand cmd = c.update(sensors);
    REQUIRE(cmd.mode == dlc::robot::ControllerMode::tracking);
    const bool four_feet = contact[0] + contact[1] + contact[2] + contact[3] == 4;
    const bool side_pair = contact[0] != contact[1];
    // The side pair's CoM term sees the roll through the legs; the end pair's attitude term
    // sees it from the IMU. Four feet: the end pair's gains would act, the controller adds none.
    const dlc::robot::StanceFeedbackGains& gains =
        side_pair ? p.side_pair_feedback : p.end_pair_feedback;
    const Joints expected = dlc::robot::stance_feedback_torques(
        plan->robot.geometry, gains, plan->robot.mass, sensors.q, sensors.qd, sensors.rpy,
        sensors.gyro, plan->at(0.01));
    double difference = 0;
    for (int j = 0; j < kJoints; ++j) {
      CHECK(cmd.tau[j] == Approx(four_feet ? 0.0 : expected[j]).margin(1e-9));
      difference += std::abs(expected[j]);
    }
    CHECK(difference > 0.1);  // the feedback itself is not zero here

    // The IMU's heading is its own: a robot that starts facing 1.2 rad in the IMU's frame gets
    // the same command (the feedback compares yaw relative to the start, not the IMU's zero).
    dlc::robot::JumpController turned(p);
    turned.publish(plan);
    dlc::robot::SensorData at_start;
    at_start.q = stand();
    at_start.rpy = {0.0, 0.0, 1.2};
    REQUIRE(turned.start(at_start));
    dlc::robot::SensorData rolled = sensors;
    rolled.rpy = {-0.1, 0.0, 1.2};
    const dlc::robot::JointCommand turned_cmd = turned.update(rolled);
    REQUIRE(turned_cmd.mode == dlc::robot::ControllerMode::tracking);
    for (int j = 0; j < kJoints; ++j) CHECK(turned_cmd.tau[j] == Approx(cmd.tau[j]).margin(1e-9));
  }
}

TEST_CASE("load_plan_file: leg geometry and mass are read, and bad ones refused by key",
          "[robot][stance]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  nlohmann::ordered_json doc = dlc::plan_to_json(ctx.model, dlc_test::default_plan("vertical_jump"),
                                                 1.0 / ctx.model.control_rate_hz);
  dlc_test::TempDir dir("stance_plan");
  const std::string good = dir.file("good.json");
  dlc_test::write_text(good, doc.dump());
  dlc::robot::JointTrajectory tr;
  REQUIRE(dlc::robot::load_plan_file(good, &tr) == "");
  CHECK(tr.has_stance_model());
  CHECK(tr.robot.geometry.shank == Approx(ctx.model.l3));
  CHECK(tr.robot.mass == Approx(ctx.model.mass));
  // The robot's stance feedback compares the trunk (plan/2 base_pos) with its legs.
  CHECK(tr.samples[10].base_pos[2] == Approx(doc["samples"][10]["base_pos"][2].get<double>()));

  doc["robot"]["links"]["thigh"] = -0.2;
  const std::string bad = dir.file("bad.json");
  dlc_test::write_text(bad, doc.dump());
  CHECK_THAT(dlc::robot::load_plan_file(bad, &tr),
             Catch::Contains("robot.links") && Catch::Contains("positive"));
  doc["robot"]["links"]["thigh"] = ctx.model.l2;
  doc["robot"]["mass"] = 0.0;
  dlc_test::write_text(bad, doc.dump());
  CHECK_THAT(dlc::robot::load_plan_file(bad, &tr), Catch::Contains("robot.mass"));
}
