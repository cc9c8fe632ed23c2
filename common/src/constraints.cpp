#include "dlc/constraints.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace dlc {
namespace {
double over(double v, double limit) {
  return std::max(0.0, v - limit);
}
// Normalisations make the groups' terms comparable: 0.05 m, 1 rad, m·g, the limit itself.
constexpr double kLengthScale = 0.05;
// Clearance kept between leg points (joint centres, foot centre) and obstacles: the foot sphere
// and link radius.
constexpr double kLegRadius = 0.02;
}  // namespace

const char* to_string(ConstraintGroup g) {
  switch (g) {
    case ConstraintGroup::kinematic_reach:
      return "kinematic_reach";
    case ConstraintGroup::configuration:
      return "configuration_space";
    case ConstraintGroup::contact_force:
      return "contact_force";
    case ConstraintGroup::actuator:
      return "actuator_limits";
    case ConstraintGroup::flight:
      return "flight_clearance";
  }
  return "?";
}

double configuration_violation(const ConstraintContext& c, const LegState& leg) {
  if (!leg.contact) return 0.0;
  const RobotModel& m = *c.model;
  const double floor = c.setup->terrain.ground_start + m.min_joint_height;
  return joint_range_excess(m, leg.q, 0.5 * c.margin.fraction) +
         (over(floor, leg.hip.z()) + over(floor, leg.knee.z())) / kLengthScale;
}

double contact_force_violation(const ConstraintContext& c, const LegState& leg) {
  if (!leg.contact) return 0.0;
  const RobotModel& m = *c.model;
  const double weight = m.mass * m.gravity;
  const double fz = leg.force.z();
  const double ft = std::hypot(leg.force.x(), leg.force.y());
  const double mu = m.mu * (1.0 - c.margin.fraction);
  // A pull of 1e-4 of the weight (9 mN) is rounding where a push ends, not a violation.
  return (over(-1e-4 * weight, fz) + over(ft, mu * std::max(fz, 0.0))) / weight;
}

double actuator_violation(const ConstraintContext& c, const LegState& leg) {
  const RobotModel& m = *c.model;
  const double keep = 1.0 - c.margin.fraction;
  const double keep_torque = keep * (1.0 - c.setup->motion.torque_reserve);
  double v = 0;
  for (int j = 0; j < 3; ++j) {
    v += over(std::abs(leg.tau[j]), keep_torque * m.torque_limit[j]) / m.torque_limit[j];
    v += over(std::abs(leg.qd[j]), keep * m.joint_speed_limit) / m.joint_speed_limit;
  }
  return v;
}

double swing_leg_violation(const ConstraintContext& c, const LegState& leg) {
  if (leg.contact) return 0.0;
  const RobotModel& m = *c.model;
  double v = joint_range_excess(m, leg.q, 0.5 * c.margin.fraction);
  const double keep = 1.0 - c.margin.fraction;
  for (int j = 0; j < 3; ++j)
    v += over(std::abs(leg.qd[j]), keep * m.joint_speed_limit) / m.joint_speed_limit;
  const Terrain& t = c.setup->terrain;
  const JumpPlane& plane = c.setup->plane;
  auto depth = [&](const Eigen::Vector3d& p) {
    return terrain_penetration(t, plane.u_of(p), p.z(),
                               kLegRadius + c.setup->motion.obstacle_clearance);
  };
  // Feet may touch the ground exactly at lift-off and touchdown: a 2 mm tolerance.
  v += (over(depth(leg.foot), 0.002) + depth(leg.knee)) / kLengthScale;
  return v + leg_obstacle_violation(c, leg);
}

double leg_obstacle_violation(const ConstraintContext& c, const LegState& leg) {
  const Terrain& t = c.setup->terrain;
  if (t.obstacles.empty()) return 0.0;
  const JumpPlane& plane = c.setup->plane;
  auto uz = [&](const Eigen::Vector3d& p) { return Eigen::Vector2d(plane.u_of(p), p.z()); };
  // Whole links, not their end points: an obstacle's corner can pass between a knee and a foot.
  const double r = kLegRadius + c.setup->motion.obstacle_clearance;
  return (polygon_obstacle_penetration(t, {uz(leg.hip), uz(leg.knee)}, r) +
          polygon_obstacle_penetration(t, {uz(leg.knee), uz(leg.foot)}, r)) /
         kLengthScale;
}

double body_clearance_violation(const ConstraintContext& c, const RobotState& s) {
  const Eigen::Vector3d half = 0.5 * c.model->body_box;
  const Terrain& t = c.setup->terrain;
  const JumpPlane& plane = c.setup->plane;
  const Eigen::Vector3d& trunk = s.trunk.pos;
  double below = 0;
  std::vector<Eigen::Vector2d> silhouette;
  silhouette.reserve(8);
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                (corner & 4 ? 1 : -1) * half.z());
    const Eigen::Vector3d p = trunk + s.trunk.R * local;
    const double u = plane.u_of(p);
    below = std::max(below, over(t.ground_height(u), p.z()));
    silhouette.emplace_back(u, p.z());
  }
  return (below + polygon_obstacle_penetration(t, silhouette, c.setup->motion.obstacle_clearance)) /
         kLengthScale;
}

double stance_reach_violation(const JumpEventContext& e) {
  const JumpKinematics& kin = *e.jump->kinematics;
  const double t3 = e.jump->profile.t3;
  return (1.0 + kin.reach_excess()) * (1.0 + (t3 - kin.failure_time()) / t3);
}

double landing_reach_violation(const JumpEventContext& e) {
  const LandingPose& landing = e.jump->landing;
  return landing.reachable ? 0.0 : 1.0 + landing.excess;
}

double touchdown_pitch_rate_violation(const JumpEventContext& e) {
  const RobotState& td = e.jump->kinematics->touchdown();
  const double rate = std::abs(e.constraint->setup->plane.axis().dot(td.trunk.omega));
  const double limit = e.constraint->setup->motion.max_touchdown_pitch_rate;
  return rate > limit ? (rate - limit) / limit : 0.0;
}

double touchdown_attitude_violation(const JumpEventContext& e) {
  const double error = e.touchdown_attitude_error;
  return error > kMaxOffAxis ? (error - kMaxOffAxis) / kMaxOffAxis : 0.0;
}

double leg_power(const ConstraintContext& /*c*/, const LegState& leg) {
  if (!leg.contact) return 0.0;
  return std::abs(leg.tau[0] * leg.qd[0]) + std::abs(leg.tau[1] * leg.qd[1]) +
         std::abs(leg.tau[2] * leg.qd[2]);
}

}  // namespace dlc
