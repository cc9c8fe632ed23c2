#pragma once
// The vertical plane a jump is planned in (docs/planner.md). The planar model works in plane
// coordinates s = (u, z, θ): u along the plane's horizontal direction e_u (from the start CoM),
// z world height, θ the body's rotation about the plane axis a = e_z × e_u. The sagittal plane
// is e_u = +x (a = +y, θ = pitch); the coronal plane is e_u = ±y (a = ∓x, θ = ∓roll). A turned
// plane (heading ψ: e_u = (cos ψ, sin ψ, 0)) jumps in any direction with the same model; see
// docs/motions.md for where that is exact and where it is an approximation.
#include <Eigen/Core>
#include <optional>
#include <string>

#include "dlc/motion.hpp"

namespace dlc {

struct JumpPlane {
  double heading = 0;  // ψ: yaw of e_u in the world (the robot starts facing +x)
  // θ is a turn about the vertical (yaw spin) instead of a rotation about e_z × e_u.
  bool vertical_axis = false;

  Eigen::Vector3d e_u() const;   // horizontal direction of the jump
  Eigen::Vector3d axis() const;  // a = e_z × e_u, the rotation axis of θ
  // World point of plane coordinates (u, z); the plane passes through the start CoM (x = y = 0).
  Eigen::Vector3d to_world(double u, double z) const;
  double u_of(const Eigen::Vector3d& p) const;   // plane coordinate u of a world point
  double n_of(const Eigen::Vector3d& p) const;   // signed distance of a world point from the plane
  Eigen::Matrix3d rotation(double theta) const;  // body orientation for a plane angle θ
};

// The heading of a base plane: 0 (sagittal) or π/2 (coronal); mirrored adds π.
double base_heading(PlaneKind plane, bool mirrored = false);
// The base plane of a motion kind (heading, and the vertical axis of a yaw motion).
JumpPlane base_plane(PlaneKind plane, bool mirrored = false);

// The plane and plane-coordinate target of a request. The motion's template (its ranges in plane
// coordinates) applies in the motion's base plane (0 for sagittal, +π/2 for coronal), turned by
// the heading, or mirrored (base + π) when the motion allows it.
struct PlaneResolution {
  JumpPlane plane;
  double u = 0, z = 0, theta = 0;  // target in plane coordinates
  bool mirrored = false;
};
// Empty string on success; otherwise why the target does not fit the motion (field and range).
// heading: the requested plane heading; absent = the base plane, or the plane through the
// target when the target is off the base plane.
// ground_land: the landing ground height (the z and apex ranges are relative to it).
// enforce_ranges = false accepts a target outside the motion's documented range (the planner
// then reports whether the robot can do it), as long as it lies on a plane of the motion.
std::string resolve_jump_plane(const MotionSpec& motion, const Target& target,
                               std::optional<double> heading, double ground_land,
                               PlaneResolution* out, bool enforce_ranges = true);
// The world target of plane coordinates (inverse of resolve_jump_plane's mapping).
Target world_target(const MotionSpec& motion, const JumpPlane& plane, bool mirrored, double u,
                    double z, double theta, std::optional<double> apex);

}  // namespace dlc
