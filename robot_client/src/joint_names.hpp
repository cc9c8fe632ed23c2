#pragma once
// Names of the 12 joints for messages, leg order FR FL HR HL, joint order abad hip knee.
#include "dlc_robot/trajectory.hpp"

namespace dlc::robot {

inline const char* joint_name(int j) {
  static const char* const names[kJoints] = {"FR abad", "FR hip",  "FR knee", "FL abad",
                                             "FL hip",  "FL knee", "HR abad", "HR hip",
                                             "HR knee", "HL abad", "HL hip",  "HL knee"};
  return (j >= 0 && j < kJoints) ? names[j] : "?";
}

}  // namespace dlc::robot
