#include "dlc/plan_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "dlc/whole_body.hpp"
#include "dlc_cli/atomic_file.hpp"

namespace dlc {
namespace {

nlohmann::ordered_json vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

PlanSample make_sample(const JumpPlane& plane, const RobotState& s) {
  PlanSample out;
  out.t = s.t;
  out.base_pos = s.trunk.pos;
  out.base_rpy = body_rpy(plane, s.trunk.R, s.theta);
  const Eigen::Quaterniond quat(s.trunk.R);
  out.base_quat = Eigen::Vector4d(quat.w(), quat.x(), quat.y(), quat.z());
  out.base_vel = s.trunk.vel;
  out.base_omega = s.trunk.omega;
  out.com_pos = s.com_world;
  out.com_vel = s.com_vel_world;
  out.h_ang = s.h;
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegState& l = s.legs[leg];
    out.contact[leg] = l.contact;
    out.foot_pos[leg] = l.foot;
    out.grf[leg] = l.contact ? l.force : Eigen::Vector3d::Zero();
    for (int k = 0; k < 3; ++k) {
      out.q[3 * leg + k] = l.q[k];
      out.qd[3 * leg + k] = l.qd[k];
      out.tau[3 * leg + k] = l.tau[k];
    }
  }
  return out;
}

nlohmann::ordered_json sample_json(const PlanSample& s) {
  using json = nlohmann::ordered_json;
  json j;
  j["t"] = s.t;
  j["base_pos"] = vec(s.base_pos);
  j["base_rpy"] = vec(s.base_rpy);
  j["base_quat"] = {s.base_quat[0], s.base_quat[1], s.base_quat[2], s.base_quat[3]};
  j["base_vel"] = vec(s.base_vel);
  j["base_omega"] = vec(s.base_omega);
  j["com_pos"] = vec(s.com_pos);
  j["com_vel"] = vec(s.com_vel);
  j["h_ang"] = vec(s.h_ang);
  auto contact = json::array(), feet = json::array(), grf = json::array();
  auto q = json::array(), qd = json::array(), tau = json::array();
  for (int leg = 0; leg < kLegs; ++leg) {
    contact.push_back(s.contact[leg] ? 1 : 0);
    feet.push_back(vec(s.foot_pos[leg]));
    grf.push_back(vec(s.grf[leg]));
  }
  for (int i = 0; i < 3 * kLegs; ++i) {
    q.push_back(s.q[i]);
    qd.push_back(s.qd[i]);
    tau.push_back(s.tau[i]);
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

Eigen::Vector3d body_rpy(const JumpPlane& plane, const Eigen::Matrix3d& R, double theta) {
  constexpr double kTwoPi = 6.283185307179586;
  const Eigen::Vector3d a = plane.axis();
  // Z-Y-X angles of R, then the plane's own angle moved by whole turns to the unwrapped theta.
  const double pitch = std::asin(std::clamp(-R(2, 0), -1.0, 1.0));
  Eigen::Vector3d rpy(std::atan2(R(2, 1), R(2, 2)), pitch, std::atan2(R(1, 0), R(0, 0)));
  auto unwrap = [&](double angle, double near) {
    return angle + kTwoPi * std::round((near - angle) / kTwoPi);
  };
  if (plane.vertical_axis) {
    rpy.z() = unwrap(rpy.z(), theta);
  } else if (std::abs(a.y()) > 1 - 1e-9) {
    // Pitch: Z-Y-X cannot pass ±π/2, but a sagittal trunk turns about y alone, so its pitch is
    // theta and roll and yaw stay 0.
    return {0.0, a.y() * theta, 0.0};
  } else if (std::abs(a.x()) > 1 - 1e-9) {
    rpy.x() = unwrap(rpy.x(), a.x() * theta);
  }
  return rpy;
}

std::vector<PlanSample> plan_samples(const RobotModel& model, const Plan& plan, double dt) {
  std::vector<PlanSample> out;
  if (!plan.evaluation.transformed) return out;
  const JumpProfile& p = plan.profile;
  // The trunk integrated on the evaluation's grid (so the exported plan is the evaluated one),
  // sampled every dt.
  const JumpKinematics kin(model, plan.setup, p, plan.landing, {true, true, true, true},
                           plan.grid_dt);
  // A best-effort plan whose stance feet leave their legs' reach ends where the trunk does.
  const double end = kin.ok() ? p.t3 : kin.failure_time() - plan.grid_dt;
  const int n = static_cast<int>(std::floor(end / dt + 1e-9));
  if (end < 0) return out;
  out.reserve(static_cast<std::size_t>(n) + 2);
  auto add = [&](const RobotState& s) { out.push_back(make_sample(plan.setup.plane, s)); };
  for (int k = 0; k <= n; ++k) add(kin.at(k * dt));
  if (kin.ok() && p.t3 - n * dt > 1e-9) add(kin.at(p.t3));
  return out;
}

std::vector<PlanPhase> plan_phases(const Plan& plan) {
  std::vector<PlanPhase> out;
  if (!plan.evaluation.transformed) return out;
  const JumpProfile& p = plan.profile;
  auto phase = [&](const char* name, double a, double b, bool front, bool rear) {
    PlanPhase ph;
    ph.name = name;
    ph.start = a;
    ph.end = b;
    for (int leg = 0; leg < kLegs; ++leg) ph.contact[leg] = plan.setup.leading[leg] ? front : rear;
    out.push_back(ph);
  };
  phase("four_contact", 0.0, p.t1, true, true);
  const char* push = p.phase2.front_contact && p.phase2.rear_contact
                         ? "four_contact_push"
                         : (p.phase2.front_contact ? "front_contact" : "rear_contact");
  phase(push, p.t1, p.t2, p.phase2.front_contact, p.phase2.rear_contact);
  phase("flight", p.t2, p.t3, false, false);
  return out;
}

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
  j["phases"] = json::array();
  for (const PlanPhase& ph : plan_phases(plan)) {
    json contact = json::array();
    for (const bool c : ph.contact) contact.push_back(c ? 1 : 0);
    j["phases"].push_back(
        {{"name", ph.name}, {"start", ph.start}, {"end", ph.end}, {"contact", contact}});
  }
  json links = {{"frames",
                 "each link in its own frame about its CoM, for the left legs; right legs mirror "
                 "y (com.y, Ixy, Iyz change sign); inertia [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]"},
                {"hip_offset", vec(model.hip_offset)},
                {"abad_link", model.l1},
                {"knee_offset_y", model.l4},
                {"thigh", model.l2},
                {"shank", model.l3}};
  json inertial = json::object();
  for (int k = 0; k < kLinkKinds; ++k) {
    const LinkInertia& l = model.links[k];
    const Eigen::Matrix3d& I = l.inertia;
    inertial[to_string(static_cast<LinkKind>(k))] = {
        {"mass", l.mass},
        {"com", vec(l.com)},
        {"inertia", {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}}};
  }
  links["inertial"] = inertial;
  // Rotor spin inertia × gear ratio² per joint (abad, hip, knee): in the torque of q̈.
  links["armature"] = {model.armature(0), model.armature(1), model.armature(2)};
  // The feet are spheres of this radius centred on foot_pos; the ground force acts at their
  // lowest point.
  links["foot_radius"] = model.foot_radius;
  std::array<Eigen::Vector3d, kLegs> stand;
  stand.fill(model.stand_joints);
  j["robot"] = {{"name", model.name},
                {"mass", model.mass},
                // The standing robot's composite inertia about its CoM (diagonal, trunk frame).
                {"standing_inertia", vec(Eigen::Vector3d(locked_inertia(model, stand).diagonal()))},
                {"mu", model.mu},
                {"torque_limits", vec(model.torque_limit)},
                {"velocity_limit", model.joint_speed_limit},
                {"joint_min", vec(model.joint_min)},
                {"joint_max", vec(model.joint_max)},
                {"gravity", model.gravity},
                // Where a landing settles: the standing pose (abad, hip, knee; every leg).
                {"stand_joints", vec(model.stand_joints)},
                // Everything a reader needs to re-derive the whole robot's CoM and momentum from
                // the trunk state and the joints (docs/plan-format.md).
                {"links", links}};
  // The inertia the stance dynamics turn the trunk with about the plane axis (JumpSetup::inertia).
  j["plane_inertia"] = setup.inertia;
  // How the robot plays it (the motion's catalogue row): its legs' swing starts this early.
  j["controller"] = {{"liftoff_lead_s", plan.liftoff_lead},
                     {"landing_mode", to_string(plan.landing_mode)}};
  j["dt"] = dt;
  j["samples"] = json::array();
  for (const PlanSample& sample : plan_samples(model, plan, dt))
    j["samples"].push_back(sample_json(sample));
  return j;
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& doc) {
  cli::write_file_atomically(path, doc.dump(1) + "\n");
}

}  // namespace dlc
