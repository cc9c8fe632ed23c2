#pragma once
// The ground and obstacles of a jump, in the jump plane (jump_plane.hpp): the ground is at
// ground_start for u < edge and at ground_land from the edge on (a desk to jump onto, or the end
// of a platform to jump down from); obstacles are rectangles in (u, z), as wide across the plane
// as the robot (a window is one rectangle above and one below the opening).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dlc/motion.hpp"
#include "dlc_types/obstacle_file.hpp"

namespace dlc {

// An obstacle: a rectangle in the jump plane, u_min..u_max along it from the start CoM and
// z_min..z_max world height (the same type the obstacle file, the plan file and the simulator use).
using Obstacle = types::Rectangle;

struct Terrain {
  double ground_start = 0;     // world z of the ground the robot starts on
  double ground_land = 0;      // world z of the ground it lands on
  std::optional<double> edge;  // u where the ground changes; needed when the heights differ
  // Which side of the edge the landing ground is on: +1 from the edge on (u ≥ edge), −1 up to
  // it (u ≤ edge, a back-flip down from a platform behind it). Set from the target by the
  // planner.
  int land_side = 1;
  std::vector<Obstacle> obstacles;

  bool flat() const { return ground_start == ground_land && obstacles.empty(); }
  double ground_height(double u) const {
    return edge && land_side * (u - *edge) >= 0 ? ground_land : ground_start;
  }
  // Empty when consistent (finite, ordered intervals, an edge when the heights differ).
  std::string validate() const;
};

// Obstacles from an obstacle file (dlc::types::read_obstacle_file: {"obstacles": [{"u": [u0, u1],
// "z": [z0, z1]}, ...]} or a bare array of such rectangles). Throws naming the file and the entry.
std::vector<Obstacle> load_obstacles_json(const std::string& path);

// Penetration depth (m, ≥ 0) of a world point into the terrain along the plane: below the ground
// at its u, plus for each obstacle grown by `obstacle_margin` with rounded corners (a point with a
// radius): obstacle_margin minus the point's distance to the obstacle (plus the distance to its
// nearest side when inside). 0 when clear.
double terrain_penetration(const Terrain& terrain, double u, double z, double obstacle_margin = 0);
// Penetration depth of a convex polygon (plane coordinates, any vertex order) into the obstacle
// rectangles grown by `obstacle_margin` with rounded corners, summed over obstacles: the margin
// minus the polygon's distance to the rectangle when apart, the margin plus the smallest overlap
// over the separating axes when they overlap.
double polygon_obstacle_penetration(const Terrain& terrain, const std::vector<Eigen::Vector2d>& pts,
                                    double obstacle_margin = 0);

}  // namespace dlc
