#pragma once
// A robot's name: it names files (robots/<name>.yaml, cspace/<name>/, sim/<name>.xml), so it is
// a plain file name, lower-case letters, digits, _ and - only.
#include <string_view>

namespace dlc::types {

inline constexpr const char* kRobotNameRule = "lower-case letters, digits, _ and -";

inline bool is_robot_name(std::string_view name) {
  return !name.empty() && name.front() != '.' &&
         name.find_first_not_of("abcdefghijklmnopqrstuvwxyz0123456789_-") == std::string_view::npos;
}

}  // namespace dlc::types
