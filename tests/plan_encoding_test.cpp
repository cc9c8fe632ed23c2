// The server's direct encoder (planner result -> PlanResponse) against the path it replaced: the
// dlc.plan/2 document of dlc::plan_to_json converted field by field to protobuf. Both must give the
// same message, byte for byte, for plans of every kind of plane, terrain and outcome.
#include "dlc_server/plan_encoding.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <string>

#include "dlc/plan_file.hpp"
#include "dlc/premotion_library.hpp"
#include "dlc_client/plan_conversion.hpp"
#include "test_support.hpp"

namespace {

using json = nlohmann::ordered_json;

// The server's former encoding, kept here as the reference: the plan file's JSON, then protobuf
// (doubles rounded to float32 where the schema has float).
void add_doubles(const json& arr, google::protobuf::RepeatedField<double>* out) {
  for (const auto& v : arr) out->Add(v.get<double>());
}

void add_floats(const json& arr, google::protobuf::RepeatedField<float>* out) {
  for (const auto& v : arr) out->Add(static_cast<float>(v.get<double>()));
}

std::uint32_t mask_of(const json& contact) {
  std::uint32_t m = 0;
  for (std::size_t i = 0; i < contact.size(); ++i)
    if (contact[i].get<int>() != 0) m |= 1u << i;
  return m;
}

dlc::v1::PlanResponse response_via_plan_file(const json& j) {
  dlc::v1::PlanResponse out;
  out.set_motion(j.at("motion").get<std::string>());
  const json& t = j.at("target");
  auto* target = out.mutable_target();
  target->set_x(t.at("x").get<double>());
  target->set_y(t.at("y").get<double>());
  target->set_z(t.at("z").get<double>());
  target->set_roll(t.at("roll").get<double>());
  target->set_pitch(t.at("pitch").get<double>());
  target->set_yaw(t.at("yaw").get<double>());
  if (!t.at("apex").is_null()) target->set_apex(t.at("apex").get<double>());

  auto* s = out.mutable_summary();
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
  if (!st.at("library_entry").is_null())
    s->set_library_entry_id(st.at("library_entry").get<std::string>());
  s->set_energy(j.at("energy").get<double>());
  add_doubles(j.at("d_res"), s->mutable_d_res());
  s->set_robot_hash(j.at("robot_hash").get<std::string>());
  s->set_plane_inertia(j.at("plane_inertia").get<double>());

  const json& g = j.at("terrain");
  auto* terrain = out.mutable_terrain();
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
  for (const json& ph : j.at("phases")) {
    auto* p = out.add_phases();
    p->set_name(ph.at("name").get<std::string>());
    p->set_start(ph.at("start").get<double>());
    p->set_end(ph.at("end").get<double>());
    p->set_contact_mask(mask_of(ph.at("contact")));
  }
  const json& r = j.at("robot");
  auto* robot = out.mutable_robot();
  add_doubles(r.at("torque_limits"), robot->mutable_torque_limits());
  robot->set_velocity_limit(r.at("velocity_limit").get<double>());
  add_doubles(r.at("joint_min"), robot->mutable_joint_min());
  add_doubles(r.at("joint_max"), robot->mutable_joint_max());
  robot->set_mass(r.at("mass").get<double>());
  add_doubles(r.at("standing_inertia"), robot->mutable_inertia());
  robot->set_mu(r.at("mu").get<double>());
  robot->set_gravity(r.at("gravity").get<double>());
  const json& links = r.at("links");
  auto* legs = robot->mutable_legs();
  add_doubles(links.at("hip_offset"), legs->mutable_hip_offset());
  legs->set_abad_link(links.at("abad_link").get<double>());
  legs->set_knee_offset_y(links.at("knee_offset_y").get<double>());
  legs->set_thigh(links.at("thigh").get<double>());
  legs->set_shank(links.at("shank").get<double>());
  for (const auto& [name, link] : links.at("inertial").items()) {
    auto* l = robot->add_links();
    l->set_name(name);
    l->set_mass(link.at("mass").get<double>());
    add_doubles(link.at("com"), l->mutable_com());
    add_doubles(link.at("inertia"), l->mutable_inertia());
  }
  add_doubles(links.at("armature"), robot->mutable_armature());
  robot->set_foot_radius(links.at("foot_radius").get<double>());

  out.mutable_controller()->set_liftoff_lead_s(
      j.at("controller").at("liftoff_lead_s").get<double>());
  out.mutable_controller()->set_landing_mode(j.at("controller").at("landing_mode") == "rear_pair"
                                                 ? dlc::v1::LANDING_MODE_REAR_PAIR
                                                 : dlc::v1::LANDING_MODE_FOUR_FEET);
  add_doubles(r.at("stand_joints"), robot->mutable_stand_joints());
  auto* tr = out.mutable_trajectory();
  tr->set_dt(j.at("dt").get<double>());
  for (const json& js : j.at("samples")) {
    auto* x = tr->add_samples();
    x->set_t(js.at("t").get<double>());
    add_floats(js.at("q"), x->mutable_q());
    add_floats(js.at("qd"), x->mutable_qd());
    add_floats(js.at("tau"), x->mutable_tau_ff());
    x->set_contact_mask(mask_of(js.at("contact")));
    // The wire's com_* channels carry the trunk frame (plan/2 base_*).
    add_floats(js.at("base_pos"), x->mutable_com_pos());
    add_floats(js.at("base_vel"), x->mutable_com_vel());
    add_floats(js.at("base_rpy"), x->mutable_com_rpy());
    add_floats(js.at("base_omega"), x->mutable_com_omega());
    for (const json& foot : js.at("foot_pos")) add_floats(foot, x->mutable_foot_pos());
    add_floats(js.at("com_pos"), x->mutable_whole_com_pos());
    add_floats(js.at("com_vel"), x->mutable_whole_com_vel());
    add_floats(js.at("h_ang"), x->mutable_h_ang());
    for (const json& f : js.at("grf")) add_floats(f, x->mutable_grf());
  }
  return out;
}

// Every float of a sample within float32 rounding of the plan file's double.
void check_sample_within_float32(const dlc::v1::Sample& s, const json& js, int index) {
  INFO("sample " << index);
  REQUIRE(s.t() == js.at("t").get<double>());
  auto near = [](const google::protobuf::RepeatedField<float>& got, const json& want,
                 const char* what) {
    INFO(what);
    REQUIRE(static_cast<std::size_t>(got.size()) == want.size());
    for (int i = 0; i < got.size(); ++i) {
      const double w = want.at(static_cast<std::size_t>(i)).get<double>();
      CHECK(std::abs(got.Get(i) - w) <= 6e-8 * std::abs(w) + 1e-30);
    }
  };
  near(s.q(), js.at("q"), "q");
  near(s.qd(), js.at("qd"), "qd");
  near(s.tau_ff(), js.at("tau"), "tau_ff");
  near(s.com_pos(), js.at("base_pos"), "com_pos");
  near(s.com_vel(), js.at("base_vel"), "com_vel");
  json feet = json::array();
  for (const json& foot : js.at("foot_pos"))
    for (const json& v : foot) feet.push_back(v);
  near(s.foot_pos(), feet, "foot_pos");
  near(s.whole_com_pos(), js.at("com_pos"), "whole_com_pos");
  near(s.whole_com_vel(), js.at("com_vel"), "whole_com_vel");
  near(s.h_ang(), js.at("h_ang"), "h_ang");
  json grf = json::array();
  for (const json& f : js.at("grf"))
    for (const json& v : f) grf.push_back(v);
  near(s.grf(), grf, "grf");
  CHECK(s.contact_mask() == mask_of(js.at("contact")));
}

void check_same_encoding(const dlc::Plan& plan) {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const double dt = 1.0 / ctx.model.control_rate_hz;
  const json doc = dlc::plan_to_json(ctx.model, plan, dt);
  const dlc::v1::PlanResponse reference = response_via_plan_file(doc);
  dlc::v1::PlanResponse direct;
  dlc::server::encode_plan(ctx.model, plan, dt, &direct);

  INFO(plan.motion << ", feasible " << plan.feasible << ", " << doc.at("samples").size()
                   << " samples");
  REQUIRE(direct.trajectory().samples_size() == static_cast<int>(doc.at("samples").size()));
  for (int i = 0; i < direct.trajectory().samples_size(); ++i)
    check_sample_within_float32(direct.trajectory().samples(i), doc.at("samples").at(i), i);
  CHECK(direct.summary().DebugString() == reference.summary().DebugString());
  CHECK(direct.terrain().DebugString() == reference.terrain().DebugString());
  CHECK(direct.target().DebugString() == reference.target().DebugString());
  CHECK(direct.phases_size() == reference.phases_size());
  // The whole message, byte for byte.
  CHECK(direct.SerializeAsString() == reference.SerializeAsString());
}

dlc::Plan plan_for(const std::string& motion, const dlc::JumpRequest& request,
                   std::size_t max_generations = 300,
                   const dlc::PremotionLibrary* library = nullptr) {
  dlc::PlannerParameters params;
  params.seed = 1;
  params.de.max_generations = max_generations;
  params.warm_start.library = library;
  return dlc::plan_jump(dlc_test::context(), motion, request, params, &dlc_test::pool());
}

}  // namespace

