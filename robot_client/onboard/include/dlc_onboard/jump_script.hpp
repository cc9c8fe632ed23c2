#pragma once
// The commands a session runs: jumps, each a motion and a target relative to where the robot
// stands when that jump starts (x forward, y left along its heading; fields as dlc_plan's flags;
// a field left out takes the motion's default). From a script file
//   {"jumps": [{"motion": "front_jump", "target": {"x": 0.5}}, {"motion": "yaw_spin",
//              "target": {"yaw": 1.57}, "heading": 0.0}, ...]}
// or from a stream, one jump object per line (blank lines and lines starting with # skipped).
#include <optional>
#include <string>
#include <vector>

#include "dlc_types/target_request.hpp"

namespace dlc::onboard {

using JumpTarget = types::TargetRequest;

struct JumpCommand {
  std::string motion;
  JumpTarget target;
  std::optional<double> heading;  // yaw of the jump plane, relative to the robot's heading
  std::optional<unsigned long long> seed;
};

// Each throws std::invalid_argument with a message naming where (file, jump index or line) and
// what is wrong: not JSON, no "jumps" list or an empty one, a jump without "motion", an unknown
// key, a target field that is not a finite number.
std::vector<JumpCommand> parse_script(const std::string& text, const std::string& where);
std::vector<JumpCommand> read_script_file(const std::string& path);
// One line of a command stream: nothing for a blank or comment line.
std::optional<JumpCommand> parse_command_line(const std::string& line, const std::string& where);

}  // namespace dlc::onboard
