#pragma once
// Motion catalogue: contact schedule, target range, T-space and C-space modes of each motion,
// loaded from library_data/motions.yaml so a motion is data plus (at most) one schedule in code.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace dlc {

enum class ContactMode { four_feet, rear_pair, front_pair };
const char* to_string(ContactMode mode);
ContactMode contact_mode_from_string(const std::string& s);  // throws on unknown

enum class Schedule { four_then_rear, four_then_front, four_then_four };
enum class Landing { four_feet, rear_pair };

struct Interval {
  double min = 0, max = 0;
  bool contains(double v, double tol = 1e-9) const { return v >= min - tol && v <= max + tol; }
};

// The CoM state at touchdown requested by the user (world frame). apex only for apex motions.
struct Target {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  std::optional<double> apex;
};

struct MotionSpec {
  std::string name;
  std::string description;
  Schedule schedule = Schedule::four_then_rear;
  Landing landing = Landing::four_feet;
  std::array<ContactMode, 3> waypoint_modes{};
  std::array<Interval, 3> t_space{};
  // Search window (x, z, pitch relative to the stand-pose CoM x and the ground) of each waypoint,
  // intersected with the C-space: the motion's own part of Ω_C (a back-flip takes off nose-up and
  // high, a front jump crouches first). Absent = the whole C-space.
  std::array<std::optional<std::array<Interval, 3>>, 3> search_window{};
  Interval range_x, range_z, range_pitch;
  std::optional<Interval> range_apex;  // present ⇔ the motion is specified by its apex height
  Target default_target;
  double energy_ref = 50;
  // Largest trunk pitch rate at touchdown the landing can absorb (rad/s): a four-foot landing
  // that still pitches forward hits with the front feet first and tips over (group 5).
  double max_touchdown_pitch_rate = 1e9;

  bool uses_apex() const { return range_apex.has_value(); }
  // Empty when the target is valid; otherwise a message naming the field and the range.
  std::string validate(const Target& t) const;
};

class MotionCatalogue {
 public:
  static MotionCatalogue load(const std::string& path);  // throws naming file and key
  static std::string default_path();
  const MotionSpec& get(const std::string& name) const;  // throws "unknown motion ..."
  bool contains(const std::string& name) const { return motions_.count(name) > 0; }
  std::vector<std::string> names() const;

 private:
  std::map<std::string, MotionSpec> motions_;
};

}  // namespace dlc
