#include "dlc/plan_file.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dlc/motion_kind.hpp"
#include "dlc/whole_body.hpp"
#include "dlc_cli/atomic_file.hpp"

namespace dlc {
namespace {

std::array<double, 3> vec(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

PlanSample make_sample(const JumpPlane& plane, const RobotState& s) {
  PlanSample out;
  out.t = s.t;
  out.base_pos = vec(s.trunk.pos);
  out.base_rpy = vec(body_rpy(plane, s.trunk.R, s.theta));
  const Eigen::Quaterniond quat(s.trunk.R);
  out.base_quat = {quat.w(), quat.x(), quat.y(), quat.z()};
  out.base_vel = vec(s.trunk.vel);
  out.base_omega = vec(s.trunk.omega);
  out.com_pos = vec(s.com_world);
  out.com_vel = vec(s.com_vel_world);
  out.h_ang = vec(s.h);
  for (int leg = 0; leg < kLegs; ++leg) {
    const LegState& l = s.legs[leg];
    out.contact[leg] = l.contact;
    out.foot_pos[leg] = vec(l.foot);
    out.grf[leg] = vec(l.contact ? l.force : Eigen::Vector3d::Zero());
    for (int k = 0; k < 3; ++k) {
      out.q[3 * leg + k] = l.q[k];
      out.qd[3 * leg + k] = l.qd[k];
      out.tau[3 * leg + k] = l.tau[k];
    }
  }
  return out;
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

namespace {

types::PlanTerrain plan_terrain(const JumpSetup& setup) {
  const Terrain& terrain = setup.terrain;
  types::PlanTerrain t;
  t.plane = plane_kind_info(setup.base_plane).plan_file_name;
  const Eigen::Vector3d e_u = setup.plane.e_u();
  t.direction = {e_u.x(), e_u.y()};
  t.heading = setup.plane.heading;
  static_cast<Terrain&>(t) = terrain;
  return t;
}

types::PlanRobot plan_robot(const RobotModel& model) {
  types::PlanRobot r;
  r.name = model.name;
  r.mass = model.mass;
  std::array<Eigen::Vector3d, kLegs> stand;
  stand.fill(model.stand_joints);
  const Eigen::Vector3d inertia = locked_inertia(model, stand).diagonal();
  r.standing_inertia = {inertia.x(), inertia.y(), inertia.z()};
  r.mu = model.mu;
  r.torque_limits = vec(model.torque_limit);
  r.velocity_limit = model.joint_speed_limit;
  r.joint_min = vec(model.joint_min);
  r.joint_max = vec(model.joint_max);
  r.gravity = model.gravity;
  r.stand_joints = vec(model.stand_joints);
  types::PlanLinks links;
  links.hip_offset = vec(model.hip_offset);
  links.abad_link = model.l1;
  links.knee_offset_y = model.l4;
  links.thigh = model.l2;
  links.shank = model.l3;
  for (int k = 0; k < kLinkKinds; ++k) {
    const LinkInertia& l = model.links[k];
    const Eigen::Matrix3d& I = l.inertia;
    links.inertial.push_back({to_string(static_cast<LinkKind>(k)),
                              l.mass,
                              {l.com.x(), l.com.y(), l.com.z()},
                              {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)}});
  }
  links.armature = {model.armature(0), model.armature(1), model.armature(2)};
  links.foot_radius = model.foot_radius;
  r.links = links;
  return r;
}

}  // namespace

types::PlanDocument plan_document(const RobotModel& model, const Plan& plan, double dt) {
  types::PlanDocument d;
  d.motion = plan.motion;
  const Target& t = plan.target;
  d.target = {t.x, t.y, t.z, t.roll, t.pitch, t.yaw, t.apex};
  d.feasible = plan.feasible;
  d.fitness = plan.fitness;
  if (plan.violated_group != 0)
    d.violated_group = to_string(static_cast<ConstraintGroup>(plan.violated_group));
  d.stats.solve_ms = plan.stats.solve_ms;
  d.stats.generations = plan.stats.generations;
  d.stats.evaluations = plan.stats.evaluations;
  d.stats.seed = plan.stats.seed;
  d.stats.threads = plan.stats.threads;
  d.stats.warm_start = plan.stats.warm_start;
  if (plan.stats.warm_start) d.stats.library_entry = plan.stats.library_entry;
  d.terrain = plan_terrain(plan.setup);
  const auto d_res = plan.d_res.to_array();
  d.d_res.assign(d_res.begin(), d_res.end());
  d.energy = plan.evaluation.energy();
  d.robot_hash = model.hash();
  d.phases = plan_phases(plan);
  d.robot = plan_robot(model);
  // The inertia the stance dynamics turn the trunk with about the plane axis (JumpSetup::inertia).
  d.plane_inertia = plan.setup.inertia;
  d.liftoff_lead_s = plan.liftoff_lead;
  d.landing_mode = plan.landing_mode;
  d.dt = dt;
  d.samples = plan_samples(model, plan, dt);
  return d;
}

nlohmann::ordered_json plan_to_json(const RobotModel& model, const Plan& plan, double dt) {
  return types::plan_file_json(plan_document(model, plan, dt));
}

void write_json_file(const std::string& path, const nlohmann::ordered_json& doc) {
  cli::write_file_atomically(path, doc.dump(1) + "\n");
}

}  // namespace dlc
