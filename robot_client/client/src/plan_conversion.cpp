#include "dlc_client/plan_conversion.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "dlc_proto/compact_trajectory.hpp"
#include "dlc_types/plan_file.hpp"

namespace dlc::client {
namespace {

using json = nlohmann::ordered_json;
using dlc::robot::kJoints;
using dlc::robot::kLegs;

// The double nearest to the shortest decimal that reads back as f: 0.3f becomes 0.3, not
// 0.30000001192092896, so the plan file stays readable and the value is still exactly f as float.
double tidy(float f) {
  char buf[32];
  const auto r = std::to_chars(buf, buf + sizeof buf, f);
  *r.ptr = '\0';
  return std::strtod(buf, nullptr);
}

// The float's own value: what the robot plays of a received plan.
double exact(float f) {
  return f;
}

// N values of a float field (the wire's float32 samples) from index from, each through to_double
// (tidy or exact); 0 past its end (a verified response has them all).
template <std::size_t N, typename ToDouble>
std::array<double, N> floats(const google::protobuf::RepeatedField<float>& r, ToDouble to_double,
                             int from = 0) {
  std::array<double, N> out{};
  for (int i = 0; i < static_cast<int>(N) && from + i < r.size(); ++i)
    out[static_cast<std::size_t>(i)] = to_double(r.Get(from + i));
  return out;
}

// The first N values of a double field; 0 past its end.
template <std::size_t N>
std::array<double, N> doubles(const google::protobuf::RepeatedField<double>& r) {
  std::array<double, N> out{};
  for (int i = 0; i < static_cast<int>(N) && i < r.size(); ++i)
    out[static_cast<std::size_t>(i)] = r.Get(i);
  return out;
}

std::vector<double> double_vector(const google::protobuf::RepeatedField<double>& r) {
  return std::vector<double>(r.begin(), r.end());
}

std::array<bool, kLegs> contacts_of(std::uint32_t mask) {
  std::array<bool, kLegs> out{};
  for (int leg = 0; leg < kLegs; ++leg) out[leg] = (mask >> leg) & 1u;
  return out;
}

// (w, x, y, z) of the Z-Y-X roll-pitch-yaw rotation.
std::array<double, 4> quaternion_of_rpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

// The plan file's terrain (docs/plan-format.md): what the simulator builds its scene from.
types::PlanTerrain terrain_of(const dlc::v1::Terrain& g) {
  types::PlanTerrain t;
  t.plane = g.plane().empty() ? std::string("sagittal") : g.plane();
  t.direction = {std::cos(g.heading()), std::sin(g.heading())};
  t.heading = g.heading();
  t.ground_start = g.ground_start();
  t.ground_land = g.has_ground_land() ? g.ground_land() : g.ground_start();
  if (g.has_edge()) t.edge = g.edge();
  t.land_side = g.land_side() < 0 ? -1 : 1;
  for (const auto& o : g.obstacles())
    t.obstacles.push_back({o.u_min(), o.u_max(), o.z_min(), o.z_max()});
  return t;
}

// The robot block as dlc_plan writes it, of what the wire has (no name; links and the stand pose
// when the server sent them).
types::PlanRobot robot_of(const dlc::v1::RobotLimits& lim) {
  types::PlanRobot r;
  r.mass = lim.mass();
  r.standing_inertia = double_vector(lim.inertia());
  r.mu = lim.mu();
  r.torque_limits = doubles<3>(lim.torque_limits());
  r.velocity_limit = lim.velocity_limit();
  r.joint_min = doubles<3>(lim.joint_min());
  r.joint_max = doubles<3>(lim.joint_max());
  r.gravity = lim.gravity();
  if (lim.has_legs()) {
    const auto& legs = lim.legs();
    types::PlanLinks links;
    links.hip_offset = doubles<3>(legs.hip_offset());
    links.abad_link = legs.abad_link();
    links.knee_offset_y = legs.knee_offset_y();
    links.thigh = legs.thigh();
    links.shank = legs.shank();
    for (const auto& l : lim.links())
      links.inertial.push_back(
          {l.name(), l.mass(), double_vector(l.com()), double_vector(l.inertia())});
    links.armature = double_vector(lim.armature());
    links.foot_radius = lim.foot_radius();
    r.links = links;
  }
  if (lim.stand_joints_size() == 3) r.stand_joints = doubles<3>(lim.stand_joints());
  r.stand_joints_after_links = true;
  return r;
}

// The one wire → sample conversion, of the plan file (to_double = tidy) and of the trajectory
// the robot plays (exact).
template <typename ToDouble>
types::PlanSample sample_of(const dlc::v1::Sample& x, ToDouble to_double) {
  types::PlanSample s;
  s.t = x.t();
  // The wire's com_* channels are the trunk frame: plan/2's base_*.
  s.base_pos = floats<3>(x.com_pos(), to_double);
  s.base_rpy = floats<3>(x.com_rpy(), to_double);
  s.base_quat = quaternion_of_rpy(x.com_rpy(0), x.com_rpy(1), x.com_rpy(2));
  s.base_vel = floats<3>(x.com_vel(), to_double);
  s.base_omega = floats<3>(x.com_omega(), to_double);
  s.com_pos = floats<3>(x.whole_com_pos(), to_double);
  s.com_vel = floats<3>(x.whole_com_vel(), to_double);
  s.h_ang = floats<3>(x.h_ang(), to_double);
  s.contact = contacts_of(x.contact_mask());
  for (int leg = 0; leg < kLegs; ++leg) {
    s.foot_pos[leg] = floats<3>(x.foot_pos(), to_double, 3 * leg);
    s.grf[leg] = floats<3>(x.grf(), to_double, 3 * leg);
  }
  s.q = floats<kJoints>(x.q(), to_double);
  s.qd = floats<kJoints>(x.qd(), to_double);
  s.tau = floats<kJoints>(x.tau_ff(), to_double);
  return s;
}

// The plan file's content of a verified, expanded response.
types::PlanDocument document_of(const dlc::v1::PlanResponse& r) {
  types::PlanDocument d;
  d.motion = r.motion();
  const auto& t = r.target();
  d.target = {t.x(), t.y(), t.z(), t.roll(), t.pitch(), t.yaw(), std::nullopt};
  if (t.has_apex()) d.target.apex = t.apex();
  const auto& s = r.summary();
  d.feasible = s.feasible();
  d.fitness = s.fitness();
  if (!s.violated_group().empty()) d.violated_group = s.violated_group();
  d.stats = {s.solve_ms(), s.generations(), s.evaluations(), s.seed(),
             s.threads(),  s.warm_start(),  std::nullopt};
  if (!s.library_entry_id().empty()) d.stats.library_entry = s.library_entry_id();
  if (r.has_terrain()) d.terrain = terrain_of(r.terrain());
  d.d_res = double_vector(s.d_res());
  d.energy = s.energy();
  d.robot_hash = s.robot_hash();
  for (const auto& p : r.phases())
    d.phases.push_back({p.name(), p.start(), p.end(), contacts_of(p.contact_mask())});
  d.robot = robot_of(r.robot());
  d.plane_inertia = s.plane_inertia();
  d.liftoff_lead_s = r.controller().liftoff_lead_s();
  if (r.controller().landing_mode() == dlc::v1::LANDING_MODE_FOUR_FEET)
    d.landing_mode = types::LandingMode::four_feet;
  else if (r.controller().landing_mode() == dlc::v1::LANDING_MODE_REAR_PAIR)
    d.landing_mode = types::LandingMode::rear_pair;
  d.dt = r.trajectory().dt();
  d.samples.reserve(static_cast<std::size_t>(r.trajectory().samples_size()));
  for (const auto& x : r.trajectory().samples()) d.samples.push_back(sample_of(x, tidy));
  return d;
}

// Empty when r has n finite values, else what is wrong; the message (prefix + what) is only built
// for a failure, so checking a few thousand arrays of a plan costs no allocation.
template <typename Repeated>
std::string check(const Repeated& r, int n, const char* what, const std::string& prefix = "") {
  if (r.size() != n)
    return prefix + what + " has " + std::to_string(r.size()) + " values, expected " +
           std::to_string(n);
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(r.Get(i)))
      return prefix + what + "[" + std::to_string(i) + "] is not finite";
  return "";
}

// check() of every array of sample i.
std::string check_sample(const dlc::v1::Sample& s, int i) {
  const struct {
    const google::protobuf::RepeatedField<float>& values;
    int n;
    const char* what;
  } arrays[] = {{s.q(), kJoints, "q"},
                {s.qd(), kJoints, "qd"},
                {s.tau_ff(), kJoints, "tau_ff"},
                {s.com_pos(), 3, "com_pos"},
                {s.com_vel(), 3, "com_vel"},
                {s.com_rpy(), 3, "com_rpy"},
                {s.com_omega(), 3, "com_omega"},
                {s.foot_pos(), 12, "foot_pos"},
                {s.whole_com_pos(), 3, "whole_com_pos"},
                {s.whole_com_vel(), 3, "whole_com_vel"},
                {s.h_ang(), 3, "h_ang"},
                {s.grf(), 12, "grf"}};
  for (const auto& a : arrays) {
    bool ok = a.values.size() == a.n;
    for (int k = 0; ok && k < a.n; ++k) ok = std::isfinite(a.values.Get(k));
    if (!ok) return check(a.values, a.n, a.what, "sample " + std::to_string(i) + ": ");
  }
  if (s.contact_mask() >> kLegs)
    return "sample " + std::to_string(i) + ": contact_mask has bits above leg 3";
  return "";
}

}  // namespace

