#include "dlc_onboard/session_report.hpp"

#include <cmath>

namespace dlc::onboard {
namespace {

using json = nlohmann::ordered_json;

json target_json(const JumpTarget& t) {
  json j = json::object();
  if (t.x) j["x"] = *t.x;
  if (t.y) j["y"] = *t.y;
  if (t.z) j["z"] = *t.z;
  if (t.roll) j["roll"] = *t.roll;
  if (t.pitch) j["pitch"] = *t.pitch;
  if (t.yaw) j["yaw"] = *t.yaw;
  if (t.apex) j["apex"] = *t.apex;
  return j;
}

json vec(const Vec3& v) {
  return json::array({v[0], v[1], v[2]});
}

double distance(const Vec3& a, const Vec3& b) {
  return std::sqrt((a[0] - b[0]) * (a[0] - b[0]) + (a[1] - b[1]) * (a[1] - b[1]) +
                   (a[2] - b[2]) * (a[2] - b[2]));
}

json pose_json(const Pose2& p) {
  return {{"x", p.x}, {"y", p.y}, {"yaw", p.yaw}};
}

json rms(double sum_sq, std::size_t n) {
  return n ? json(std::sqrt(sum_sq / static_cast<double>(n))) : json(nullptr);
}

}  // namespace

json jump_json(const JumpRecord& r) {
  json j;
  j["motion"] = r.command.motion;
  j["target"] = target_json(r.command.target);
  j["landed"] = r.landed;
  const bool measured = r.jumped && r.touchdown_seen;
  j["landing_error"] = measured ? json(distance(r.touchdown_pos, r.world_target)) : json(nullptr);
  j["landing_error_truth"] = measured && r.touchdown_truth
                                 ? json(distance(*r.touchdown_truth, r.world_target))
                                 : json(nullptr);
  j["peak_tau"] = r.peak_tau;
  j["fault"] = r.fault.empty() ? json(nullptr) : json(r.fault);
  j["asked_target"] = target_json(r.asked.target);
  if (r.asked.heading) j["asked_heading"] = *r.asked.heading;
  j["correction_refused"] = r.correction_refused;
  j["start"] = pose_json(r.start);
  j["intended_start"] = pose_json(r.intended_start);
  j["plan_status"] = r.plan_status;
  j["plan_latency_ms"] = r.plan_latency_ms >= 0 ? json(r.plan_latency_ms) : json(nullptr);
  if (r.landed_footprint_error >= 0) j["landed_footprint_error"] = r.landed_footprint_error;
  j["feet_stepped"] = r.feet_stepped;
  j["stand_footprint_error"] = r.stand_footprint_error;
  j["jumped"] = r.jumped;
  if (r.jumped) {
    j["jump_time"] = r.jump_time;
    j["world_target"] = vec(r.world_target);
    j["world_target_yaw"] = r.world_target_yaw;
    j["start_footprint_error"] = r.start_footprint_error;
  }
  if (measured) {
    j["touchdown_time"] = r.touchdown_time;
    j["touchdown_pos"] = vec(r.touchdown_pos);
    if (r.touchdown_truth) j["touchdown_pos_truth"] = vec(*r.touchdown_truth);
  }
  return j;
}

json session_json(const Session& s, const SessionOutcome& o) {
  json j;
  j["schema"] = "dlc.onboard_session/1";
  json jumps = json::array();
  std::size_t landed = 0;
  for (const JumpRecord& r : s.jumps()) {
    jumps.push_back(jump_json(r));
    landed += r.landed;
  }
  j["jumps"] = jumps;
  j["landed"] = landed;
  // Times it had to get up again after a fall or a fault (never a reset of the robot's state).
  j["resets"] = std::max(0, s.stand_ups() - 1);
  j["faults"] = s.faults();
  const Pose2 end = s.pose(), intended = s.intended();
  j["start_to_end_error"] =
      s.estimating() ? json(std::hypot(end.x - intended.x, end.y - intended.y)) : json(nullptr);
  const std::optional<Vec3> truth_end = s.truth_position();
  j["start_to_end_error_truth"] =
      truth_end ? json(std::hypot((*truth_end)[0] - intended.x, (*truth_end)[1] - intended.y))
                : json(nullptr);
  j["end"] = {{"phase", to_string(s.phase())},
              {"reason", o.end_reason},
              {"pose", pose_json(end)},
              {"intended", pose_json(intended)},
              {"robot_time_s", o.robot_time}};
  j["loop"] = o.loop;
  const EstimatorErrors& e = s.estimator_errors();
  j["estimator"] = {{"against", e.samples ? "simulator ground truth" : "none (no ground truth)"},
                    {"samples", e.samples},
                    {"position_rms_m", rms(e.position_sq, e.samples)},
                    {"position_max_m", e.position_max},
                    {"height_rms_m", rms(e.height_sq, e.samples)},
                    {"height_max_m", e.height_max},
                    {"velocity_rms_mps", rms(e.velocity_sq, e.samples)},
                    {"velocity_max_mps", e.velocity_max},
                    {"flight_velocity_rms_mps", rms(e.flight_velocity_sq, e.flight_samples)}};
  j["robot_io"] = o.robot_io;
  j["exit_code"] = o.exit_code;
  return j;
}

}  // namespace dlc::onboard
