#pragma once
// The feet a jump lands on: a motion's catalogue `landing`, the plan file's
// controller.landing_mode and the wire's ControllerHints.landing_mode.
#include <optional>
#include <string_view>

namespace dlc::types {

enum class LandingMode {
  unspecified,  // a plan file or response that predates the field
  four_feet,
  rear_pair,  // the hind legs alone (the two-leg jump, landing pitch −π/2)
};

// "unspecified", "four_feet", "rear_pair".
inline const char* to_string(LandingMode mode) {
  switch (mode) {
    case LandingMode::four_feet:
      return "four_feet";
    case LandingMode::rear_pair:
      return "rear_pair";
    case LandingMode::unspecified:
      break;
  }
  return "unspecified";
}

// The mode named "four_feet" or "rear_pair"; nothing for any other text.
inline std::optional<LandingMode> landing_mode_from_string(std::string_view name) {
  if (name == "four_feet") return LandingMode::four_feet;
  if (name == "rear_pair") return LandingMode::rear_pair;
  return std::nullopt;
}

}  // namespace dlc::types
