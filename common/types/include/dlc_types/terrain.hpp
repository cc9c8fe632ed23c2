#pragma once
// The ground and obstacles of a jump, in the jump plane (no Eigen): the ground is at ground_start
// for u before the edge and at ground_land from it on (a desk to jump onto, the end of a platform
// to jump down from); obstacles are rectangles in (u, z), as wide across the plane as the robot (a
// window is one rectangle above and one below the opening). The planner plans for it, the plan
// file carries it (PlanTerrain adds the plane's direction), the simulator builds its scene from it.
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "dlc_types/obstacle_file.hpp"

namespace dlc::types {

struct Terrain {
  double ground_start = 0;     // world z of the ground the robot starts on
  double ground_land = 0;      // world z of the ground it lands on
  std::optional<double> edge;  // u where the ground changes; needed when the heights differ
  // Which side of the edge the landing ground is on: +1 from the edge on (u ≥ edge), −1 up to
  // it (u ≤ edge, a back-flip down from a platform behind it). Set from the target by the
  // planner.
  int land_side = 1;
  std::vector<Rectangle> obstacles;  // u along the jump plane from the start CoM, z world height

  bool flat() const { return ground_start == ground_land && obstacles.empty(); }
  double ground_height(double u) const {
    return edge && land_side * (u - *edge) >= 0 ? ground_land : ground_start;
  }
  double ground_min() const { return ground_start < ground_land ? ground_start : ground_land; }
  // Empty when consistent (finite, ordered intervals, an edge when the heights differ), else what
  // is wrong.
  std::string validate() const {
    if (!std::isfinite(ground_start) || !std::isfinite(ground_land))
      return "terrain: ground heights must be finite";
    if (std::abs(ground_land - ground_start) > 1.0)
      return "terrain: the landing ground is more than 1 m from the start ground";
    if (edge && !std::isfinite(*edge)) return "terrain: the edge must be finite";
    if (ground_start != ground_land && !edge)
      return "terrain: an edge is needed when the start and landing grounds differ";
    const auto finite_interval = [](double min, double max) {
      return std::isfinite(min) && std::isfinite(max) && min < max;
    };
    for (std::size_t i = 0; i < obstacles.size(); ++i)
      if (!finite_interval(obstacles[i].u_min, obstacles[i].u_max) ||
          !finite_interval(obstacles[i].z_min, obstacles[i].z_max))
        return "terrain: obstacle " + std::to_string(i) + " needs finite u and z with min < max";
    return {};
  }
};

}  // namespace dlc::types
