#include "dlc/plan_file.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "dlc/file_io.hpp"

namespace dlc {
namespace {

nlohmann::ordered_json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Roll, pitch, yaw of the body. In the sagittal and coronal planes θ is written unwrapped (a
// back-flip ends at pitch −2π, not 0); in a turned plane the angles come from the rotation.
Eigen::Vector3d body_rpy(const JumpPlane& plane, const Eigen::Matrix3d& R, double theta) {
  const Eigen::Vector3d a = plane.axis();
  if (plane.vertical_axis) return {0.0, 0.0, theta};
  if (std::abs(a.y()) > 1 - 1e-9) return {0.0, a.y() * theta, 0.0};
  if (std::abs(a.x()) > 1 - 1e-9) return {a.x() * theta, 0.0, 0.0};
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  return {std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0))};
}

nlohmann::ordered_json sample_json(const JumpPlane& plane, const RobotState& s) {
  nlohmann::ordered_json j;
  j["t"] = s.t;
  j["com_pos"] = vec(plane.to_world(s.com.pos.x, s.com.pos.z));
  j["com_rpy"] = vec(body_rpy(plane, s.R, s.com.pos.theta));
  j["com_vel"] = vec(s.com.vx * plane.e_u() + Eigen::Vector3d(0, 0, s.com.vz));
  j["com_omega"] = vec(s.com.omega * plane.axis());
  auto contact = nlohmann::ordered_json::array();
  auto feet = nlohmann::ordered_json::array(), grf = nlohmann::ordered_json::array();
  auto q = nlohmann::ordered_json::array(), qd = nlohmann::ordered_json::array(),
       tau = nlohmann::ordered_json::array();
  for (const LegState& leg : s.legs) {
    contact.push_back(leg.contact ? 1 : 0);
    feet.push_back(vec(leg.foot));
    grf.push_back(vec(leg.contact ? leg.force : Eigen::Vector3d::Zero()));
    for (int k = 0; k < 3; ++k) {
      q.push_back(leg.q[k]);
      qd.push_back(leg.qd[k]);
      tau.push_back(leg.contact ? leg.tau[k] : 0.0);
    }
  }
  j["contact"] = contact;
  j["foot_pos"] = feet;
  j["grf"] = grf;
  j["q"] = q;
  j["qd"] = qd;
  j["tau"] = tau;
  return j;
}

}  // namespace

