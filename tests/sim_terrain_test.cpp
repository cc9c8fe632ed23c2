// The simulator on terrain: the scene built from a plan's "terrain" key, contacts with desks,
// platforms and obstacles, and the verdict of a jump among them.
#ifdef DLC_HAVE_SIM
#include <catch2/catch.hpp>
#include <cmath>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "dlc/plan_file.hpp"
#include "dlc_sim/jump_run.hpp"
#include "dlc_sim/mujoco_robot.hpp"
#include "dlc_sim/obstacle_clearance.hpp"
#include "dlc_sim/terrain_scene.hpp"
#include "test_support.hpp"

namespace {

using json = nlohmann::ordered_json;
using dlc::sim::Terrain;

// A short flat vertical jump, planned once per test process.
const json& vertical_plan() {
  static const json doc = [] {
    const dlc::PlannerContext& ctx = dlc_test::context();
    dlc::Target target = ctx.catalogue.get("vertical_jump").default_target;
    target.apex = 0.45;
    dlc::PlannerParameters params;
    params.seed = 1;
    const dlc::Plan plan = dlc::plan_jump(ctx, "vertical_jump", target, params, &dlc_test::pool());
    REQUIRE(plan.feasible);
    return dlc::plan_to_json(ctx.model, plan, 0.002);
  }();
  return doc;
}

json flat_terrain() {
  return json{{"plane", "sagittal"},       {"direction", {1.0, 0.0}}, {"heading", 0.0},
              {"ground_start", 0.0},       {"ground_land", 0.0},      {"edge", nullptr},
              {"obstacles", json::array()}};
}

json obstacle(double u0, double u1, double z0, double z1) {
  return json{{"u", {u0, u1}}, {"z", {z0, z1}}};
}

// The plan with a terrain, its world z values raised by dz, written to dir.
std::string plan_with_terrain(const dlc_test::TempDir& dir, const std::string& name,
                              const json& terrain, double dz = 0) {
  json plan = vertical_plan();
  plan["terrain"] = terrain;
  for (auto& s : plan["samples"]) {
    s["base_pos"][2] = s["base_pos"][2].get<double>() + dz;
    s["com_pos"][2] = s["com_pos"][2].get<double>() + dz;
    for (auto& f : s["foot_pos"]) f[2] = f[2].get<double>() + dz;
  }
  plan["target"]["z"] = plan["target"]["z"].get<double>() + dz;
  std::string path = dir.file(name + ".json");
  dlc::write_json_file(path, plan);
  return path;
}

struct Scene {
  explicit Scene(const Terrain& t)
      : model(dlc::sim::load_scene_from_string(
                  dlc::sim::terrain_scene_xml(t, dlc::sim::default_robot_model_path())),
              mj_deleteModel),
        data(mj_makeData(model.get()), mj_deleteData) {
    mj_forward(model.get(), data.get());
  }
  int geom(const std::string& name) const {
    return mj_name2id(model.get(), mjOBJ_GEOM, name.c_str());
  }
  std::array<double, 3> pos(int g) const {
    return {data->geom_xpos[3 * g], data->geom_xpos[3 * g + 1], data->geom_xpos[3 * g + 2]};
  }
  std::array<double, 3> size(int g) const {
    return {model->geom_size[3 * g], model->geom_size[3 * g + 1], model->geom_size[3 * g + 2]};
  }
  // The geom's x axis in the world (first column of the row-major rotation matrix).
  std::array<double, 2> x_axis(int g) const {
    return {data->geom_xmat[9 * g], data->geom_xmat[9 * g + 3]};
  }
  std::unique_ptr<mjModel, void (*)(mjModel*)> model;
  std::unique_ptr<mjData, void (*)(mjData*)> data;
};

// The robot in the plan's start pose, moved by (dx, dy) and raised so the feet stand dz higher.
void place_start_pose(dlc::sim::MujocoRobot& robot, double dx, double dy, double dz) {
  const json& s0 = vertical_plan()["samples"][0];
  std::array<double, 3> pos{}, rpy{};
  dlc::robot::Joints q{};
  for (int k = 0; k < 3; ++k) {
    pos[k] = s0["base_pos"][k].get<double>();
    rpy[k] = s0["base_rpy"][k].get<double>();
  }
  for (int i = 0; i < 12; ++i) q[i] = s0["q"][i].get<double>();
  pos[0] += dx;
  pos[1] += dy;
  pos[2] += dz - 0.001;  // 1 mm into the ground, so the contacts exist
  robot.set_state(pos, rpy, q);
}

}  // namespace

