#pragma once
// The obstacle file of `dlc_client --obstacles` (the format: dlc_types/obstacle_file.hpp) into the
// request's terrain.
#include <string>

#include "dlc.pb.h"

namespace dlc::client {

// Appends the file's rectangles to terrain's obstacles. Throws std::runtime_error naming the file
// and the entry as dlc::types::read_obstacle_file (the planner's reader).
void read_obstacle_file(const std::string& path, dlc::v1::Terrain* terrain);

}  // namespace dlc::client