TEST_CASE("Direct encoding equals the plan file's: sagittal, apex and back-flip motions",
          "[server][encoding]") {
  check_same_encoding(dlc_test::default_plan("vertical_jump"));
  check_same_encoding(dlc_test::default_plan("backflip"));
}

TEST_CASE("Direct encoding equals the plan file's: coronal, turned plane, platform, obstacles",
          "[server][encoding]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  check_same_encoding(dlc_test::default_plan("side_jump"));

  dlc::JumpRequest turned = dlc::default_request(ctx.catalogue.get("front_jump"));
  turned.heading = 0.3;
  turned.target.x = 0.5 * std::cos(0.3);
  turned.target.y = 0.5 * std::sin(0.3);
  const dlc::Plan turned_plan = plan_for("front_jump", turned);
  CHECK(turned_plan.setup.plane.heading == Approx(0.3));
  check_same_encoding(turned_plan);

  dlc::JumpRequest desk = dlc::default_request(ctx.catalogue.get("desk_jump"));
  desk.terrain.obstacles.push_back({-1.5, -1.4, 0.0, 1.0});
  const dlc::Plan desk_plan = plan_for("desk_jump", desk);
  REQUIRE(desk_plan.setup.terrain.edge.has_value());
  check_same_encoding(desk_plan);
}