TEST_CASE("the terrain scene puts the desk and the obstacles where the terrain says", "[sim]") {
  json j = flat_terrain();
  const double heading = 0.6;
  j["direction"] = {std::cos(heading), std::sin(heading)};
  j["heading"] = heading;
  j["ground_land"] = 0.3;
  j["edge"] = 0.45;
  j["obstacles"] = {obstacle(0.2, 0.3, 0.55, 1.2), obstacle(0.2, 0.3, -0.1, 0.25)};
  const Terrain t = dlc::sim::parse_terrain(j);
  const Scene scene(t);
  const double r = dlc::sim::kFootRadius, e[2] = {std::cos(heading), std::sin(heading)};

  const int floor = scene.geom("floor");
  REQUIRE(floor >= 0);
  CHECK(scene.pos(floor)[2] == Approx(-r));
  CHECK(scene.geom("platform") < 0);  // the start is the lower ground: no platform

  const int desk = scene.geom("desk");
  REQUIRE(desk >= 0);
  // From the edge on along e_u, from the floor up to one foot radius below ground_land.
  const auto dp = scene.pos(desk);
  const auto ds = scene.size(desk);
  const double desk_u = dp[0] * e[0] + dp[1] * e[1];
  CHECK(desk_u - ds[0] == Approx(0.45).margin(1e-9));
  CHECK(dp[2] + ds[2] == Approx(0.3 - r).margin(1e-9));
  CHECK(dp[2] - ds[2] == Approx(-r).margin(1e-9));
  CHECK(dp[0] * -e[1] + dp[1] * e[0] == Approx(0).margin(1e-9));  // centred on the jump plane
  CHECK(scene.x_axis(desk)[0] == Approx(e[0]));
  CHECK(scene.x_axis(desk)[1] == Approx(e[1]));

  const double expected[2][4] = {{0.2, 0.3, 0.55, 1.2}, {0.2, 0.3, -0.1, 0.25}};
  for (int i = 0; i < 2; ++i) {
    const int g = scene.geom("obstacle_" + std::to_string(i));
    REQUIRE(g >= 0);
    const auto p = scene.pos(g);
    const auto s = scene.size(g);
    const double u = p[0] * e[0] + p[1] * e[1];
    CHECK(u - s[0] == Approx(expected[i][0]).margin(1e-9));
    CHECK(u + s[0] == Approx(expected[i][1]).margin(1e-9));
    CHECK(p[2] - s[2] == Approx(expected[i][2]).margin(1e-9));
    CHECK(p[2] + s[2] == Approx(expected[i][3]).margin(1e-9));
    CHECK(s[1] == Approx(dlc::sim::kObstacleHalfWidth));  // a wall across the plane
    CHECK(scene.x_axis(g)[0] == Approx(e[0]));
    CHECK(scene.x_axis(g)[1] == Approx(e[1]));
  }
  // Distinct colours for the desk and the two obstacles.
  const int geoms[3] = {desk, scene.geom("obstacle_0"), scene.geom("obstacle_1")};
  for (int a = 0; a < 3; ++a)
    for (int b = a + 1; b < 3; ++b) {
      bool same = true;
      for (int k = 0; k < 4; ++k)
        same &=
            scene.model->geom_rgba[4 * geoms[a] + k] == scene.model->geom_rgba[4 * geoms[b] + k];
      CHECK_FALSE(same);
    }
}

