#include "dlc/library_grid.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "dlc/motion_kind.hpp"

namespace dlc {

double GridField::value(std::size_t i) const {
  if (points <= 1) return range.min;
  if (i + 1 >= points) return range.max;
  const double v = range.min + (range.max - range.min) * static_cast<double>(i) /
                                   static_cast<double>(points - 1);
  return std::round(v * 1e9) / 1e9;  // -0.1, not -0.09999999999999998
}

std::vector<GridField> library_grid_fields(const MotionSpec& motion, double length_step) {
  if (!(length_step >= 0.001 && length_step <= 10))
    throw std::invalid_argument("library grid step must be within [0.001, 10] m");
  const double angle_step = length_step * kAngleStepPerLengthStep;
  // Every target field with a catalogue range, in id order. New target fields go here.
  // The grid is laid in the motion's base plane (not mirrored): u and θ are the plane kind's
  // target fields (x and pitch in the sagittal plane, y and −roll in the coronal one).
  const PlaneKindInfo& kind = plane_kind_info(motion.plane);
  const Interval theta_range = kind.theta_sign < 0
                                   ? Interval{-motion.range_theta.max, -motion.range_theta.min}
                                   : motion.range_theta;
  std::vector<GridField> candidates{{kind.u_field, motion.range_u, length_step},
                                    {"z", motion.range_z, length_step},
                                    {kind.theta_field.name, theta_range, angle_step}};
  if (motion.range_apex) candidates.push_back({"apex", *motion.range_apex, length_step});
  std::vector<GridField> fields;
  for (GridField f : candidates) {
    const double width = f.range.max - f.range.min;
    if (!(width > 1e-12)) continue;  // pinned
    f.points = static_cast<std::size_t>(std::ceil(width / f.step - 1e-9)) + 1;
    fields.push_back(f);
  }
  return fields;
}

std::vector<Target> library_grid(const MotionSpec& motion, double length_step) {
  const std::vector<GridField> fields = library_grid_fields(motion, length_step);
  std::size_t total = 1;
  for (const GridField& f : fields) total *= f.points;
  std::vector<Target> targets;
  targets.reserve(total);
  for (std::size_t k = 0; k < total; ++k) {
    Target t = motion.default_target;
    std::size_t rest = k;
    for (std::size_t j = fields.size(); j-- > 0;) {
      set_target_field(t, fields[j].name, fields[j].value(rest % fields[j].points));
      rest /= fields[j].points;
    }
    if (const std::string err = motion.validate(t); !err.empty())
      throw std::logic_error("library grid target invalid for " + motion.name + ": " + err);
    targets.push_back(t);
  }
  return targets;
}

std::string library_entry_id(const MotionSpec& motion, const Target& target) {
  std::string id = motion.name + "/";
  // The fields varying at the default step; the set of varying fields does not depend on it.
  const std::vector<GridField> fields = library_grid_fields(motion, kDefaultLibraryStep);
  if (fields.empty()) return id + "default";
  for (std::size_t j = 0; j < fields.size(); ++j) {
    char buf[64];
    double v = target_field(target, fields[j].name);
    if (std::fabs(v) < 5e-4) v = 0.0;  // no "-0.000"
    std::snprintf(buf, sizeof buf, "%s%s%.3f", j ? "_" : "", fields[j].name.c_str(), v);
    id += buf;
  }
  return id;
}

double target_distance(const Target& a, const Target& b) {
  double s = 0;
  for (const char* f : {"x", "y", "z"}) {
    const double d = target_field(a, f) - target_field(b, f);
    s += d * d;
  }
  for (const char* f : {"roll", "pitch", "yaw"}) {
    const double d = (target_field(a, f) - target_field(b, f)) / kAngleStepPerLengthStep;
    s += d * d;
  }
  if (a.apex && b.apex) s += (*a.apex - *b.apex) * (*a.apex - *b.apex);
  return std::sqrt(s);
}

double target_field(const Target& t, const std::string& field) {
  if (field == "x") return t.x;
  if (field == "y") return t.y;
  if (field == "z") return t.z;
  if (field == "roll") return t.roll;
  if (field == "pitch") return t.pitch;
  if (field == "yaw") return t.yaw;
  if (field == "apex") return t.apex.value_or(0.0);
  throw std::invalid_argument("unknown target field '" + field + "'");
}

void set_target_field(Target& t, const std::string& field, double value) {
  if (field == "x")
    t.x = value;
  else if (field == "y")
    t.y = value;
  else if (field == "z")
    t.z = value;
  else if (field == "roll")
    t.roll = value;
  else if (field == "pitch")
    t.pitch = value;
  else if (field == "yaw")
    t.yaw = value;
  else if (field == "apex")
    t.apex = value;
  else
    throw std::invalid_argument("unknown target field '" + field + "'");
}

}  // namespace dlc