const char* status_name(dlc::v1::Status s) {
  switch (s) {
    case dlc::v1::STATUS_OK:
      return "ok";
    case dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT:
      return "infeasible (best effort)";
    case dlc::v1::STATUS_BAD_REQUEST:
      return "bad request";
    case dlc::v1::STATUS_BUSY:
      return "busy";
    case dlc::v1::STATUS_DEADLINE_EXCEEDED:
      return "deadline exceeded";
    default:
      return "unspecified";
  }
}

void target_to_proto(const types::TargetRequest& t, dlc::v1::Target* out) {
  if (t.x) out->set_x(*t.x);
  if (t.y) out->set_y(*t.y);
  if (t.z) out->set_z(*t.z);
  if (t.roll) out->set_roll(*t.roll);
  if (t.pitch) out->set_pitch(*t.pitch);
  if (t.yaw) out->set_yaw(*t.yaw);
  if (t.apex) out->set_apex(*t.apex);
}

std::string read_robot(const dlc::v1::RobotLimits& lim, dlc::robot::RobotDescription* out) {
  for (const auto& e :
       {check(lim.torque_limits(), 3, "robot.torque_limits"),
        check(lim.joint_min(), 3, "robot.joint_min"), check(lim.joint_max(), 3, "robot.joint_max")})
    if (!e.empty()) return e;
  dlc::robot::RobotDescription d;
  d.velocity_limit = lim.velocity_limit();
  for (int j = 0; j < kJoints; ++j) {
    d.torque_limit[j] = lim.torque_limits(j % 3);
    d.joint_min[j] = lim.joint_min(j % 3);
    d.joint_max[j] = lim.joint_max(j % 3);
  }
  if (lim.has_legs()) {
    // What the controller's stance feedback needs; a server without it sends no legs.
    const auto& legs = lim.legs();
    if (std::string e = check(legs.hip_offset(), 3, "robot.legs.hip_offset"); !e.empty()) return e;
    d.geometry.hip_offset = {legs.hip_offset(0), legs.hip_offset(1), legs.hip_offset(2)};
    d.geometry.abad_link = legs.abad_link();
    d.geometry.knee_offset_y = legs.knee_offset_y();
    d.geometry.thigh = legs.thigh();
    d.geometry.shank = legs.shank();
    d.geometry.foot_radius = lim.foot_radius();
    if (!d.geometry.valid()) return "robot.legs: the leg lengths must be positive numbers";
    d.mass = lim.mass();
    if (!(std::isfinite(d.mass) && d.mass > 0)) return "robot.mass must be positive with legs";
  }
  if (lim.stand_joints_size() != 0) {
    if (std::string e = check(lim.stand_joints(), 3, "robot.stand_joints"); !e.empty()) return e;
    for (int k = 0; k < 3; ++k) {
      d.stand_joints[k] = lim.stand_joints(k);
      if (!(d.stand_joints[k] >= d.joint_min[k] && d.stand_joints[k] <= d.joint_max[k]))
        return "robot.stand_joints: joint " + std::to_string(k) + " is outside the joint range";
    }
    d.has_stand_joints = true;
  }
  if (out) *out = d;
  return "";
}