TEST_CASE("the terrain scene puts a platform under the start and a raised flat floor", "[sim]") {
  const double r = dlc::sim::kFootRadius;
  {
    json j = flat_terrain();
    j["ground_start"] = 0.3;
    j["edge"] = 0.25;
    const Scene scene(dlc::sim::parse_terrain(j));
    CHECK(scene.geom("desk") < 0);
    CHECK(scene.pos(scene.geom("floor"))[2] == Approx(-r));  // the lower ground
    const int platform = scene.geom("platform");
    REQUIRE(platform >= 0);
    const auto p = scene.pos(platform);
    const auto s = scene.size(platform);
    CHECK(p[0] + s[0] == Approx(0.25));  // ends at the edge
    CHECK(p[0] - s[0] < -0.5);           // and reaches well behind the start
    CHECK(p[2] + s[2] == Approx(0.3 - r));
    CHECK(p[2] - s[2] == Approx(-r));
    // The start pose raised by ground_start stands on the platform top.
    dlc::sim::MujocoRobot robot(dlc::sim::load_scene_from_string(dlc::sim::terrain_scene_xml(
        dlc::sim::parse_terrain(j), dlc::sim::default_robot_model_path())));
    place_start_pose(robot, 0, 0, 0.3);
    CHECK(robot.feet_on_surface(0.3) == 4);
    CHECK_FALSE(robot.contacts().body_on_terrain);
  }
  {
    json j = flat_terrain();
    j["ground_start"] = j["ground_land"] = 0.2;
    const Scene scene(dlc::sim::parse_terrain(j));
    CHECK(scene.pos(scene.geom("floor"))[2] == Approx(0.2 - r));
    CHECK(scene.geom("desk") < 0);
    CHECK(scene.geom("platform") < 0);
    CHECK(scene.geom("obstacle_0") < 0);
  }
}

TEST_CASE("feet on the desk top, on the floor and obstacle contacts are told apart", "[sim]") {
  json j = flat_terrain();
  j["ground_land"] = 0.3;
  j["edge"] = 1.0;  // a desk beyond the landing spot of a vertical jump
  // A low sill behind the start and a tall wall further back.
  j["obstacles"] = {obstacle(-0.5, -0.45, -0.1, 0.1), obstacle(-0.99, -0.96, 0.0, 1.0)};
  const Terrain t = dlc::sim::parse_terrain(j);
  const auto xml = dlc::sim::terrain_scene_xml(t, dlc::sim::default_robot_model_path());

  {  // standing on the floor at the start
    dlc::sim::MujocoRobot robot(dlc::sim::load_scene_from_string(xml));
    place_start_pose(robot, 0, 0, 0);
    const dlc::sim::ContactState c = robot.contacts();
    CHECK(c.feet_on_ground == 4);
    CHECK_FALSE(c.body_on_terrain);
    CHECK_FALSE(c.obstacle_contact());
    CHECK(robot.feet_on_surface(0.0) == 4);
    CHECK(robot.feet_on_surface(0.3) == 0);
  }
  {  // standing on the desk top
    dlc::sim::MujocoRobot robot(dlc::sim::load_scene_from_string(xml));
    place_start_pose(robot, 1.5, 0, 0.3);
    const dlc::sim::ContactState c = robot.contacts();
    CHECK(c.feet_on_ground == 4);
    CHECK_FALSE(c.body_on_terrain);
    CHECK(robot.feet_on_surface(0.3) == 4);
    CHECK(robot.feet_on_surface(0.0) == 0);
  }
  {  // the trunk inside the wall: a body contact with the obstacle, which is also terrain
    dlc::sim::MujocoRobot robot(dlc::sim::load_scene_from_string(xml));
    place_start_pose(robot, -0.975, 0, 0);  // the legs stand either side of the wall
    const dlc::sim::ContactState c = robot.contacts();
    INFO(c.part);
    CHECK(c.obstacle_body);
    CHECK_FALSE(c.obstacle_leg);
    CHECK(c.body_on_terrain);
    CHECK(c.obstacle == "obstacle_1");
    CHECK(c.part == "body");
  }
  {  // only the hind feet stand in the sill
    dlc::sim::MujocoRobot robot(dlc::sim::load_scene_from_string(xml));
    const double hind_x = vertical_plan()["samples"][0]["foot_pos"][2][0].get<double>();
    place_start_pose(robot, -0.475 - hind_x, 0, 0);
    const dlc::sim::ContactState c = robot.contacts();
    CHECK(c.obstacle_leg);
    CHECK_FALSE(c.obstacle_body);
    CHECK_FALSE(c.body_on_terrain);
    CHECK(c.obstacle == "obstacle_0");
    CHECK((c.part == "HR leg" || c.part == "HL leg"));
  }
}

