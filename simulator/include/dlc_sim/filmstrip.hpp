#pragma once
// Offscreen MuJoCo rendering (EGL surfaceless context, no display needed) of a row of snapshots
// into one PNG, like the paper's Fig. 6.
#include <mujoco/mujoco.h>

#include <string>
#include <vector>

namespace dlc::sim {

struct Snapshot {
  double t = 0;
  std::vector<double> qpos;
};

// Renders each snapshot from the side and writes them left to right into path (PNG). Throws
// std::runtime_error when no offscreen context can be made or the file cannot be written.
void write_filmstrip(const mjModel* model, const std::vector<Snapshot>& snapshots,
                     const std::string& path, int frame_width = 320, int frame_height = 240);

}  // namespace dlc::sim
