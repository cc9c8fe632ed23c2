#include "dlc_server/plan_encoding.hpp"

#include "dlc/constraints.hpp"
#include "dlc/motion_kind.hpp"
#include "dlc/plan_file.hpp"
#include "dlc/whole_body.hpp"
#include "dlc_proto/compact_trajectory.hpp"

namespace dlc::server {
namespace {

using FloatField = google::protobuf::RepeatedField<float>;

void add_doubles(const Eigen::Vector3d& v, google::protobuf::RepeatedField<double>* out) {
  for (int i = 0; i < 3; ++i) out->Add(v[i]);
}

void add_floats(const std::array<double, 3>& v, FloatField* out) {
  for (int i = 0; i < 3; ++i) out->Add(static_cast<float>(v[i]));
}

template <std::size_t N>
void set_floats(const std::array<double, N>& a, FloatField* out) {
  out->Resize(static_cast<int>(N), 0.0f);
  float* dst = out->mutable_data();
  for (std::size_t i = 0; i < N; ++i) dst[i] = static_cast<float>(a[i]);
}

std::uint32_t contact_mask(const std::array<bool, kLegs>& contact) {
  std::uint32_t mask = 0;
  for (int leg = 0; leg < kLegs; ++leg)
    if (contact[leg]) mask |= 1u << leg;
  return mask;
}

void encode_summary(const dlc::RobotModel& model, const dlc::Plan& plan, dlc::v1::PlanSummary* s) {
  s->set_feasible(plan.feasible);
  s->set_fitness(plan.fitness);
  if (plan.violated_group != 0)
    s->set_violated_group(to_string(static_cast<ConstraintGroup>(plan.violated_group)));
  s->set_solve_ms(plan.stats.solve_ms);
  s->set_generations(static_cast<std::uint32_t>(plan.stats.generations));
  s->set_evaluations(static_cast<std::uint32_t>(plan.stats.evaluations));
  s->set_seed(plan.stats.seed);
  s->set_threads(static_cast<std::uint32_t>(plan.stats.threads));
  s->set_warm_start(plan.stats.warm_start);
  if (plan.stats.warm_start) s->set_library_entry_id(plan.stats.library_entry);
  s->set_energy(plan.evaluation.energy());
  for (const double d : plan.d_res.to_array()) s->add_d_res(d);
  s->set_robot_hash(model.hash());
  s->set_plane_inertia(plan.setup.inertia);
}

void encode_terrain(const dlc::JumpSetup& setup, dlc::v1::Terrain* out) {
  const Terrain& terrain = setup.terrain;
  out->set_plane(plane_kind_info(setup.base_plane).plan_file_name);
  out->set_heading(setup.plane.heading);
  out->set_ground_start(terrain.ground_start);
  out->set_ground_land(terrain.ground_land);
  if (terrain.edge) out->set_edge(*terrain.edge);
  out->set_land_side(terrain.land_side);
  for (const Obstacle& o : terrain.obstacles) {
    auto* r = out->add_obstacles();
    r->set_u_min(o.u_min);
    r->set_u_max(o.u_max);
    r->set_z_min(o.z_min);
    r->set_z_max(o.z_max);
  }
}

}  // namespace

void encode_robot(const dlc::RobotModel& model, dlc::v1::RobotLimits* out) {
  add_doubles(model.torque_limit, out->mutable_torque_limits());
  out->set_velocity_limit(model.joint_speed_limit);
  add_doubles(model.joint_min, out->mutable_joint_min());
  add_doubles(model.joint_max, out->mutable_joint_max());
  out->set_mass(model.mass);
  // The standing robot's composite inertia (diagonal, trunk frame): what the trunk turns with
  // when the legs are still.
  std::array<Eigen::Vector3d, kLegs> stand;
  stand.fill(model.stand_joints);
  add_doubles(Eigen::Vector3d(dlc::locked_inertia(model, stand).diagonal()),
              out->mutable_inertia());
  out->set_mu(model.mu);
  out->set_gravity(model.gravity);
  auto* legs = out->mutable_legs();
  add_doubles(model.hip_offset, legs->mutable_hip_offset());
  legs->set_abad_link(model.l1);
  legs->set_knee_offset_y(model.l4);
  legs->set_thigh(model.l2);
  legs->set_shank(model.l3);
  for (int k = 0; k < kLinkKinds; ++k) {
    const LinkInertia& l = model.links[k];
    auto* link = out->add_links();
    link->set_name(to_string(static_cast<LinkKind>(k)));
    link->set_mass(l.mass);
    add_doubles(l.com, link->mutable_com());
    const Eigen::Matrix3d& I = l.inertia;
    for (const double v : {I(0, 0), I(1, 1), I(2, 2), I(0, 1), I(0, 2), I(1, 2)})
      link->add_inertia(v);
  }
  for (int j = 0; j < 3; ++j) out->add_armature(model.armature(j));
  out->set_foot_radius(model.foot_radius);
  add_doubles(model.stand_joints, out->mutable_stand_joints());
}

namespace {

void encode_sample(const PlanSample& in, dlc::v1::Sample* out) {
  out->set_t(in.t);
  set_floats(in.q, out->mutable_q());
  set_floats(in.qd, out->mutable_qd());
  set_floats(in.tau, out->mutable_tau_ff());
  out->set_contact_mask(contact_mask(in.contact));
  // The wire's com_* channels carry the trunk frame (the robot's stance feedback compares it with
  // its legs and IMU).
  add_floats(in.base_pos, out->mutable_com_pos());
  add_floats(in.base_vel, out->mutable_com_vel());
  add_floats(in.base_rpy, out->mutable_com_rpy());
  add_floats(in.base_omega, out->mutable_com_omega());
  FloatField* feet = out->mutable_foot_pos();
  feet->Reserve(3 * kLegs);
  for (const std::array<double, 3>& foot : in.foot_pos) add_floats(foot, feet);
  add_floats(in.com_pos, out->mutable_whole_com_pos());
  add_floats(in.com_vel, out->mutable_whole_com_vel());
  add_floats(in.h_ang, out->mutable_h_ang());
  FloatField* grf = out->mutable_grf();
  grf->Reserve(3 * kLegs);
  for (const std::array<double, 3>& f : in.grf) add_floats(f, grf);
}

// The samples' numbers as doubles, in the compact encoding's channel order.
dlc::compact::Samples plain_samples(const std::vector<PlanSample>& samples) {
  dlc::compact::Samples out;
  out.t.reserve(samples.size());
  out.contact_mask.reserve(samples.size());
  out.values.resize(samples.size() * dlc::compact::kChannels);
  double* v = out.values.data();
  auto put = [&v](const auto& a, int n) {
    for (int i = 0; i < n; ++i) *v++ = a[i];
  };
  for (const PlanSample& s : samples) {
    out.t.push_back(s.t);
    out.contact_mask.push_back(contact_mask(s.contact));
    put(s.q, 3 * kLegs);
    put(s.qd, 3 * kLegs);
    put(s.tau, 3 * kLegs);
    put(s.base_pos, 3);
    put(s.base_vel, 3);
    put(s.base_rpy, 3);
    put(s.base_omega, 3);
    for (const std::array<double, 3>& foot : s.foot_pos) put(foot, 3);
    put(s.com_pos, 3);
    put(s.com_vel, 3);
    put(s.h_ang, 3);
    for (const std::array<double, 3>& f : s.grf) put(f, 3);
  }
  return out;
}

}  // namespace

void encode_plan(const dlc::RobotModel& model, const dlc::Plan& plan, double dt,
                 dlc::v1::PlanResponse* out, dlc::v1::TrajectoryEncoding encoding) {
  out->set_motion(plan.motion);
  const Target& t = plan.target;
  auto* target = out->mutable_target();
  target->set_x(t.x);
  target->set_y(t.y);
  target->set_z(t.z);
  target->set_roll(t.roll);
  target->set_pitch(t.pitch);
  target->set_yaw(t.yaw);
  if (t.apex) target->set_apex(*t.apex);
  encode_summary(model, plan, out->mutable_summary());
  encode_terrain(plan.setup, out->mutable_terrain());
  for (const PlanPhase& ph : plan_phases(plan)) {
    auto* p = out->add_phases();
    p->set_name(ph.name);
    p->set_start(ph.start);
    p->set_end(ph.end);
    p->set_contact_mask(contact_mask(ph.contact));
  }
  encode_robot(model, out->mutable_robot());
  out->mutable_controller()->set_liftoff_lead_s(plan.liftoff_lead);
  out->mutable_controller()->set_landing_mode(plan.landing_mode == Landing::rear_pair
                                                  ? dlc::v1::LANDING_MODE_REAR_PAIR
                                                  : dlc::v1::LANDING_MODE_FOUR_FEET);
  auto* trajectory = out->mutable_trajectory();
  trajectory->set_dt(dt);
  const std::vector<PlanSample> samples = plan_samples(model, plan, dt);
  // Compact when asked for; a plan it cannot carry (a value not finite or out of its range) goes
  // as samples, which the client's verification then refuses with the sample and the value.
  if (encoding == dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1 && !samples.empty() &&
      dlc::compact::encode(plain_samples(samples), dt, trajectory->mutable_compact()).empty())
    return;
  trajectory->clear_compact();
  trajectory->mutable_samples()->Reserve(static_cast<int>(samples.size()));
  for (const PlanSample& s : samples) encode_sample(s, trajectory->add_samples());
}

}  // namespace dlc::server