TEST_CASE("the measured obstacle clearance is the distance from the robot's geoms", "[sim]") {
  // The standing robot (trunk origin at x 0, its box top at z + 0.05 m): a wall ahead, a bar over
  // the trunk. Moving an obstacle by 10 cm moves the clearance by 10 cm; each is measured from
  // the part that is nearest.
  auto measure = [](const std::vector<json>& obstacles) {
    json j = flat_terrain();
    j["obstacles"] = obstacles;
    const Terrain t = dlc::sim::parse_terrain(j);
    dlc::sim::MujocoRobot robot(dlc::sim::load_scene_from_string(
        dlc::sim::terrain_scene_xml(t, dlc::sim::default_robot_model_path())));
    place_start_pose(robot, 0, 0, 0);
    const dlc::sim::ObstacleClearance c =
        dlc::sim::obstacle_clearance(robot.model(), robot.data(), t);
    return std::make_pair(c, c.geom >= 0 ? robot.part_of_geom(c.geom) : std::string());
  };
  const double top = vertical_plan()["samples"][0]["base_pos"][2].get<double>() + 0.05 - 0.001;
  const auto [bar, bar_part] = measure({obstacle(-0.1, 0.1, top + 0.07, 1.0)});
  CHECK(bar.distance == Approx(0.07).margin(1e-6));
  CHECK(bar_part == "body");
  CHECK(bar.obstacle == 0);
  const auto [near, near_part] = measure({obstacle(0.5, 0.55, -0.1, 1.0)});
  const auto [far, far_part] = measure({obstacle(0.6, 0.65, -0.1, 1.0)});
  CHECK(far.distance - near.distance == Approx(0.1).margin(1e-9));
  // The front-most geom: the front abad motors (cylinders 3 cm either side of the hips at x 0.19).
  CHECK(near.distance == Approx(0.5 - 0.22).margin(1e-3));
  CHECK((near_part == "FR leg" || near_part == "FL leg"));
  // Nothing to measure without obstacles; a robot geom inside one is at distance ≤ 0.
  CHECK(std::isinf(measure({}).first.distance));
  CHECK(measure({obstacle(-0.05, 0.05, 0.0, 1.0)}).first.distance <= 0);
}

TEST_CASE("a vertical jump next to a far-away obstacle lands, one under a ceiling does not",
          "[sim]") {
  dlc_test::TempDir dir("sim_terrain");
  {
    json t = flat_terrain();
    t["obstacles"] = {obstacle(1.5, 1.7, 0.0, 0.5)};
    const std::string path = plan_with_terrain(dir, "far", t);
    dlc::sim::RunOptions opt;
    opt.scene_out = dir.file("far_scene.xml");
    const dlc::sim::SimResult r = dlc::sim::run_plan_file(path, opt);
    INFO(r.verdict);
    CHECK(r.landed);
    CHECK_FALSE(r.obstacle_contact);
    CHECK_FALSE(r.body_touched_ground);
    CHECK(r.landing_error < 0.1);
    CHECK(r.feet_on_landing_ground > 0);
    const json result = dlc::sim::to_json(r);
    CHECK(result["obstacle_contact"] == false);
    CHECK(result["obstacle_clearance"]["m"].get<double>() > 1.0);  // the obstacle 1.5 m ahead
    CHECK(result["obstacle_clearance"]["obstacle"] == "obstacle_0");
    CHECK(result["terrain"]["obstacles"].size() == 1);
    CHECK(result["scene"] == opt.scene_out);
    // The written scene loads again on its own (the robot include is relative to it).
    dlc::sim::RunOptions again;
    again.scene = opt.scene_out;
    CHECK(dlc::sim::run_plan_file(path, again).landed);
  }
  {
    json t = flat_terrain();
    // A ceiling 5 cm above the standing trunk's top (CoM 0.28 m + 0.05 m), the apex is 0.45 m.
    t["obstacles"] = {obstacle(-0.4, 0.4, 0.38, 0.6)};
    const std::string path = plan_with_terrain(dir, "ceiling", t);
    const dlc::sim::SimResult r = dlc::sim::run_plan_file(path, {});
    INFO(r.verdict);
    CHECK_FALSE(r.landed);
    CHECK(r.obstacle_contact);
    CHECK(r.obstacle_body_contact);
    CHECK(r.obstacle_hit == "obstacle_0");
    CHECK_THAT(r.verdict, Catch::Contains("obstacle_0"));
    CHECK(dlc::sim::to_json(r)["obstacle_contact"] == true);
  }
}

