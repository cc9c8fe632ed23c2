#include "dlc/constraints.hpp"

#include <algorithm>
#include <cmath>

namespace dlc {
namespace {
double over(double v, double limit) {
  return std::max(0.0, v - limit);
}
// Normalisations make the groups' terms comparable: 0.05 m, 1 rad, m·g, the limit itself.
constexpr double kLengthScale = 0.05;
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

double kinematic_reach_violation(const LegState& leg) {
  return leg.contact && !leg.ik_ok ? 1.0 + leg.ik_excess : 0.0;
}

double configuration_violation(const ConstraintContext& c, const LegState& leg) {
  if (!leg.contact || !leg.ik_ok) return 0.0;
  const RobotModel& m = *c.model;
  const double floor = c.setup->ground_start + m.min_joint_height;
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
  return (over(0.0, fz) + over(ft, mu * std::max(fz, 0.0))) / weight;
}

double actuator_violation(const ConstraintContext& c, const LegState& leg) {
  if (!leg.ik_ok) return 0.0;
  const RobotModel& m = *c.model;
  const double keep = 1.0 - c.margin.fraction;
  double v = 0;
  for (int j = 0; j < 3; ++j) {
    v += over(std::abs(leg.tau[j]), keep * m.torque_limit[j]) / m.torque_limit[j];
    v += over(std::abs(leg.qd[j]), keep * m.joint_speed_limit) / m.joint_speed_limit;
  }
  return v;
}

double swing_leg_violation(const ConstraintContext& c, const LegState& leg, double ground_z) {
  if (leg.contact) return 0.0;
  const RobotModel& m = *c.model;
  double v = joint_range_excess(m, leg.q, 0.5 * c.margin.fraction);
  const double keep = 1.0 - c.margin.fraction;
  for (int j = 0; j < 3; ++j)
    v += over(std::abs(leg.qd[j]), keep * m.joint_speed_limit) / m.joint_speed_limit;
  // Feet may touch the ground exactly at lift-off and touchdown: a 2 mm tolerance.
  v += (over(ground_z - 0.002, leg.foot.z()) + over(ground_z, leg.knee.z())) / kLengthScale;
  return v;
}

double body_clearance_violation(const ConstraintContext& c, const RobotState& s, double ground_z) {
  const Eigen::Vector3d half = 0.5 * c.model->body_box;
  double lowest = 1e9;
  for (int corner = 0; corner < 8; ++corner) {
    const Eigen::Vector3d local((corner & 1 ? 1 : -1) * half.x(), (corner & 2 ? 1 : -1) * half.y(),
                                (corner & 4 ? 1 : -1) * half.z());
    lowest = std::min(lowest, (s.R * local).z());
  }
  return over(ground_z, s.com.pos.z + lowest) / kLengthScale;
}

double leg_power(const LegState& leg) {
  if (!leg.contact || !leg.ik_ok) return 0.0;
  return std::abs(leg.tau[0] * leg.qd[0]) + std::abs(leg.tau[1] * leg.qd[1]) +
         std::abs(leg.tau[2] * leg.qd[2]);
}

}  // namespace dlc
