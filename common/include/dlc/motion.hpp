#pragma once
// Motion catalogue: contact schedule, target range, T-space and C-space modes of each motion,
// loaded from library_data/motions.yaml so a motion is data plus (at most) one schedule in code.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "dlc_types/landing_mode.hpp"

namespace dlc {

enum class ContactMode { four_feet, rear_pair, front_pair };
const char* to_string(ContactMode mode);
ContactMode contact_mode_from_string(const std::string& s);  // throws on unknown

// The motion kinds; what each one is (names, planes, pushing pairs) is registered in
// motion_kind.hpp. Contact schedules in plane terms: "front" is the pair at larger u (the leading
// pair: the body's front pair in the sagittal plane, the left pair for a jump to the left), "rear"
// the other one.
enum class Schedule { four_then_rear, four_then_front, four_then_four };
// The base plane of a motion (jump_plane.hpp): sagittal e_u = +x, coronal e_u = +y; yaw: the
// sagittal plane with the body turning about the vertical (a yaw spin, tangential foot forces).
enum class PlaneKind { sagittal, coronal, yaw };
// The feet a motion lands on (never unspecified in a catalogue row).
using Landing = types::LandingMode;

struct Interval {
  double min = 0, max = 0;
  bool contains(double v, double tol = 1e-9) const { return v >= min - tol && v <= max + tol; }
};

// The CoM state at touchdown requested by the user (world frame). apex only for apex motions.
struct Target {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  std::optional<double> apex;
};

// The part of a motion the leg kinematics and the constraint terms read. They are given the jump
// setup, not the motion, so the setup carries a copy of these (JumpSetup::motion) and the
// catalogue row is their one declaration.
struct MotionSettings {
  // Leg swing in the air, as shares of each leg's time in the air: fold to the tuck pose, hold
  // it (to pass a window's lower bar), unfold to the landing pose; the rest is held at the landing
  // pose so the legs are settled at touchdown.
  double swing_tuck = 0.4, swing_hold = 0.0, swing_extend = 0.4;
  // The folded leg pose held in the air (abad, hip, knee in rad), when the motion needs a tighter
  // or other fold than the robot's stance.tuck_joints (a window's opening). Absent = the robot's.
  std::optional<std::array<double, 3>> swing_pose;
  // Largest trunk pitch rate at touchdown the landing can absorb (rad/s): a four-foot landing
  // that still pitches forward hits with the front feet first and tips over (group 5).
  double max_touchdown_pitch_rate = 1e9;
  // m kept between the robot (body box, leg points) and the obstacles, beyond contact: room for
  // the difference between the planned and the flown trajectory (constraint group 5).
  double obstacle_clearance = 0.0;
  // Share of each joint's torque limit the plan leaves to the controller's feedback (constraint
  // group 4 on the fine grid: |τ| ≤ (1 − reserve)·limit). A push planned to the limit saturates
  // the motors once the feedback adds to it, and the jump falls short.
  double torque_reserve = 0.0;
};

struct MotionSpec {
  std::string name;
  std::string description;
  PlaneKind plane = PlaneKind::sagittal;
  // The template may also be used in the base plane turned by π (a side jump to the right is the
  // left one mirrored; a left side-flip is the right one mirrored).
  bool mirror = false;
  Schedule schedule = Schedule::four_then_rear;
  Landing landing = Landing::four_feet;
  std::array<ContactMode, 3> waypoint_modes{};
  std::array<Interval, 3> t_space{};
  // Search window (u, z, θ relative to the stand-pose CoM and the ground) of each waypoint,
  // intersected with the C-space: the motion's own part of Ω_C (a back-flip takes off nose-up and
  // high, a front jump crouches first). Absent = the whole C-space.
  std::array<std::optional<std::array<Interval, 3>>, 3> search_window{};
  // Target range in plane coordinates: u along the plane, z (and apex) above the landing
  // ground, θ about the plane axis. A range with min == max pins the field.
  Interval range_u, range_z, range_theta;
  // rad: how far the jump plane may turn off the motion's base plane (or its mirror) within the
  // documented range ("jumping in any direction"; range.turn). 0 = only the base plane.
  double range_turn = 0.0;
  std::optional<Interval> range_apex;  // present ⇔ the motion is specified by its apex height
  Target default_target;
  // Platform motions: the terrain a request gets when it gives none (landing ground height
  // relative to the start ground, and the edge), and the range of landing heights the motion is
  // documented for.
  std::optional<double> default_ground_land, default_edge;
  std::optional<Interval> range_ground_land;
  // Default obstacles (a window motion): rectangles in the jump plane, u then z.
  std::vector<std::array<Interval, 2>> default_obstacles;
  // Leg swing, landing limit and margins: what the jump setup carries.
  MotionSettings settings;
  double energy_ref = 50;  // J: the energy cost's reference in the fitness (jump_evaluation.hpp)
  // s: how far ahead of the hips (per m/s of touchdown speed) the landing feet go, when the
  // motion needs other than the robot's default (a sideways landing has a narrow support base).
  std::optional<double> landing_foot_lead;
  // s: how long before a leg's planned lift-off the robot plays its swing (the plan file's
  // controller.liftoff_lead_s). A loaded contact takes milliseconds to unload, so a leg released
  // at the planned instant still pushes and the robot flies higher and further than planned; the
  // long forward jumps need the lead, a flip's last push does not.
  double liftoff_lead = 0.0;
  // m: the landing feet touch down this much further out to the side than under their hips, in
  // the body frame (a wider support for a landing that still rolls). 0 = under the hips.
  double landing_foot_spread = 0.0;
  // DE population NP for this motion when the request asks for fewer (PlannerParameters::
  // population): a motion that plans cold (platform, no library entries) over a wide range needs
  // the wider first sample; 0 = the request's NP.
  std::size_t min_population = 0;
  // Restart the DE after this many generations without a feasible plan (PlannerParameters::
  // restart_generations) when the request does not set its own: a motion whose search stalls on
  // an infeasible pocket more often than it needs long runs; 0 = never.
  std::size_t restart_generations = 0;

  bool uses_apex() const { return range_apex.has_value(); }
  // A platform or window motion: planned for its own terrain or obstacles, so it has no entries in
  // the flat-ground pre-motion library.
  bool has_own_terrain() const {
    return default_ground_land.has_value() || !default_obstacles.empty();
  }
  // Empty when the target fits the motion on flat ground with an automatic plane; otherwise a
  // message naming the field and the range (resolve_jump_plane in jump_plane.hpp).
  std::string validate(const Target& t) const;
};

class MotionCatalogue {
 public:
  static MotionCatalogue load(const std::string& path);  // throws naming file and key
  static std::string default_path();
  const MotionSpec& get(const std::string& name) const;  // throws "unknown motion ..."
  bool contains(const std::string& name) const { return motions_.count(name) > 0; }
  std::vector<std::string> names() const;
  // The robot the catalogue is tuned for (its `robot` key): the planner loads
  // robots/<robot>.yaml and cspace/<robot>/, the simulator sim/<robot>.xml.
  const std::string& robot() const { return robot_; }

 private:
  std::map<std::string, MotionSpec> motions_;
  std::string robot_ = "mini_cheetah";
};

}  // namespace dlc
