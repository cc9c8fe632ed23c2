#pragma once
// Offscreen MuJoCo rendering (EGL surfaceless context, no display needed) of a row of snapshots
// into one PNG, like the paper's Fig. 6.
#include <mujoco/mujoco.h>

#include <array>
#include <optional>
#include <string>
#include <vector>

namespace dlc::sim {

struct Snapshot {
  double t = 0;
  std::vector<double> qpos;
};

// Where the fixed camera looks: from the side of the jump plane, framing the base path of every
// snapshot and the extra points (terrain: the edge, the obstacles).
struct FilmstripView {
  double heading = 0;  // rad, direction of the jump plane (the camera looks across it)
  double ground = 0;   // lowest ground height, m
  std::vector<std::array<double, 3>> keep_in_view;  // world points
  // The plan's target trunk position (world), marked in every frame: a disc on the landing
  // ground under it and a ball at the trunk's height.
  std::optional<std::array<double, 3>> target;
  double target_ground = 0;  // m, the ground under the target
};

// Renders each snapshot from the side and writes them left to right into path (PNG). Throws
// std::runtime_error when no offscreen context can be made or the file cannot be written.
void write_filmstrip(const mjModel* model, const std::vector<Snapshot>& snapshots,
                     const std::string& path, int frame_width = 320, int frame_height = 240,
                     const FilmstripView& view = {});

}  // namespace dlc::sim