TEST_CASE("a jump from raised ground stands on ground_start and lands on it", "[sim]") {
  dlc_test::TempDir dir("sim_terrain");
  json t = flat_terrain();
  t["ground_start"] = t["ground_land"] = 0.2;
  const std::string path = plan_with_terrain(dir, "raised", t, 0.2);
  const dlc::sim::SimResult r = dlc::sim::run_plan_file(path, {});
  INFO(r.verdict);
  CHECK(r.landed);
  REQUIRE_FALSE(r.trajectory.empty());
  const double start_z = vertical_plan()["samples"][0]["base_pos"][2].get<double>() + 0.2;
  CHECK(r.trajectory.front().base_pos[2] == Approx(start_z).margin(0.005));
  // Standing still until the push: the robot rests on the raised floor, it does not drop.
  for (const auto& p : r.trajectory)
    if (p.t < 0.2) CHECK(p.base_pos[2] == Approx(start_z).margin(0.02));
  CHECK(std::abs(r.landing_error_z) < 0.1);
  CHECK(r.feet_on_landing_ground > 0);

  // The same plan without the z shift does not stand on ground_start: bad input.
  const std::string unshifted = plan_with_terrain(dir, "unshifted", t);
  CHECK_THROWS_AS(dlc::sim::run_plan_file(unshifted, {}), dlc::sim::BadPlanFile);
  CHECK_THROWS_WITH(dlc::sim::run_plan_file(unshifted, {}), Catch::Contains("ground_start"));
}

TEST_CASE("a landing beside the desk is not a landing on it", "[sim]") {
  dlc_test::TempDir dir("sim_terrain");
  json t = flat_terrain();
  t["ground_land"] = 0.3;
  t["edge"] = 1.0;  // the plan lands at x = 0, short of the desk
  const dlc::sim::SimResult r = dlc::sim::run_plan_file(plan_with_terrain(dir, "desk", t), {});
  CHECK_FALSE(r.landed);
  CHECK(r.feet_on_landing_ground == 0);
  CHECK_FALSE(r.obstacle_contact);
  CHECK_THAT(r.verdict, Catch::Contains("desk top"));
}

TEST_CASE("a terrain with a bad field is bad input", "[sim]") {
  auto rejected = [](const json& j, const std::string& field) {
    INFO(j.dump());
    CHECK_THROWS_AS(dlc::sim::parse_terrain(j), dlc::sim::BadTerrain);
    CHECK_THROWS_WITH(dlc::sim::parse_terrain(j), Catch::Contains(field));
  };
  CHECK_NOTHROW(dlc::sim::parse_terrain(flat_terrain()));
  json j = flat_terrain();
  j["direction"] = {1.0, 1.0};
  rejected(j, "terrain.direction");
  j = flat_terrain();
  j["heading"] = 0.5;  // does not match direction [1, 0]
  rejected(j, "terrain.heading");
  j = flat_terrain();
  j["ground_land"] = std::numeric_limits<double>::quiet_NaN();
  rejected(j, "terrain.ground_land");
  j = flat_terrain();
  j["ground_start"] = "0.2";
  rejected(j, "terrain.ground_start");
  j = flat_terrain();
  j["ground_land"] = 0.3;  // grounds differ, edge null
  rejected(j, "terrain.edge");
  j = flat_terrain();
  j["obstacles"] = {obstacle(0.3, 0.2, 0.0, 0.5)};
  rejected(j, "terrain.obstacles[0].u");
  j = flat_terrain();
  j["obstacles"] = {obstacle(0.2, 0.3, 0.0, 0.5), json{{"u", {0.2, 0.3}}}};
  rejected(j, "terrain.obstacles[1].z");
  j = flat_terrain();
  j["plane"] = "diagonal";
  rejected(j, "terrain.plane");
  j = flat_terrain();
  j["ground_lnd"] = 0.3;
  rejected(j, "ground_lnd");

  // Through a plan file: run_plan_file and dlc_sim call it bad input and name the field.
  dlc_test::TempDir dir("sim_terrain");
  j = flat_terrain();
  j["obstacles"] = {obstacle(0.2, 0.3, 0.5, 0.4)};
  const std::string path = plan_with_terrain(dir, "bad", j);
  CHECK_THROWS_AS(dlc::sim::run_plan_file(path, {}), dlc::sim::BadPlanFile);
  CHECK_THROWS_WITH(dlc::sim::run_plan_file(path, {}), Catch::Contains("terrain.obstacles[0].z"));
  const dlc_test::ToolRun run = dlc_test::run_tool(dir, "dlc_sim", "run '" + path + "'");
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Catch::Contains("terrain.obstacles[0].z"));
}
#endif