TEST_CASE("Direct encoding equals the plan file's: infeasible best effort and a warm start",
          "[server][encoding]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  dlc::JumpRequest far = dlc::default_request(ctx.catalogue.get("front_jump"));
  far.target.x = 3.0;
  far.enforce_ranges = false;
  const dlc::Plan infeasible = plan_for("front_jump", far, 20);
  REQUIRE_FALSE(infeasible.feasible);
  REQUIRE(infeasible.violated_group != 0);
  check_same_encoding(infeasible);

  static const dlc::PremotionLibrary library =
      dlc::PremotionLibrary::load(dlc::PremotionLibrary::default_dir(), ctx.model.hash());
  const dlc::Plan warm =
      plan_for("front_jump", dlc::default_request(ctx.catalogue.get("front_jump")), 300, &library);
  REQUIRE(warm.stats.warm_start);
  check_same_encoding(warm);
}

TEST_CASE("The motion's lift-off lead reaches the robot through the plan file and the wire",
          "[planner]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const double dt = 1.0 / ctx.model.control_rate_hz;
  for (const std::string motion : {"window_jump", "backflip"}) {
    INFO(motion);
    const double lead = ctx.catalogue.get(motion).liftoff_lead;
    dlc::JumpRequest request;
    request.target = ctx.catalogue.get(motion).default_target;
    const dlc::Plan plan = plan_for(motion, request);
    REQUIRE(plan.feasible);  // a playable plan: the robot side verifies it
    CHECK(plan.liftoff_lead == lead);
    const json doc = dlc::plan_to_json(ctx.model, plan, dt);
    CHECK(doc.at("controller").at("liftoff_lead_s").get<double>() == lead);
    dlc::v1::PlanResponse response;
    dlc::server::encode_plan(ctx.model, plan, dt, &response);
    response.set_schema_version(1);
    response.set_status(dlc::v1::STATUS_OK);
    dlc::robot::JointTrajectory played;
    const std::string err = dlc::client::verify_response(response, &played);
    INFO(err);
    REQUIRE(err.empty());
    CHECK(played.liftoff_lead_s == lead);
    CHECK(dlc::client::response_to_plan_json(response).at("controller").at("liftoff_lead_s") ==
          lead);
  }
  // The catalogue gives the long forward jumps a lead and the flips none.
  CHECK(ctx.catalogue.get("window_jump").liftoff_lead > 0);
  CHECK(ctx.catalogue.get("backflip").liftoff_lead == 0);
}

