#include "dlc_server/plan_encoding.hpp"

namespace dlc::server {
namespace {

using json = nlohmann::ordered_json;

template <typename Field>
void add_all(const json& arr, Field* out) {
  for (const auto& v : arr) out->Add(v.get<double>());
}

void add_floats(const json& arr, google::protobuf::RepeatedField<float>* out) {
  for (const auto& v : arr) out->Add(static_cast<float>(v.get<double>()));
}

std::uint32_t mask(const json& contact) {
  std::uint32_t m = 0;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i].get<int>() != 0) m |= 1u << i;
  return m;
}

}  // namespace

void plan_json_to_response(const json& j, dlc::v1::PlanResponse* out) {
  out->set_motion(j.at("motion").get<std::string>());
  const json& t = j.at("target");
  auto* target = out->mutable_target();
  target->set_x(t.at("x").get<double>());
  target->set_y(t.at("y").get<double>());
  target->set_z(t.at("z").get<double>());
  target->set_roll(t.at("roll").get<double>());
  target->set_pitch(t.at("pitch").get<double>());
  target->set_yaw(t.at("yaw").get<double>());
  if (!t.at("apex").is_null()) target->set_apex(t.at("apex").get<double>());

  auto* s = out->mutable_summary();
  s->set_feasible(j.at("feasible").get<bool>());
  s->set_fitness(j.at("fitness").get<double>());
  if (!j.at("violated_group").is_null())
    s->set_violated_group(j.at("violated_group").get<std::string>());
  const json& st = j.at("stats");
  s->set_solve_ms(st.at("solve_ms").get<double>());
  s->set_generations(st.at("generations").get<std::uint32_t>());
  s->set_evaluations(st.at("evaluations").get<std::uint32_t>());
  s->set_seed(st.at("seed").get<std::uint64_t>());
  s->set_threads(st.at("threads").get<std::uint32_t>());
  s->set_warm_start(st.at("warm_start").get<bool>());
  if (st.contains("library_entry") && !st.at("library_entry").is_null())
    s->set_library_entry_id(st.at("library_entry").get<std::string>());
  s->set_energy(j.at("energy").get<double>());
  add_all(j.at("d_res"), s->mutable_d_res());
  s->set_robot_hash(j.at("robot_hash").get<std::string>());

  if (j.contains("terrain") && !j.at("terrain").is_null()) {
    const json& g = j.at("terrain");
    auto* terrain = out->mutable_terrain();
    terrain->set_plane(g.at("plane").get<std::string>());
    terrain->set_heading(g.at("heading").get<double>());
    terrain->set_ground_start(g.at("ground_start").get<double>());
    terrain->set_ground_land(g.at("ground_land").get<double>());
    if (!g.at("edge").is_null()) terrain->set_edge(g.at("edge").get<double>());
    terrain->set_land_side(g.at("land_side").get<int>());
    for (const json& o : g.at("obstacles")) {
      auto* r = terrain->add_obstacles();
      r->set_u_min(o.at("u").at(0).get<double>());
      r->set_u_max(o.at("u").at(1).get<double>());
      r->set_z_min(o.at("z").at(0).get<double>());
      r->set_z_max(o.at("z").at(1).get<double>());
    }
  }

  for (const json& ph : j.at("phases")) {
    auto* p = out->add_phases();
    p->set_name(ph.at("name").get<std::string>());
    p->set_start(ph.at("start").get<double>());
    p->set_end(ph.at("end").get<double>());
    p->set_contact_mask(mask(ph.at("contact")));
  }

  const json& r = j.at("robot");
  auto* robot = out->mutable_robot();
  add_all(r.at("torque_limits"), robot->mutable_torque_limits());
  robot->set_velocity_limit(r.at("velocity_limit").get<double>());
  add_all(r.at("joint_min"), robot->mutable_joint_min());
  add_all(r.at("joint_max"), robot->mutable_joint_max());
  robot->set_mass(r.at("mass").get<double>());
  add_all(r.at("inertia"), robot->mutable_inertia());
  robot->set_mu(r.at("mu").get<double>());
  robot->set_gravity(r.at("gravity").get<double>());

  auto* tr = out->mutable_trajectory();
  tr->set_dt(j.at("dt").get<double>());
  for (const json& js : j.at("samples")) {
    auto* x = tr->add_samples();
    x->set_t(js.at("t").get<double>());
    add_floats(js.at("q"), x->mutable_q());
    add_floats(js.at("qd"), x->mutable_qd());
    add_floats(js.at("tau"), x->mutable_tau_ff());
    x->set_contact_mask(mask(js.at("contact")));
    add_floats(js.at("com_pos"), x->mutable_com_pos());
    add_floats(js.at("com_vel"), x->mutable_com_vel());
    add_floats(js.at("com_rpy"), x->mutable_com_rpy());
    add_floats(js.at("com_omega"), x->mutable_com_omega());
    for (const json& foot : js.at("foot_pos")) add_floats(foot, x->mutable_foot_pos());
  }
}

}  // namespace dlc::server
