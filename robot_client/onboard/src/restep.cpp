#include "dlc_onboard/restep.hpp"

#include <algorithm>
#include <cmath>

#include "dlc_types/constants.hpp"

namespace dlc::onboard {
namespace {

using robot::Vec3;

using types::kPi;
constexpr double kOverGoal = 0.7;  // share of a swing by which the foot is over its goal

std::array<Vec3, robot::kLegs> feet_of(const robot::LegGeometry& geometry, const Joints& q) {
  std::array<Vec3, robot::kLegs> feet{};
  for (int leg = 0; leg < robot::kLegs; ++leg)
    feet[leg] = geometry.foot_from_trunk(leg, robot::leg_joints(q, leg));
  return feet;
}

// 3u² − 2u³: from 0 to 1 with zero slope at both ends.
double smoothstep(double u) {
  return u * u * (3 - 2 * u);
}

Vec3 lerp(const Vec3& a, const Vec3& b, double w) {
  return {a[0] + w * (b[0] - a[0]), a[1] + w * (b[1] - a[1]), a[2] + w * (b[2] - a[2])};
}

}  // namespace

double footprint_error(const robot::LegGeometry& geometry, const Joints& q, const Joints& stand) {
  const auto now = feet_of(geometry, q), goal = feet_of(geometry, stand);
  double worst = 0;
  for (int leg = 0; leg < robot::kLegs; ++leg)
    worst = std::max(worst, std::hypot(now[leg][0] - goal[leg][0], now[leg][1] - goal[leg][1]));
  return worst;
}

Restep::Restep(const robot::LegGeometry& geometry, const Joints& q, const Joints& stand,
               const RestepParameters& params, double t0)
    : geometry_(geometry), p_(params), start_q_(q), t0_(t0) {
  Key key;
  key.feet = feet_of(geometry, q);
  keys_.push_back(key);
  const auto goal = feet_of(geometry, stand);
  std::vector<std::pair<double, int>> far;
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    const double e = std::hypot(key.feet[leg][0] - goal[leg][0], key.feet[leg][1] - goal[leg][1]);
    if (e > p_.tolerance) far.emplace_back(e, leg);
  }
  if (far.empty()) return;
  std::sort(far.begin(), far.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  for (const auto& [error, leg] : far) {
    order_.push_back(leg);
    // Away from the foot's stand position, horizontally.
    const double r = std::hypot(goal[leg][0], goal[leg][1]);
    key.shift = {-p_.shift * goal[leg][0] / r, -p_.shift * goal[leg][1] / r, 0.0};
    key.swing_leg = -1;
    key.duration = p_.shift_time;
    keys_.push_back(key);
    // The foot keeps its own ground height (the trunk is level: every foot's is the same).
    key.feet[leg] = {goal[leg][0], goal[leg][1], key.feet[leg][2]};
    key.swing_leg = leg;
    key.duration = p_.swing_time;
    keys_.push_back(key);
  }
  // Back over the new footprint, and up or down into the stand height.
  key.feet = goal;
  key.shift = {};
  key.swing_leg = -1;
  key.duration = p_.shift_time;
  keys_.push_back(key);
  for (std::size_t k = 1; k < keys_.size(); ++k) duration_ += keys_[k].duration;
}

std::size_t Restep::segment_at(double t, double* begin) const {
  *begin = t0_;
  std::size_t k = 1;
  while (k + 1 < keys_.size() && t >= *begin + keys_[k].duration) *begin += keys_[k++].duration;
  return k;
}

Joints Restep::joints_at(double t, const Joints* measured, bool* reachable) const {
  if (keys_.size() < 2) return start_q_;
  double begin = 0;
  const std::size_t k = segment_at(t, &begin);
  const Key& a = keys_[k - 1];
  const Key& b = keys_[k];
  const double u = b.duration > 0 ? std::clamp((t - begin) / b.duration, 0.0, 1.0) : 1.0;
  const double w = smoothstep(u);
  const Vec3 shift = lerp(a.shift, b.shift, w);
  Joints q = start_q_;
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    Vec3 foot = lerp(a.feet[leg], b.feet[leg], w);
    if (leg == b.swing_leg) {
      // The foot is over its goal before it comes down (a trunk that sags towards it on three
      // feet meets the ground early), and straight down from there.
      foot = lerp(a.feet[leg], b.feet[leg], smoothstep(std::min(u / kOverGoal, 1.0)));
      foot[2] += p_.lift * std::sin(kPi * w);
    }
    Vec3 in_trunk{foot[0] - shift[0], foot[1] - shift[1], foot[2] - shift[2]};
    if (leg == b.swing_leg && measured) {
      // Placed where the ground is, as the stance feet show it: the trunk lags its shift and
      // leans towards the lifted foot (the stance legs give), and a foot placed in the trunk's
      // commanded frame lands a centimetre short and inwards.
      const Vec3 d = stance_offset(a, b, w, shift, *measured);
      for (int i = 0; i < 3; ++i) in_trunk[i] += d[i];
    }
    Vec3 leg_q = robot::leg_joints(start_q_, leg);
    if (!geometry_.joints_for_foot(leg, in_trunk, leg_q)) *reachable = false;
    for (int j = 0; j < 3; ++j) q[3 * leg + j] = leg_q[j];
  }
  return q;
}

Vec3 Restep::stance_offset(const Key& a, const Key& b, double w, const Vec3& shift,
                           const Joints& measured) const {
  Vec3 d{};
  int n = 0;
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    if (leg == b.swing_leg) continue;
    const Vec3 want = lerp(a.feet[leg], b.feet[leg], w);
    const Vec3 is = geometry_.foot_from_trunk(leg, robot::leg_joints(measured, leg));
    for (int i = 0; i < 3; ++i) d[i] += is[i] - (want[i] - shift[i]);
    ++n;
  }
  for (double& v : d) v /= n;
  d[2] = 0;  // the height is the ground's: the swing comes down until it meets it
  return d;
}

Restep::Target Restep::at(double t, const Joints& measured) const {
  Target target;
  target.q = joints_at(t, &measured, &target.reachable);
  // Joint rates by a central difference: the IK has no closed-form rate.
  constexpr double h = 1e-3;
  bool ignored = true;
  const Joints before = joints_at(t - h, &measured, &ignored);
  const Joints after = joints_at(t + h, &measured, &ignored);
  for (int j = 0; j < robot::kJoints; ++j) target.qd[j] = (after[j] - before[j]) / (2 * h);
  target.stance.fill(true);
  if (keys_.size() < 2 || t < t0_ || done(t)) return target;
  double begin = 0;
  const int swing = keys_[segment_at(t, &begin)].swing_leg;
  if (swing >= 0) target.stance[swing] = false;
  return target;
}

}  // namespace dlc::onboard
