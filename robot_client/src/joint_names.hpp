#pragma once
// For messages: the names of the 12 joints (dlc_types/legs.hpp) and numbers.
#include <sstream>
#include <string>

#include "dlc_types/legs.hpp"

namespace dlc::robot {

using types::joint_name;

// v with 9 significant digits.
inline std::string message_number(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

}  // namespace dlc::robot
