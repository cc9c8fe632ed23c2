#pragma once
// The motion kinds, registered in one place (common/src/motion_kind.cpp): each base plane and each
// contact schedule is one described entry, and the parser, the jump plane, the C-space tables, the
// library grid and the plan file read the entry instead of branching on the kind. A new kind is
// an enum value in motion.hpp, its row in motion_kind.cpp, its C-space tables (dlc_cspace) and
// the catalogue rows that use it (docs/architecture.md, "Adding a motion kind").
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "dlc/motion.hpp"

namespace dlc {

// A target field by name and by member (the name is the catalogue's and the library ids').
struct TargetField {
  const char* name;
  double Target::*member;
};

struct PlaneKindInfo {
  PlaneKind kind;
  const char* name;            // catalogue `plane:` and C-space table `plane:` value
  const char* plan_file_name;  // the plan file's terrain.plane (informative)
  double base_heading;         // rad: heading ψ of e_u in the base plane (not mirrored)
  // θ turns the body about the vertical (a yaw spin) instead of about a = e_z × e_u; a vertical
  // axis does not flip when the plane is mirrored, so neither does θ.
  bool vertical_axis;
  const char* u_field;  // the target field along the base plane, not mirrored ("x" or "y")
  // The target angle that is θ, and its sign in the base plane: θ = theta_sign · field (the
  // coronal axis a = −x makes θ = −roll); a mirrored plane flips the sign (unless vertical_axis).
  TargetField theta_field;
  double theta_sign;
  const char* cspace_prefix;           // C-space table file: <prefix><contact mode>.yaml
  std::array<Interval, 3> cspace_box;  // (u, z, θ) box the C-space tables are generated over

  // θ's sign relative to its target field in the plane (mirrored or not).
  double theta_sign_in(bool mirrored) const {
    return mirrored && !vertical_axis ? -theta_sign : theta_sign;
  }
};

struct ScheduleInfo {
  Schedule kind;
  const char* name;  // catalogue `schedule:` value
  // The feet on the ground in phase 2 [t1, t2]: both pairs (four_feet), or the one pair that
  // pushes last (rear_pair, front_pair); phase 1 is always on four feet, then the flight.
  ContactMode push_mode;

  // The C-space contact mode of each waypoint s(t1/2), s(t1), s(t2) this schedule implies.
  std::array<ContactMode, 3> waypoint_modes() const {
    return {ContactMode::four_feet, ContactMode::four_feet, push_mode};
  }
};

const PlaneKindInfo& plane_kind_info(PlaneKind kind);
const ScheduleInfo& schedule_info(Schedule schedule);
// Every registered kind, in registry order.
const std::vector<PlaneKind>& plane_kinds();
const std::vector<Schedule>& schedules();
// The kind of a catalogue name; empty when no kind is registered under it.
std::optional<PlaneKind> plane_kind_named(const std::string& name);
std::optional<Schedule> schedule_named(const std::string& name);
// The registered names for messages: "sagittal, coronal or yaw".
std::string plane_kind_names();
std::string schedule_names();

const char* to_string(PlaneKind kind);
const char* to_string(Schedule schedule);

}  // namespace dlc
