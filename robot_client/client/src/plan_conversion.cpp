#include "dlc_client/plan_conversion.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>

#include "dlc_proto/compact_trajectory.hpp"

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

template <typename Repeated>
json array_of(const Repeated& r, std::size_t from = 0, std::size_t n = std::size_t(-1)) {
  json a = json::array();
  for (std::size_t i = from; i < static_cast<std::size_t>(r.size()) && i - from < n; ++i) {
    if constexpr (std::is_same_v<std::decay_t<decltype(r.Get(0))>, float>)
      a.push_back(tidy(r.Get(static_cast<int>(i))));
    else
      a.push_back(r.Get(static_cast<int>(i)));
  }
  return a;
}

// (w, x, y, z) of the Z-Y-X roll-pitch-yaw rotation.
json quaternion_of_rpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll / 2), sr = std::sin(roll / 2);
  const double cp = std::cos(pitch / 2), sp = std::sin(pitch / 2);
  const double cy = std::cos(yaw / 2), sy = std::sin(yaw / 2);
  return {cr * cp * cy + sr * sp * sy, sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
          cr * cp * sy - sr * sp * cy};
}

json contact_array(std::uint32_t mask) {
  json a = json::array();
  for (int leg = 0; leg < kLegs; ++leg) a.push_back((mask >> leg) & 1u);
  return a;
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
  tr.velocity_limit = robot.velocity_limit;
  tr.torque_limit = robot.torque_limit;
  tr.joint_min = robot.joint_min;
  tr.joint_max = robot.joint_max;
  tr.geometry = robot.geometry;
  tr.mass = robot.mass;
  tr.stand_joints = robot.stand_joints;
  tr.has_stand_joints = robot.has_stand_joints;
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
    dlc::robot::TrajectorySample x;
    x.t = s.t();
    for (int j = 0; j < kJoints; ++j) {
      x.q[j] = s.q(j);
      x.qd[j] = s.qd(j);
      x.tau[j] = s.tau_ff(j);
    }
    for (int leg = 0; leg < kLegs; ++leg) x.contact[leg] = (s.contact_mask() >> leg) & 1u;
    for (int k = 0; k < 3; ++k) {
      x.rpy[k] = s.com_rpy(k);
      x.omega[k] = s.com_omega(k);
      x.com[k] = s.com_pos(k);
      x.com_vel[k] = s.com_vel(k);
      for (int leg = 0; leg < kLegs; ++leg) x.feet[leg][k] = s.foot_pos(3 * leg + k);
    }
    tr.samples.push_back(x);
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
  json j;
  j["schema"] = "dlc.plan/2";
  j["motion"] = r.motion();
  const auto& t = r.target();
  j["target"] = {{"x", t.x()},
                 {"y", t.y()},
                 {"z", t.z()},
                 {"roll", t.roll()},
                 {"pitch", t.pitch()},
                 {"yaw", t.yaw()},
                 {"apex", t.has_apex() ? json(t.apex()) : json(nullptr)}};
  const auto& s = r.summary();
  j["feasible"] = s.feasible();
  j["fitness"] = s.fitness();
  j["violated_group"] = s.violated_group().empty() ? json(nullptr) : json(s.violated_group());
  j["stats"] = {{"solve_ms", s.solve_ms()},       {"generations", s.generations()},
                {"evaluations", s.evaluations()}, {"seed", s.seed()},
                {"threads", s.threads()},         {"warm_start", s.warm_start()}};
  if (r.has_terrain()) {
    // The plan file's terrain (docs/plan-format.md): what the simulator builds its scene from.
    const auto& g = r.terrain();
    json obstacles = json::array();
    for (const auto& o : g.obstacles())
      obstacles.push_back({{"u", {o.u_min(), o.u_max()}}, {"z", {o.z_min(), o.z_max()}}});
    j["terrain"] = {{"plane", g.plane().empty() ? std::string("sagittal") : g.plane()},
                    {"direction", {std::cos(g.heading()), std::sin(g.heading())}},
                    {"heading", g.heading()},
                    {"ground_start", g.ground_start()},
                    {"ground_land", g.has_ground_land() ? g.ground_land() : g.ground_start()},
                    {"edge", g.has_edge() ? json(g.edge()) : json(nullptr)},
                    {"land_side", g.land_side() < 0 ? -1 : 1},
                    {"obstacles", obstacles}};
  }
  j["stats"]["library_entry"] =
      s.library_entry_id().empty() ? json(nullptr) : json(s.library_entry_id());
  j["d_res"] = array_of(s.d_res());
  j["energy"] = s.energy();
  j["robot_hash"] = s.robot_hash();
  j["phases"] = json::array();
  for (const auto& p : r.phases())
    j["phases"].push_back({{"name", p.name()},
                           {"start", p.start()},
                           {"end", p.end()},
                           {"contact", contact_array(p.contact_mask())}});
  const auto& lim = r.robot();
  j["robot"] = {{"mass", lim.mass()},
                {"standing_inertia", array_of(lim.inertia())},
                {"mu", lim.mu()},
                {"torque_limits", array_of(lim.torque_limits())},
                {"velocity_limit", lim.velocity_limit()},
                {"joint_min", array_of(lim.joint_min())},
                {"joint_max", array_of(lim.joint_max())},
                {"gravity", lim.gravity()}};
  if (lim.has_legs()) {
    // The robot's links as dlc_plan writes them (docs/plan-format.md).
    const auto& legs = lim.legs();
    json links = {{"frames",
                   "each link in its own frame about its CoM, for the left legs; right legs mirror "
                   "y (com.y, Ixy, Iyz change sign); inertia [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]"},
                  {"hip_offset", array_of(legs.hip_offset())},
                  {"abad_link", legs.abad_link()},
                  {"knee_offset_y", legs.knee_offset_y()},
                  {"thigh", legs.thigh()},
                  {"shank", legs.shank()}};
    json inertial = json::object();
    for (const auto& l : lim.links())
      inertial[l.name()] = {
          {"mass", l.mass()}, {"com", array_of(l.com())}, {"inertia", array_of(l.inertia())}};
    links["inertial"] = inertial;
    links["armature"] = array_of(lim.armature());
    links["foot_radius"] = lim.foot_radius();
    j["robot"]["links"] = links;
  }
  j["plane_inertia"] = s.plane_inertia();
  j["controller"] = {{"liftoff_lead_s", r.controller().liftoff_lead_s()}};
  if (r.controller().landing_mode() == dlc::v1::LANDING_MODE_FOUR_FEET)
    j["controller"]["landing_mode"] = "four_feet";
  else if (r.controller().landing_mode() == dlc::v1::LANDING_MODE_REAR_PAIR)
    j["controller"]["landing_mode"] = "rear_pair";
  if (lim.stand_joints_size() == 3) j["robot"]["stand_joints"] = array_of(lim.stand_joints());
  j["dt"] = r.trajectory().dt();
  j["samples"] = json::array();
  for (const auto& x : r.trajectory().samples()) {
    json js;
    js["t"] = x.t();
    // The wire's com_* channels are the trunk frame: plan/2's base_*.
    js["base_pos"] = array_of(x.com_pos());
    js["base_rpy"] = array_of(x.com_rpy());
    js["base_quat"] = quaternion_of_rpy(x.com_rpy(0), x.com_rpy(1), x.com_rpy(2));
    js["base_vel"] = array_of(x.com_vel());
    js["base_omega"] = array_of(x.com_omega());
    js["com_pos"] = array_of(x.whole_com_pos());
    js["com_vel"] = array_of(x.whole_com_vel());
    js["h_ang"] = array_of(x.h_ang());
    js["contact"] = contact_array(x.contact_mask());
    json feet = json::array(), grf = json::array();
    for (int leg = 0; leg < kLegs; ++leg) {
      feet.push_back(array_of(x.foot_pos(), 3 * leg, 3));
      grf.push_back(array_of(x.grf(), 3 * leg, 3));
    }
    js["foot_pos"] = feet;
    js["grf"] = grf;
    js["q"] = array_of(x.q());
    js["qd"] = array_of(x.qd());
    js["tau"] = array_of(x.tau_ff());
    j["samples"].push_back(js);
  }
  return j;
}

}  // namespace dlc::client
