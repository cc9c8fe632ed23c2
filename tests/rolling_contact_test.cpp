// Rolling stance feet (dlc_robot/rolling_contact.hpp) on a planned front jump: the foot centre
// rolls by r times the shank's turn, straight along the ground, and the re-solved joints reach
// exactly the moved centre.
#include "dlc_robot/rolling_contact.hpp"

#include <catch2/catch.hpp>
#include <cmath>

#include "dlc/plan_file.hpp"
#include "dlc_robot/trajectory.hpp"
#include "test_support.hpp"

namespace {

// Body → world for roll, pitch, yaw (Rz Ry Rx), applied to v.
std::array<double, 3> rotate(const std::array<double, 3>& rpy, const std::array<double, 3>& v) {
  const double cr = std::cos(rpy[0]), sr = std::sin(rpy[0]), cp = std::cos(rpy[1]),
               sp = std::sin(rpy[1]), cy = std::cos(rpy[2]), sy = std::sin(rpy[2]);
  return {cy * cp * v[0] + (cy * sp * sr - sy * cr) * v[1] + (cy * sp * cr + sy * sr) * v[2],
          sy * cp * v[0] + (sy * sp * sr + cy * cr) * v[1] + (sy * sp * cr - cy * sr) * v[2],
          -sp * v[0] + cp * sr * v[1] + cp * cr * v[2]};
}

// The foot centre in the world from the sample's trunk pose and leg joints.
std::array<double, 3> foot_centre(const dlc::robot::JointTrajectory& tr,
                                  const dlc::robot::PlanSample& s, int leg) {
  const auto abad = tr.robot.geometry.abad_position(leg);
  const auto p =
      tr.robot.geometry.foot_position(leg, {s.q[3 * leg], s.q[3 * leg + 1], s.q[3 * leg + 2]});
  const auto w = rotate(s.base_rpy, {abad[0] + p[0], abad[1] + p[1], abad[2] + p[2]});
  return {s.base_pos[0] + w[0], s.base_pos[1] + w[1], s.base_pos[2] + w[2]};
}

}  // namespace

TEST_CASE("Rolling feet: the centre moves by r times the shank's turn, the joints reach it",
          "[robot][dynamics]") {
  dlc_test::TempDir dir("rolling_feet");
  const dlc::Plan& plan = dlc_test::default_plan("front_jump");
  REQUIRE(plan.feasible);
  const std::string path = dir.file("front.json");
  dlc::write_json_file(path, dlc::plan_to_json(dlc_test::context().model, plan, 0.002));
  dlc::robot::JointTrajectory tr;
  REQUIRE(dlc::robot::load_plan_file(path, &tr).empty());
  REQUIRE(tr.has_stance_model());
  const double r = tr.robot.geometry.foot_radius;
  REQUIRE(r > 0.01);
  const dlc::robot::JointTrajectory rolled = dlc::robot::with_rolling_feet(tr);
  REQUIRE(rolled.samples.size() == tr.samples.size());
  CHECK(rolled.validate().empty());
  double largest = 0;
  for (int leg = 0; leg < dlc::robot::kLegs; ++leg) {
    INFO("leg " << leg);
    const auto& first = tr.samples.front();
    // The shank's angle about the world y axis: the trunk's pitch minus the hip and knee angles
    // (they turn about −y); a sphere rolling through Δφ about y moves its centre by r Δφ along x.
    const double phi0 = first.base_rpy[1] - first.q[3 * leg + 1] - first.q[3 * leg + 2];
    for (std::size_t k = 0; k < tr.samples.size(); ++k) {
      const auto& s = tr.samples[k];
      if (!s.contact[leg]) break;  // the first stance only
      const auto& o = rolled.samples[k];
      const double phi = s.base_rpy[1] - s.q[3 * leg + 1] - s.q[3 * leg + 2];
      const double d[3] = {o.foot_pos[leg][0] - s.foot_pos[leg][0],
                           o.foot_pos[leg][1] - s.foot_pos[leg][1],
                           o.foot_pos[leg][2] - s.foot_pos[leg][2]};
      CHECK(d[0] == Approx(r * (phi - phi0)).margin(2e-5));  // trapezoid rule on the 2 ms grid
      CHECK(std::abs(d[1]) < 1e-9);                          // sagittal: no sideways roll
      CHECK(d[2] == 0.0);                                    // along the ground
      largest = std::max(largest, std::abs(d[0]));
      // The re-solved joints put the centre where it rolled to; the plan's joints where it was.
      const auto c = foot_centre(rolled, o, leg);
      const auto c0 = foot_centre(tr, s, leg);
      for (int a = 0; a < 3; ++a) {
        CHECK(c[a] == Approx(o.foot_pos[leg][a]).margin(1e-6));
        CHECK(c0[a] == Approx(s.foot_pos[leg][a]).margin(1e-6));
      }
    }
  }
  // A jump's push turns the shanks by tenths of a radian: the roll is millimetres, not nothing.
  CHECK(largest > 0.003);
  CHECK(largest < 0.03);
}
