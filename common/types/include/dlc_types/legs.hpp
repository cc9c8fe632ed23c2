#pragma once
// The robot's legs and joints: counts, order and names (the Mini Cheetah's conventions, used by
// every file format, message and log of the project). Legs FR FL HR HL; joints abad, hip, knee
// per leg; joint j of the 12 is joint j % 3 of leg j / 3.

namespace dlc::types {

inline constexpr int kLegs = 4;
inline constexpr int kJointsPerLeg = 3;
inline constexpr int kJoints = kLegs * kJointsPerLeg;

inline const char* leg_name(int leg) {
  static const char* const names[kLegs] = {"FR", "FL", "HR", "HL"};
  return leg >= 0 && leg < kLegs ? names[leg] : "?";
}

// "abad", "hip", "knee".
inline const char* joint_type_name(int k) {
  static const char* const names[kJointsPerLeg] = {"abad", "hip", "knee"};
  return k >= 0 && k < kJointsPerLeg ? names[k] : "?";
}

// "FR abad" ... "HL knee", for messages.
inline const char* joint_name(int j) {
  static const char* const names[kJoints] = {"FR abad", "FR hip",  "FR knee", "FL abad",
                                             "FL hip",  "FL knee", "HR abad", "HR hip",
                                             "HR knee", "HL abad", "HL hip",  "HL knee"};
  return j >= 0 && j < kJoints ? names[j] : "?";
}

}  // namespace dlc::types
