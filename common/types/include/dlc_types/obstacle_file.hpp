#pragma once
// The obstacle file of `dlc_plan --obstacles` and `dlc_client --obstacles`, parsed once for the
// planner and the robot side (no Eigen): {"obstacles": [{"u": [u0, u1], "z": [z0, z1]}, ...]} or
// a bare array of such rectangles, in the jump plane (u along the heading from the start CoM, z
// world height). The planner converts the rectangles to its Terrain, the client to the request's;
// dlc_plan's sequence file has such a list per jump.
#include <cmath>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>
#include <vector>

#include "dlc_types/json_file.hpp"

namespace dlc::types {

// An obstacle: a rectangle in the jump plane, u_min < u_max and z_min < z_max, all finite.
struct Rectangle {
  double u_min = 0, u_max = 0, z_min = 0, z_max = 0;
};

// The rectangles of a parsed obstacle list: an array of {"u": [min, max], "z": [min, max]}, or
// an object with such an array 'obstacles'. context starts every message (e.g. "obstacle file
// <path>"). Throws std::runtime_error "<context>: expected an array 'obstacles'" on another
// document, and "<context>: obstacles[<i>]: ..." on an entry whose 'u' or 'z' is missing, not two
// numbers, not finite or not min < max.
inline std::vector<Rectangle> obstacles_from_json(const nlohmann::json& doc,
                                                  const std::string& context) {
  const nlohmann::json& list =
      doc.is_object() && doc.contains("obstacles") ? doc["obstacles"] : doc;
  if (!list.is_array()) throw std::runtime_error(context + ": expected an array 'obstacles'");
  std::vector<Rectangle> out;
  out.reserve(list.size());
  for (std::size_t i = 0; i < list.size(); ++i) {
    const std::string where = context + ": obstacles[" + std::to_string(i) + "]";
    const nlohmann::json& o = list[i];
    const auto read = [&](const char* key, double& min, double& max) {
      if (!o.is_object() || !o.contains(key) || !o[key].is_array() || o[key].size() != 2 ||
          !o[key][0].is_number() || !o[key][1].is_number())
        throw std::runtime_error(where + ": '" + key + "' must be [min, max]");
      min = o[key][0].get<double>();
      max = o[key][1].get<double>();
      if (!std::isfinite(min) || !std::isfinite(max) || !(min < max))
        throw std::runtime_error(where + ": '" + key + "' must be finite with min < max");
    };
    Rectangle r;
    read("u", r.u_min, r.u_max);
    read("z", r.z_min, r.z_max);
    out.push_back(r);
  }
  return out;
}

// The rectangles of the obstacle file at path. Throws std::runtime_error "obstacle file <path>:
// ..." when it cannot be opened, is not JSON or as obstacles_from_json.
inline std::vector<Rectangle> read_obstacle_file(const std::string& path) {
  return obstacles_from_json(read_json_file(path, "obstacle file"), "obstacle file " + path);
}

}  // namespace dlc::types
