#pragma once
// The target grid of the pre-motion library: which target fields of a motion vary, over which
// range (the motion's catalogue range) and with which step. This is the one place to extend when a
// motion gains target fields (y, roll, yaw, terrain): add the field to library_grid_fields() and
// to the accessors in library_grid.cpp.
#include <string>
#include <vector>

#include "dlc/motion.hpp"

namespace dlc {

// Step of the angle fields (pitch, roll, yaw) per metre of length step: a 0.05 m grid samples
// angles every 0.1 rad (5.7 degrees).
constexpr double kAngleStepPerLengthStep = 2.0;  // rad per m
constexpr double kDefaultLibraryStep = 0.05;     // m

struct GridField {
  std::string name;  // target field: x, y, z, roll, pitch, yaw, apex
  Interval range;    // the motion's range of the field
  double step = 0;   // requested step; the grid spacing is range width / intervals, never larger
  std::size_t points = 1;
  double value(std::size_t i) const;  // i-th grid value, both range ends included
};

// The fields of a motion's target that vary over its range (a range with min == max pins the
// field: it keeps the motion's default and is not listed). length_step is the step of the length
// fields (x, y, z, apex) in m; angle fields use length_step * kAngleStepPerLengthStep rad.
std::vector<GridField> library_grid_fields(const MotionSpec& motion, double length_step);

// Every grid target of the motion, the first field varying slowest. Pinned fields keep the
// motion's default target value. Every target passes motion.validate().
std::vector<Target> library_grid(const MotionSpec& motion, double length_step);

// Stable entry id of a target: the motion and the value of every varying field, e.g.
// "front_jump/x0.600_z0.280" (3 decimals; grids finer than 1 mm are not supported).
std::string library_entry_id(const MotionSpec& motion, const Target& target);

// Euclidean distance between two targets over all target fields (x, y, z and apex when both have
// one in m; roll, pitch and yaw in rad divided by kAngleStepPerLengthStep, so one grid step of an
// angle counts as much as one of a length). Fields pinned by a motion are equal and do not count.
double target_distance(const Target& a, const Target& b);

// A target field by name (one of x, y, z, roll, pitch, yaw, apex); throws on an unknown name.
double target_field(const Target& t, const std::string& field);
void set_target_field(Target& t, const std::string& field, double value);

}  // namespace dlc
