#pragma once
// The terrain's geometry for the planner's constraints: penetration of points and polygons into
// the ground and the obstacles, in the jump plane (jump_plane.hpp). The terrain itself is
// dlc::types::Terrain (dlc_types/terrain.hpp).
#include <Eigen/Core>
#include <optional>
#include <string>
#include <vector>

#include "dlc/motion.hpp"
#include "dlc_types/obstacle_file.hpp"
#include "dlc_types/terrain.hpp"

namespace dlc {

// An obstacle: a rectangle in the jump plane, u_min..u_max along it from the start CoM and
// z_min..z_max world height; the terrain: the grounds, the edge and the obstacles. The same types
// the obstacle file, the plan file and the simulator use.
using Obstacle = types::Rectangle;
using Terrain = types::Terrain;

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
