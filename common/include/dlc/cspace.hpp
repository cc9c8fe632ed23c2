#pragma once
// Configuration space Ω_C per plane and contact mode (paper §III-C): planar CoM poses (u, z, θ)
// relative to the stand-pose CoM and the ground, on a 50³ grid; a cell is feasible when every
// contact leg's IK at the cell centre is within the joint ranges and the hip and knee are above the
// ground. Stored as a bitset with its box, grid size and the robot-model hash (dlc.cspace/1, YAML).
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dlc/jump_plane.hpp"
#include "dlc/jump_profile.hpp"
#include "dlc/motion.hpp"

namespace dlc {

struct CSpaceBox {
  std::array<Interval, 3> axis;  // x, z, θ
  std::array<int, 3> cells{50, 50, 50};
};
// The plane kind's (u, z, θ) box (motion_kind.hpp) at 50 cells an axis.
CSpaceBox default_cspace_box(PlaneKind plane = PlaneKind::sagittal);

// The feasibility predicate of one pose (x, z, θ relative to the stance origin).
bool pose_in_cspace(const RobotModel& model, const JumpSetup& stance, ContactMode mode, double x,
                    double z, double theta);

class CSpaceGrid {
 public:
  static CSpaceGrid generate(const RobotModel& model, PlaneKind plane, ContactMode mode,
                             const CSpaceBox& box);
  // Throws naming the file on a wrong format, checksum, size or robot-model hash.
  static CSpaceGrid load(const std::string& path, const std::string& expected_model_hash);
  void save(const std::string& path) const;  // temp file + rename

  ContactMode mode() const { return mode_; }
  PlaneKind plane() const { return plane_; }
  const CSpaceBox& box() const { return box_; }
  const std::string& model_hash() const { return model_hash_; }
  std::size_t cell_count() const { return bits_.size(); }
  std::size_t feasible_count() const;
  bool feasible(std::size_t cell) const { return bits_[cell]; }
  std::size_t cell_of(double x, double z, double theta) const;  // clamps to the box
  std::array<double, 3> cell_center(std::size_t cell) const;
  std::array<Interval, 3> cell_bounds(std::size_t cell) const;
  // Bounding box of the feasible cells (the DE search box when the C-space is used).
  const std::array<Interval, 3>& feasible_bounds() const { return feasible_bounds_; }
  // Moves a pose into the nearest feasible cell (grid metric), to the closest point of that cell.
  void project(double* x, double* z, double* theta) const;

 private:
  void finish();  // derives the nearest-feasible table and bounds after bits_ are set
  ContactMode mode_ = ContactMode::four_feet;
  PlaneKind plane_ = PlaneKind::sagittal;
  CSpaceBox box_;
  std::string model_hash_;
  std::vector<bool> bits_;
  std::vector<std::int32_t> nearest_;
  std::array<Interval, 3> feasible_bounds_{};
};

// Table file name of a plane and mode: the plane kind's prefix, then <mode>.yaml (sagittal:
// <mode>.yaml, coronal: coronal_<mode>.yaml; motion_kind.hpp).
std::string cspace_table_name(PlaneKind plane, ContactMode mode);

// The tables of a robot (every registered plane kind × three modes), from DIR/<table name>.
class CSpaceSet {
 public:
  static CSpaceSet load(const std::string& dir, const RobotModel& model);
  static std::string default_dir(const RobotModel& model);
  const CSpaceGrid& get(PlaneKind plane, ContactMode mode) const;
  const CSpaceGrid& get(ContactMode mode) const { return get(PlaneKind::sagittal, mode); }

 private:
  std::map<std::pair<PlaneKind, ContactMode>, CSpaceGrid> grids_;
};

}  // namespace dlc
