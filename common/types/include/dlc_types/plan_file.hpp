#pragma once
// The plan file, dlc.plan/2 (docs/plan-format.md), in plain numbers (no Eigen): what a plan file
// holds (PlanDocument) and its one writer (plan_file_json). The planner's export
// (dlc::plan_to_json) and the robot side's copy of a received plan
// (dlc::client::response_to_plan_json) fill a PlanDocument and write it here; the one reader is
// dlc::robot::load_plan_file.
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dlc_types/landing_mode.hpp"
#include "dlc_types/legs.hpp"
#include "dlc_types/obstacle_file.hpp"
#include "dlc_types/plan_sample.hpp"
#include "dlc_types/terrain.hpp"

namespace dlc::types {

inline constexpr const char* kPlanSchema = "dlc.plan/2";

// A contact phase: four_contact, then rear_contact / front_contact / four_contact_push, then
// flight.
struct PlanPhase {
  std::string name;
  double start = 0, end = 0;
  std::array<bool, kLegs> contact{};
};

// The target the plan was made for (resolved: every field set but the apex).
struct PlanTarget {
  double x = 0, y = 0, z = 0, roll = 0, pitch = 0, yaw = 0;
  std::optional<double> apex;
};

// The terrain planned for, in the jump plane (the plan file's "terrain"): the planner's Terrain
// and the plane's direction. What the simulator builds its scene from and judges the landing
// against. Absent from a plan file: flat ground z = 0 along +x.
struct PlanTerrain : Terrain {
  std::string plane = "sagittal";         // "sagittal", "coronal" or "3d" (informative)
  std::array<double, 2> direction{1, 0};  // unit horizontal vector e_u, world frame
  double heading = 0;                     // atan2(direction[1], direction[0])