std::string verify_response(const dlc::v1::PlanResponse& r, dlc::robot::JointTrajectory* out) {
  if (r.schema_version() != 1)
    return "response schema version " + std::to_string(r.schema_version()) +
           " is not the supported 1";
  const auto st = r.status();
  if (st != dlc::v1::STATUS_OK && st != dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT &&
      st != dlc::v1::STATUS_DEADLINE_EXCEEDED)
    return std::string("the response carries no plan (status ") + status_name(st) + ")";
  if (r.has_trajectory() && r.trajectory().has_compact()) {  // not expanded yet (PlanClient does)
    dlc::v1::PlanResponse expanded = r;
    if (std::string e = dlc::compact::expand_response(&expanded); !e.empty()) return e;
    return verify_response(expanded, out);
  }
  if (!r.has_trajectory() || r.trajectory().samples_size() == 0)
    return "the response has no trajectory";
  dlc::robot::RobotDescription robot;
  if (std::string e = read_robot(r.robot(), &robot); !e.empty()) return e;
  dlc::robot::JointTrajectory tr;
  tr.motion = r.motion();
  tr.dt = r.trajectory().dt();
  tr.feasible = r.summary().feasible();
  tr.robot = robot;
  tr.liftoff_lead_s = r.controller().liftoff_lead_s();
  if (!(tr.liftoff_lead_s >= 0 && tr.liftoff_lead_s <= dlc::robot::kMaxLiftoffLead))
    return "controller.liftoff_lead_s must be in [0, " +
           std::to_string(dlc::robot::kMaxLiftoffLead) + "] s";
  switch (r.controller().landing_mode()) {
    case dlc::v1::LANDING_MODE_FOUR_FEET:
      tr.landing_mode = dlc::robot::LandingMode::four_feet;
      break;
    case dlc::v1::LANDING_MODE_REAR_PAIR:
      tr.landing_mode = dlc::robot::LandingMode::rear_pair;
      break;
    default:  // an older server, or a mode this client does not know
      tr.landing_mode = dlc::robot::LandingMode::unspecified;
  }
  tr.has_body_state = true;  // every sample carries com_* and foot_pos (check_sample)
  const auto& samples = r.trajectory().samples();
  tr.samples.reserve(samples.size());
  for (int i = 0; i < samples.size(); ++i) {
    const auto& s = samples.Get(i);
    if (std::string e = check_sample(s, i); !e.empty()) return e;
    tr.samples.push_back(sample_of(s, exact));
  }
  if (std::string e = tr.validate(); !e.empty()) return e;
  if (out) *out = std::move(tr);
  return "";
}

json response_to_plan_json(const dlc::v1::PlanResponse& r) {
  if (r.has_trajectory() && r.trajectory().has_compact()) {
    dlc::v1::PlanResponse expanded = r;
    if (dlc::compact::expand_response(&expanded).empty()) return response_to_plan_json(expanded);
  }
  return types::plan_file_json(document_of(r));
}

}  // namespace dlc::client
