#pragma once
// Mathematical constants and angle helpers, defined once.
#include <cmath>

namespace dlc::types {

inline constexpr double kPi = 3.14159265358979323846;

// a wrapped into [−π, π] (std::remainder: exact, no accumulated rounding).
inline double wrap_angle(double a) {
  return std::remainder(a, 2 * kPi);
}

}  // namespace dlc::types
