#include "dlc_onboard/jump_script.hpp"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace dlc::onboard {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& where, const std::string& what) {
  throw std::invalid_argument(where + ": " + what);
}

double finite_number(const json& v, const std::string& where, const std::string& key) {
  if (!v.is_number()) fail(where, "\"" + key + "\" must be a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) fail(where, "\"" + key + "\" must be finite");
  return d;
}

bool is_motion_name(const std::string& s) {
  if (s.empty() || s.size() > 64) return false;
  for (const char c : s)
    if (!((c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_')) return false;
  return true;
}

JumpCommand parse_jump(const json& j, const std::string& where) {
  if (!j.is_object()) fail(where, "a jump must be an object {\"motion\": ..., \"target\": {...}}");
  JumpCommand c;
  for (const auto& [key, value] : j.items()) {
    if (key == "motion") {
      if (!value.is_string() || !is_motion_name(value.get<std::string>()))
        fail(where, "\"motion\" must be a motion name (lower case letters, digits, _)");
      c.motion = value.get<std::string>();
    } else if (key == "target") {
      if (!value.is_object()) fail(where, "\"target\" must be an object");
      for (const auto& [field, v] : value.items()) {
        std::optional<double>* slot = field == "x"       ? &c.target.x
                                      : field == "y"     ? &c.target.y
                                      : field == "z"     ? &c.target.z
                                      : field == "roll"  ? &c.target.roll
                                      : field == "pitch" ? &c.target.pitch
                                      : field == "yaw"   ? &c.target.yaw
                                      : field == "apex"  ? &c.target.apex
                                                         : nullptr;
        if (!slot)
          fail(where, "unknown target field \"" + field + "\" (x, y, z, roll, pitch, yaw, apex)");
        *slot = finite_number(v, where, "target." + field);
      }
    } else if (key == "heading") {
      c.heading = finite_number(value, where, "heading");
    } else if (key == "seed") {
      if (!value.is_number_unsigned()) fail(where, "\"seed\" must be a non-negative integer");
      c.seed = value.get<unsigned long long>();
    } else {
      fail(where, "unknown key \"" + key + "\" (motion, target, heading, seed)");
    }
  }
  if (c.motion.empty()) fail(where, "a jump needs \"motion\"");
  return c;
}

json parse_json(const std::string& text, const std::string& where) {
  try {
    return json::parse(text);
  } catch (const json::parse_error& e) {
    fail(where, std::string("not JSON (") + e.what() + ")");
  }
}

}  // namespace

std::vector<JumpCommand> parse_script(const std::string& text, const std::string& where) {
  const json doc = parse_json(text, where);
  if (!doc.is_object() || !doc.contains("jumps")) fail(where, "a script is {\"jumps\": [...]}");
  for (const auto& [key, value] : doc.items())
    if (key != "jumps") fail(where, "unknown key \"" + key + "\" (a script has only \"jumps\")");
  const json& jumps = doc["jumps"];
  if (!jumps.is_array() || jumps.empty()) fail(where, "\"jumps\" must be a non-empty list");
  std::vector<JumpCommand> out;
  for (std::size_t i = 0; i < jumps.size(); ++i)
    out.push_back(parse_jump(jumps[i], where + ": jump " + std::to_string(i + 1)));
  return out;
}

std::vector<JumpCommand> read_script_file(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::invalid_argument(path + ": cannot read the script");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_script(text.str(), path);
}

std::optional<JumpCommand> parse_command_line(const std::string& line, const std::string& where) {
  const auto first = line.find_first_not_of(" \t\r");
  if (first == std::string::npos || line[first] == '#') return std::nullopt;
  return parse_jump(parse_json(line, where), where);
}

}  // namespace dlc::onboard