TEST_CASE("The landing mode and the stand pose reach the robot through the plan file and the wire",
          "[planner]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const double dt = 1.0 / ctx.model.control_rate_hz;
  using dlc::robot::LandingMode;
  for (const auto& [motion, mode] : {std::pair{"two_leg_jump", LandingMode::rear_pair},
                                     std::pair{"front_jump", LandingMode::four_feet}}) {
    INFO(motion);
    dlc::JumpRequest request;
    request.target = ctx.catalogue.get(motion).default_target;
    const dlc::Plan plan = plan_for(motion, request);
    REQUIRE(plan.feasible);
    const json doc = dlc::plan_to_json(ctx.model, plan, dt);
    CHECK(doc.at("controller").at("landing_mode") == dlc::types::to_string(mode));
    CHECK(doc.at("robot").at("stand_joints").at(1).get<double>() == ctx.model.stand_joints.y());
    // The robot's loader reads both from the file ...
    dlc_test::TempDir dir("landing_mode");
    const std::string path = dir.file("plan.json");
    dlc_test::write_text(path, doc.dump());
    dlc::robot::JointTrajectory from_file;
    REQUIRE(dlc::robot::load_plan_file(path, &from_file).empty());
    CHECK(from_file.landing_mode == mode);
    REQUIRE(from_file.robot.has_stand_joints);
    for (int k = 0; k < 3; ++k) CHECK(from_file.robot.stand_joints[k] == ctx.model.stand_joints[k]);
    // ... and the client from the wire, and writes them to the plan file it saves.
    dlc::v1::PlanResponse response;
    dlc::server::encode_plan(ctx.model, plan, dt, &response);
    response.set_schema_version(1);
    response.set_status(dlc::v1::STATUS_OK);
    dlc::robot::JointTrajectory played;
    REQUIRE(dlc::client::verify_response(response, &played).empty());
    CHECK(played.landing_mode == mode);
    REQUIRE(played.robot.has_stand_joints);
    CHECK(played.robot.stand_joints[2] == ctx.model.stand_joints.z());
    const json saved = dlc::client::response_to_plan_json(response);
    CHECK(saved.at("controller").at("landing_mode") == dlc::types::to_string(mode));
    CHECK(saved.at("robot").at("stand_joints").size() == 3);
  }
}

TEST_CASE("An older server's response without landing mode and stand pose still plays",
          "[planner]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  dlc::JumpRequest request;
  request.target = ctx.catalogue.get("front_jump").default_target;
  const dlc::Plan plan = plan_for("front_jump", request);
  REQUIRE(plan.feasible);
  dlc::v1::PlanResponse response;
  dlc::server::encode_plan(ctx.model, plan, 1.0 / ctx.model.control_rate_hz, &response);
  response.set_schema_version(1);
  response.set_status(dlc::v1::STATUS_OK);
  response.mutable_controller()->clear_landing_mode();
  response.mutable_robot()->clear_stand_joints();
  dlc::robot::JointTrajectory played;
  REQUIRE(dlc::client::verify_response(response, &played).empty());
  CHECK(played.landing_mode == dlc::robot::LandingMode::unspecified);
  CHECK_FALSE(played.robot.has_stand_joints);
  const json saved = dlc::client::response_to_plan_json(response);
  CHECK_FALSE(saved.at("controller").contains("landing_mode"));
  CHECK_FALSE(saved.at("robot").contains("stand_joints"));
}