  double u_of(double x, double y) const { return x * direction[0] + y * direction[1]; }
};

struct PlanStatistics {
  double solve_ms = 0;
  std::uint64_t generations = 0, evaluations = 0, seed = 0, threads = 0;
  bool warm_start = false;
  std::optional<std::string> library_entry;  // the pre-motion library entry of a warm start
};

// One rigid link in its own frame about its CoM, for the left legs (robot.links.inertial).
struct PlanLink {
  std::string name;  // trunk, abad, thigh, shank
  double mass = 0;
  std::vector<double> com, inertia;  // 3; 6: Ixx, Iyy, Izz, Ixy, Ixz, Iyz
};

// robot.links: the leg lengths and the links' inertial data.
struct PlanLinks {
  std::array<double, 3> hip_offset{};
  double abad_link = 0, knee_offset_y = 0, thigh = 0, shank = 0;
  std::vector<PlanLink> inertial;
  std::vector<double> armature;  // 3 (abad, hip, knee): rotor inertia × gear ratio²
  double foot_radius = 0;
};

struct PlanRobot {
  std::optional<std::string> name;  // absent: the Mini Cheetah (a plan received over the wire)
  double mass = 0;
  std::vector<double> standing_inertia;  // 3: diagonal, trunk frame
  double mu = 0;
  std::array<double, 3> torque_limits{};
  double velocity_limit = 0;
  std::array<double, 3> joint_min{}, joint_max{};
  double gravity = 0;
  std::optional<std::array<double, 3>> stand_joints;  // abad, hip, knee
  std::optional<PlanLinks> links;
  // Where stand_joints goes among the robot's keys: after links in the files dlc_client writes
  // (the wire gained the stand pose after the links), before them in the planner's.
  bool stand_joints_after_links = false;
};

// Everything a plan file holds, in the file's order.
struct PlanDocument {
  std::string motion;
  PlanTarget target;
  bool feasible = false;
  double fitness = 0;
  std::optional<std::string> violated_group;  // the constraint group an infeasible plan violates
  PlanStatistics stats;
  std::optional<PlanTerrain> terrain;
  std::vector<double> d_res;
  double energy = 0;
  std::string robot_hash;
  std::vector<PlanPhase> phases;
  PlanRobot robot;
  double plane_inertia = 0;
  double liftoff_lead_s = 0;  // controller.liftoff_lead_s
  LandingMode landing_mode =
      LandingMode::unspecified;  // controller.landing_mode; unspecified: absent
  double dt = 0;
  std::vector<PlanSample> samples;
};

namespace plan_file_detail {

using json = nlohmann::ordered_json;

template <std::size_t N>
json array(const std::array<double, N>& a) {
  json out = json::array();
  for (const double v : a) out.push_back(v);
  return out;
}

inline json array(const std::vector<double>& a) {
  json out = json::array();
  for (const double v : a) out.push_back(v);
  return out;
}

inline json contact(const std::array<bool, kLegs>& c) {
  json out = json::array();
  for (const bool v : c) out.push_back(v ? 1 : 0);
  return out;
}

template <typename T>
json or_null(const std::optional<T>& v) {
  return v ? json(*v) : json(nullptr);
}

inline json links_json(const PlanLinks& l) {
  json links = {{"frames",
                 "each link in its own frame about its CoM, for the left legs; right legs mirror "
                 "y (com.y, Ixy, Iyz change sign); inertia [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]"},
                {"hip_offset", array(l.hip_offset)},
                {"abad_link", l.abad_link},
                {"knee_offset_y", l.knee_offset_y},
                {"thigh", l.thigh},
                {"shank", l.shank}};
  json inertial = json::object();
  for (const PlanLink& link : l.inertial)
    inertial[link.name] = {
        {"mass", link.mass}, {"com", array(link.com)}, {"inertia", array(link.inertia)}};
  links["inertial"] = inertial;
  // Rotor spin inertia × gear ratio² per joint (abad, hip, knee): in the torque of q̈.
  links["armature"] = array(l.armature);
  // The feet are spheres of this radius centred on foot_pos; the ground force acts at their
  // lowest point.
  links["foot_radius"] = l.foot_radius;
  return links;
}

inline json robot_json(const PlanRobot& r) {
  json robot = json::object();
  if (r.name) robot["name"] = *r.name;
  robot["mass"] = r.mass;
  // The standing robot's composite inertia about its CoM (diagonal, trunk frame).
  robot["standing_inertia"] = array(r.standing_inertia);
  robot["mu"] = r.mu;
  robot["torque_limits"] = array(r.torque_limits);
  robot["velocity_limit"] = r.velocity_limit;
  robot["joint_min"] = array(r.joint_min);
  robot["joint_max"] = array(r.joint_max);
  robot["gravity"] = r.gravity;
  // Where a landing settles: the standing pose (abad, hip, knee; every leg).
  if (r.stand_joints && !r.stand_joints_after_links) robot["stand_joints"] = array(*r.stand_joints);
  // Everything a reader needs to re-derive the whole robot's CoM and momentum from the trunk
  // state and the joints (docs/plan-format.md).
  if (r.links) robot["links"] = links_json(*r.links);
  if (r.stand_joints && r.stand_joints_after_links) robot["stand_joints"] = array(*r.stand_joints);
  return robot;
}

inline json sample_json(const PlanSample& s) {
  json j;
  j["t"] = s.t;
  j["base_pos"] = array(s.base_pos);
  j["base_rpy"] = array(s.base_rpy);
  j["base_quat"] = array(s.base_quat);
  j["base_vel"] = array(s.base_vel);
  j["base_omega"] = array(s.base_omega);
  j["com_pos"] = array(s.com_pos);
  j["com_vel"] = array(s.com_vel);
  j["h_ang"] = array(s.h_ang);
  j["contact"] = contact(s.contact);
  json feet = json::array(), grf = json::array();
  for (int leg = 0; leg < kLegs; ++leg) {
    feet.push_back(array(s.foot_pos[leg]));
    grf.push_back(array(s.grf[leg]));
  }
  j["foot_pos"] = feet;
  j["grf"] = grf;
  j["q"] = array(s.q);
  j["qd"] = array(s.qd);
  j["tau"] = array(s.tau);
  return j;
}

}  // namespace plan_file_detail

// The plan file's "terrain" object (also the simulator's result's).
inline nlohmann::ordered_json plan_terrain_json(const PlanTerrain& t) {
  using namespace plan_file_detail;
  json obstacles = json::array();
  for (const Rectangle& o : t.obstacles)
    obstacles.push_back({{"u", {o.u_min, o.u_max}}, {"z", {o.z_min, o.z_max}}});
  return {{"plane", t.plane},
          {"direction", array(t.direction)},
          {"heading", t.heading},
          {"ground_start", t.ground_start},
          {"ground_land", t.ground_land},
          {"edge", or_null(t.edge)},
          {"land_side", t.land_side},
          {"obstacles", obstacles}};
}

// The dlc.plan/2 document of doc: the only place that spells the plan file's keys for writing.
// A file is its dump(1) and a newline.
inline nlohmann::ordered_json plan_file_json(const PlanDocument& doc) {
  using namespace plan_file_detail;
  json j;
  j["schema"] = kPlanSchema;
  j["motion"] = doc.motion;
  const PlanTarget& t = doc.target;
  j["target"] = {{"x", t.x},
                 {"y", t.y},
                 {"z", t.z},
                 {"roll", t.roll},
                 {"pitch", t.pitch},
                 {"yaw", t.yaw},
                 {"apex", or_null(t.apex)}};
  j["feasible"] = doc.feasible;
  j["fitness"] = doc.fitness;
  j["violated_group"] = or_null(doc.violated_group);
  const PlanStatistics& s = doc.stats;
  // The pre-motion library entry that seeded the search, null on a cold start.
  j["stats"] = {{"solve_ms", s.solve_ms},
                {"generations", s.generations},
                {"evaluations", s.evaluations},
                {"seed", s.seed},
                {"threads", s.threads},
                {"warm_start", s.warm_start},
                {"library_entry", or_null(s.library_entry)}};
  if (doc.terrain) j["terrain"] = plan_terrain_json(*doc.terrain);
  j["d_res"] = array(doc.d_res);
  j["energy"] = doc.energy;
  j["robot_hash"] = doc.robot_hash;
  j["phases"] = json::array();
  for (const PlanPhase& ph : doc.phases)
    j["phases"].push_back({{"name", ph.name},
                           {"start", ph.start},
                           {"end", ph.end},
                           {"contact", contact(ph.contact)}});
  j["robot"] = robot_json(doc.robot);
  // The inertia the stance dynamics turn the trunk with about the plane axis.
  j["plane_inertia"] = doc.plane_inertia;
  // How the robot plays it (the motion's catalogue row): its legs' swing starts this early, and
  // the feet it lands on.
  j["controller"] = {{"liftoff_lead_s", doc.liftoff_lead_s}};
  if (doc.landing_mode != LandingMode::unspecified)
    j["controller"]["landing_mode"] = to_string(doc.landing_mode);
  j["dt"] = doc.dt;
  j["samples"] = json::array();
  for (const PlanSample& sample : doc.samples) j["samples"].push_back(sample_json(sample));
  return j;
}

}  // namespace dlc::types
