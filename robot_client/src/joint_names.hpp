#pragma once
// Names of the 12 joints for messages (dlc_types/legs.hpp).
#include "dlc_types/legs.hpp"

namespace dlc::robot {

using types::joint_name;

}  // namespace dlc::robot