nlohmann::ordered_json plan_to_json(const RobotModel& model, const Plan& plan, double dt) {
  using json = nlohmann::ordered_json;
  json j;
  j["schema"] = kPlanSchema;
  j["motion"] = plan.motion;
  const Target& t = plan.target;
  j["target"] = {{"x", t.x},
                 {"y", t.y},
                 {"z", t.z},
                 {"roll", t.roll},
                 {"pitch", t.pitch},
                 {"yaw", t.yaw},
                 {"apex", t.apex ? json(*t.apex) : json(nullptr)}};
  j["feasible"] = plan.feasible;
  j["fitness"] = plan.fitness;
  j["violated_group"] = plan.violated_group == 0
                            ? json(nullptr)
                            : json(to_string(static_cast<ConstraintGroup>(plan.violated_group)));
  j["stats"] = {{"solve_ms", plan.stats.solve_ms},       {"generations", plan.stats.generations},
                {"evaluations", plan.stats.evaluations}, {"seed", plan.stats.seed},
                {"threads", plan.stats.threads},         {"warm_start", plan.stats.warm_start}};
  const JumpSetup& setup = plan.setup;
  const Terrain& terrain = setup.terrain;
  json obstacles = json::array();
  for (const Obstacle& o : terrain.obstacles)
    obstacles.push_back({{"u", {o.u.min, o.u.max}}, {"z", {o.z.min, o.z.max}}});
  const Eigen::Vector3d e_u = setup.plane.e_u();
  j["terrain"] = {
      {"plane", setup.base_plane == PlaneKind::yaw ? "3d" : to_string(setup.base_plane)},
      {"direction", {e_u.x(), e_u.y()}},
      {"heading", setup.plane.heading},
      {"ground_start", terrain.ground_start},
      {"ground_land", terrain.ground_land},
      {"edge", terrain.edge ? json(*terrain.edge) : json(nullptr)},
      {"land_side", terrain.land_side},
      {"obstacles", obstacles}};
  // The pre-motion library entry that seeded the search, null on a cold start.
  j["stats"]["library_entry"] =
      plan.stats.warm_start ? json(plan.stats.library_entry) : json(nullptr);
  const auto d = plan.d_res.to_array();
  j["d_res"] = json(std::vector<double>(d.begin(), d.end()));
  j["energy"] = plan.evaluation.energy;
  j["robot_hash"] = model.hash();
  const JumpProfile& p = plan.profile;
  j["phases"] = json::array();
  if (plan.evaluation.transformed) {
    auto phase = [&](const char* name, double a, double b, bool front, bool rear) {
      json contact = json::array();
      for (int leg = 0; leg < kLegs; ++leg)
        contact.push_back((setup.leading[leg] ? front : rear) ? 1 : 0);
      j["phases"].push_back({{"name", name}, {"start", a}, {"end", b}, {"contact", contact}});
    };
    phase("four_contact", 0.0, p.t1, true, true);
    const char* push = p.phase2.front_contact && p.phase2.rear_contact
                           ? "four_contact_push"
                           : (p.phase2.front_contact ? "front_contact" : "rear_contact");
    phase(push, p.t1, p.t2, p.phase2.front_contact, p.phase2.rear_contact);
    phase("flight", p.t2, p.t3, false, false);
  }
  j["robot"] = {{"mass", model.mass},
                {"inertia", vec(model.inertia)},
                {"mu", model.mu},
                {"torque_limits", vec(model.torque_limit)},
                {"velocity_limit", model.joint_speed_limit},
                {"joint_min", vec(model.joint_min)},
                {"joint_max", vec(model.joint_max)},
                {"gravity", model.gravity},
                // The multibody details behind the flight model: in flight the whole robot's
                // angular momentum A(q)·ω + C(q, q̇) is conserved (docs/planner.md).
                // Roll inertias and the leg's lateral geometry are there for the planes whose
                // axis is not the pitch axis (coronal, turned).
                {"links",
                 {{"hip_offset", vec(model.hip_offset)},
                  {"abad_link", model.l1},
                  {"knee_offset_y", model.l4},
                  {"thigh", model.l2},
                  {"shank", model.l3},
                  {"body",
                   {{"mass", model.mass_body},
                    {"iyy", model.body_iyy},
                    {"ixx", model.body_ixx},
                    {"izz", model.body_izz}}},
                  {"abad",
                   {{"mass", model.mass_abad},
                    {"iyy", model.abad_iyy},
                    {"ixx", model.abad_ixx},
                    {"izz", model.abad_izz}}},
                  {"hip",
                   {{"mass", model.mass_hip},
                    {"iyy", model.hip_iyy},
                    {"ixx", model.hip_ixx},
                    {"izz", model.hip_izz},
                    {"com_xz", {model.hip_com.x(), model.hip_com.y()}}}},
                  {"knee",
                   {{"mass", model.mass_knee},
                    {"iyy", model.knee_iyy},
                    {"ixx", model.knee_ixx},
                    {"izz", model.knee_izz},
                    {"com_xz", {model.knee_com.x(), model.knee_com.y()}}}}}}};
  // The inertia the stance dynamics turn the trunk with about the plane axis (JumpSetup::inertia).
  j["plane_inertia"] = setup.inertia;
  j["dt"] = dt;
  j["samples"] = json::array();
  if (plan.evaluation.transformed) {
    const JumpKinematics kin(model, plan.setup, p, plan.landing);
    const int n = static_cast<int>(std::floor(p.t3 / dt + 1e-9));
    for (int k = 0; k <= n; ++k) j["samples"].push_back(sample_json(setup.plane, kin.at(k * dt)));
    if (p.t3 - n * dt > 1e-9) j["samples"].push_back(sample_json(setup.plane, kin.at(p.t3)));
  }
  return j;
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& doc) {
  write_file_atomically(path, doc.dump(1) + "\n");
}

}  // namespace dlc
