#pragma once
// The obstacle file of `dlc_plan --obstacles` read on the robot side (no planner, no Eigen):
// {"obstacles": [{"u": [u0, u1], "z": [z0, z1]}, ...]} or a bare array of such rectangles, in the
// jump plane (u along the heading from the start CoM, z world height).
#include <string>

#include "dlc.pb.h"

namespace dlc::client {

// Appends the file's rectangles to terrain's obstacles. Throws std::runtime_error naming the file
// and the entry on an unreadable file, bad JSON, a missing or non-numeric bound, or an interval
// that is not finite with min < max (the same rules as the planner's reader).
void read_obstacle_file(const std::string& path, dlc::v1::Terrain* terrain);

}  // namespace dlc::client
