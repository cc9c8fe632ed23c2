#include "dlc/plan_file.hpp"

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

nlohmann::ordered_json sample_json(const RobotState& s) {
  nlohmann::ordered_json j;
  j["t"] = s.t;
  j["com_pos"] = {s.com.pos.x, 0.0, s.com.pos.z};
  j["com_rpy"] = {0.0, s.com.pos.theta, 0.0};
  j["com_vel"] = {s.com.vx, 0.0, s.com.vz};
  j["com_omega"] = {0.0, s.com.omega, 0.0};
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
      j["phases"].push_back(
          {{"name", name},
           {"start", a},
           {"end", b},
           {"contact", {front ? 1 : 0, front ? 1 : 0, rear ? 1 : 0, rear ? 1 : 0}}});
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
                {"links",
                 {{"hip_offset", vec(model.hip_offset)},
                  {"thigh", model.l2},
                  {"body", {{"mass", model.mass_body}, {"iyy", model.body_iyy}}},
                  {"abad", {{"mass", model.mass_abad}, {"iyy", model.abad_iyy}}},
                  {"hip",
                   {{"mass", model.mass_hip},
                    {"iyy", model.hip_iyy},
                    {"com_xz", {model.hip_com.x(), model.hip_com.y()}}}},
                  {"knee",
                   {{"mass", model.mass_knee},
                    {"iyy", model.knee_iyy},
                    {"com_xz", {model.knee_com.x(), model.knee_com.y()}}}}}}};
  j["dt"] = dt;
  j["samples"] = json::array();
  if (plan.evaluation.transformed) {
    const JumpKinematics kin(model, plan.setup, p, plan.landing);
    const int n = static_cast<int>(std::floor(p.t3 / dt + 1e-9));
    for (int k = 0; k <= n; ++k) j["samples"].push_back(sample_json(kin.at(k * dt)));
    if (p.t3 - n * dt > 1e-9) j["samples"].push_back(sample_json(kin.at(p.t3)));
  }
  return j;
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& doc) {
  write_file_atomically(path, doc.dump(1) + "\n");
}

}  // namespace dlc
