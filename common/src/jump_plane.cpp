#include "dlc/jump_plane.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>

#include "dlc/motion_kind.hpp"
#include "dlc_types/constants.hpp"

namespace dlc {
namespace {

using types::kPi;
constexpr double kOnPlane = 1e-3;  // m: a target this close to the plane is on it

double wrap(double a) {
  return std::remainder(a, 2 * kPi);
}

std::string fmt(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

std::string range_error(const std::string& field, double v, const Interval& r) {
  if (!std::isfinite(v)) return field + " is not a finite number";
  if (!r.contains(v, 1e-6))
    return field + " = " + fmt(v) + " is outside the range [" + fmt(r.min) + ", " + fmt(r.max) +
           "]";
  return {};
}

}  // namespace

double base_heading(PlaneKind plane, bool mirrored) {
  const double base = plane_kind_info(plane).base_heading;
  return mirrored ? wrap(base + kPi) : base;
}

JumpPlane base_plane(PlaneKind plane, bool mirrored) {
  JumpPlane p{base_heading(plane, mirrored)};
  p.vertical_axis = plane_kind_info(plane).vertical_axis;
  return p;
}

Eigen::Vector3d JumpPlane::e_u() const {
  return {std::cos(heading), std::sin(heading), 0.0};
}

Eigen::Vector3d JumpPlane::axis() const {
  if (vertical_axis) return {0.0, 0.0, 1.0};
  return {-std::sin(heading), std::cos(heading), 0.0};
}

Eigen::Vector3d JumpPlane::to_world(double u, double z) const {
  return {u * std::cos(heading), u * std::sin(heading), z};
}

double JumpPlane::u_of(const Eigen::Vector3d& p) const {
  return p.x() * std::cos(heading) + p.y() * std::sin(heading);
}

double JumpPlane::n_of(const Eigen::Vector3d& p) const {
  return -p.x() * std::sin(heading) + p.y() * std::cos(heading);
}

Eigen::Matrix3d JumpPlane::rotation(double theta) const {
  return Eigen::AngleAxisd(theta, axis()).toRotationMatrix();
}

std::string resolve_jump_plane(const MotionSpec& m, const Target& t, std::optional<double> heading,
                               double ground_land, PlaneResolution* out, bool enforce_ranges) {
  for (double v : {t.x, t.y, t.z, t.roll, t.pitch, t.yaw})
    if (!std::isfinite(v)) return "the target has a non-finite field";
  if (heading && !std::isfinite(*heading)) return "the heading is not a finite number";
  const PlaneKindInfo& kind = plane_kind_info(m.plane);
  // The target angles other than θ must be 0: the plane does not move them.
  const auto still = [&](double Target::*angle) { return angle != kind.theta_field.member; };
  if (still(&Target::yaw) && t.yaw != 0)
    return "yaw = " + fmt(t.yaw) + " must be 0 (" + m.name + " does not turn)";
  if (still(&Target::roll) && t.roll != 0)
    return "roll = " + fmt(t.roll) + " must be 0 (sagittal motion)";
  if (still(&Target::pitch) && t.pitch != 0)
    return "pitch = " + fmt(t.pitch) + " must be 0 (" + m.name + " lands level)";
  if (m.uses_apex() && !t.apex) return "apex is required for " + m.name;
  if (!m.uses_apex() && t.apex) return "apex is not a parameter of " + m.name;
  if (t.apex && enforce_ranges) {
    if (auto e = range_error("apex", *t.apex - ground_land, *m.range_apex); !e.empty())
      return e + " (apex above the landing ground)";
  }
  // Without range enforcement, the on-plane candidate closest to its base plane is the fallback.
  std::optional<PlaneResolution> fallback;
  double fallback_turn = 1e9;

  std::string first_error, turn_error;
  bool found = false;
  double best_turn = 1e9;
  for (bool mirrored : {false, true}) {
    if (mirrored && !m.mirror) continue;
    const double base = base_heading(m.plane, mirrored);
    // θ read from its target field, and the names of u and θ for the range messages.
    const double theta_sign = kind.theta_sign_in(mirrored);
    const double theta = theta_sign * (t.*kind.theta_field.member);
    const std::string th_name = (theta_sign < 0 ? "-" : "") + std::string(kind.theta_field.name);
    const std::string u_along_base = (mirrored ? "-" : "") + std::string(kind.u_field);
    std::vector<double> candidates;
    const double d = std::hypot(t.x, t.y);
    if (heading) {
      candidates.push_back(*heading);
    } else {
      candidates.push_back(base);
      if (d > kOnPlane) {
        candidates.push_back(std::atan2(t.y, t.x));
        candidates.push_back(wrap(std::atan2(t.y, t.x) + kPi));
      }
    }
    for (double psi : candidates) {
      const double turn = std::abs(wrap(psi - base));
      if (turn >= kPi / 2 - 1e-9) continue;  // that is the other (mirrored) plane
      JumpPlane plane{wrap(psi)};
      plane.vertical_axis = kind.vertical_axis;
      const Eigen::Vector3d p(t.x, t.y, 0.0);
      const double u = plane.u_of(p), n = plane.n_of(p);
      const bool turned = turn > 1e-9;
      const std::string u_name = turned ? "distance along the jump plane" : u_along_base;
      std::string e;
      if (std::abs(n) > kOnPlane)
        e = "the target is " + fmt(n) + " m off the jump plane of heading " + fmt(plane.heading) +
            " rad";
      if (e.empty() && turn < fallback_turn) {
        fallback_turn = turn;
        fallback = PlaneResolution{plane, u, t.z, theta, mirrored};
      }
      if (e.empty() && turn > m.range_turn + 1e-9) {
        e = "the jump plane of heading " + fmt(plane.heading) + " rad is turned " + fmt(turn) +
            " rad off " + m.name + "'s plane, outside its range (at most " + fmt(m.range_turn) +
            " rad)";
        if (turn_error.empty()) turn_error = e;
        continue;
      }
      if (e.empty()) e = range_error(u_name, u, m.range_u);
      if (e.empty()) {
        e = range_error("z", t.z - ground_land, m.range_z);
        if (!e.empty()) e += " (CoM height above the landing ground)";
      }
      if (e.empty()) e = range_error(th_name, theta, m.range_theta);
      if (!e.empty()) {
        if (first_error.empty()) first_error = e;
        continue;
      }
      if (!found || turn < best_turn) {
        found = true;
        best_turn = turn;
        *out = PlaneResolution{plane, u, t.z, theta, mirrored};
      }
    }
  }
  if (found) return {};
  if (!enforce_ranges && fallback) {
    *out = *fallback;
    return {};
  }
  if (!turn_error.empty()) return turn_error;  // the target is on a plane, only too far turned
  return first_error.empty() ? "no jump plane fits the target" : first_error;
}

Target world_target(const MotionSpec& m, const JumpPlane& plane, bool mirrored, double u, double z,
                    double theta, std::optional<double> apex) {
  Target t;
  const Eigen::Vector3d p = plane.to_world(u, z);
  t.x = std::abs(p.x()) < 1e-12 ? 0.0 : p.x();
  t.y = std::abs(p.y()) < 1e-12 ? 0.0 : p.y();
  t.z = z;
  const PlaneKindInfo& kind = plane_kind_info(m.plane);
  t.*kind.theta_field.member = kind.theta_sign_in(mirrored) * theta;
  t.apex = apex;
  return t;
}

}  // namespace dlc

namespace dlc {
std::string MotionSpec::validate(const Target& t) const {
  PlaneResolution r;
  return resolve_jump_plane(*this, t, std::nullopt, 0.0, &r);
}
}  // namespace dlc
