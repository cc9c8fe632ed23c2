#pragma once
// The simulated robot's clearance to the terrain's obstacles, measured on MuJoCo's collision
// geoms (not on the planner's points): how close a jump through a window really came.
#include <mujoco/mujoco.h>

#include <limits>
#include <string>

#include "dlc_sim/terrain_scene.hpp"

namespace dlc::sim {

struct ObstacleClearance {
  double distance = std::numeric_limits<double>::infinity();  // m; ≤ 0: touching or inside
  int geom = -1;      // the robot geom closest to an obstacle
  int obstacle = -1;  // index into Terrain::obstacles
};

// The smallest distance between a robot geom (every geom not on the world body) and an obstacle.
// Obstacles are prisms across the jump plane (terrain_scene.hpp), so the distance is taken in
// the plane's (u, z) coordinates: spheres are circles, capsules their axis grown by the radius,
// boxes the hull of their corners, cylinders the hull of 16 points on each end's rim (0.2 mm
// inside the outline at most). Call after mj_forward or mj_step (geom poses).
ObstacleClearance obstacle_clearance(const mjModel* m, const mjData* d, const Terrain& terrain);

}  // namespace dlc::sim
