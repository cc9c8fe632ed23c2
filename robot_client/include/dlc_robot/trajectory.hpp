#pragma once
// The joint trajectory the robot plays: what it keeps of a plan file or of a plan received over
// UDP. Indexed by time, not by tick.
#include <string>
#include <vector>

#include "dlc_robot/robot_description.hpp"
#include "dlc_types/landing_mode.hpp"
#include "dlc_types/plan_sample.hpp"

namespace dlc::robot {

// The robot plays the plan's own samples (dlc_types/plan_sample.hpp). It once kept a compact
// copy without the fields it does not read (base_quat, com_*, h_ang, grf): they cost 200 bytes a
// sample (696 against 496), about 0.1 MB for a plan of 500 to 700 samples, not worth a second
// type and the field by field copies into it. A received plan fills every field; the plan file
// reader fills t, q, qd, tau, contact and, with has_body_state, the trunk (base_pos, base_rpy,
// base_vel, base_omega; plan/1's com_*) and foot_pos; read as a PlanFile (plan_file.hpp), a
// plan/2 file's samples also get the whole robot (com_pos, com_vel, h_ang) where they have it.
using types::PlanSample;

// The largest swing lead a plan may ask for (s): more would release a leg mid-push.
constexpr double kMaxLiftoffLead = 0.02;

// The feet a plan lands on (the plan file's controller.landing_mode).
using types::LandingMode;

struct JointTrajectory {
  std::string motion;
  double dt = 0.002;
  std::vector<PlanSample>
      samples;  // t from 0 to touchdown, uniformly dt apart (last may be closer)
  // The plan's robot block: the limits per joint; the stand pose, where a landing settles (absent
  // from older plan files: has_stand_joints false); the leg geometry (robot.links) and the mass,
  // which older plan files lack.
  RobotDescription robot;
  bool feasible = false;
  // s: each leg plays its swing this long before its planned lift-off (the plan file's
  // controller.liftoff_lead_s; absent: 0). ControllerParameters::liftoff_lead_s overrides it.
  double liftoff_lead_s = 0;
  // The feet it lands on (controller.landing_mode); unspecified in plan files that predate it.
  LandingMode landing_mode = LandingMode::unspecified;
  // Optional (older plan files lack it): the planned trunk state per sample (samples[].base_* or
  // plan/1 com_*, and foot_pos). With it, the leg geometry and the mass the controller adds its
  // stance feedback (stance_feedback.hpp); without, it plays the joints as they are.
  bool has_body_state = false;
  bool has_stance_model() const {
    return has_body_state && robot.geometry.valid() && robot.mass > 0;
  }

  double duration() const { return samples.empty() ? 0.0 : samples.back().t; }
  // Linear interpolation of every number of the samples at plan time t ∈ [0, duration] (base_quat
  // renormalised); contact of the sample at or before t.
  PlanSample at(double t) const;
  // Empty when the trajectory can be played; otherwise why not (no samples, non-finite values,
  // non-monotonic time or off the dt grid, a torque, speed or joint value outside the plan's own
  // limits, limits not set ...).
  // Out-of-range data is refused, never clamped.
  std::string validate() const;
};

// The trajectory of the plan file at path (dlc.plan/1 or dlc.plan/2; the rest of the file:
// load_plan_file of a PlanFile, plan_file.hpp). Returns an empty string on success, otherwise a
// message naming the file and the problem (wrong schema, missing key, wrong array length, ...).
std::string load_plan_file(const std::string& path, JointTrajectory* out);

}  // namespace dlc::robot
