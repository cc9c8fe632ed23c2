// The one plan file reader (dlc::robot::load_plan_file of a PlanFile) reads back what the one
// writer (dlc::types::plan_file_json) wrote; the robot's trajectory loader reads only the
// trajectory.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <string>

#include "dlc/plan_file.hpp"
#include "dlc_robot/plan_file.hpp"
#include "test_support.hpp"

namespace {

using Catch::Contains;
using json = nlohmann::ordered_json;

std::string written(const dlc_test::TempDir& dir, const std::string& name, const json& doc) {
  std::string path = dir.file(name);
  dlc_test::write_text(path, doc.dump(1) + "\n");
  return path;
}

}  // namespace

TEST_CASE("load_plan_file reads a plan file's target, robot, phases, start and terrain",
          "[robot][plan_file]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  const dlc::Plan& plan = dlc_test::default_plan("desk_jump");
  const double dt = 1.0 / ctx.model.control_rate_hz;
  const dlc::types::PlanDocument doc = dlc::plan_document(ctx.model, plan, dt);
  dlc_test::TempDir dir("plan_reader");
  const std::string path = written(dir, "desk.json", dlc::types::plan_file_json(doc));

  dlc::robot::PlanFile file;
  REQUIRE(dlc::robot::load_plan_file(path, &file) == "");
  CHECK(file.plan2);
  CHECK(file.trajectory.motion == "desk_jump");
  CHECK(file.trajectory.samples.size() == doc.samples.size());
  CHECK(file.trajectory.robot.torque_limit[4] == doc.robot.torque_limits[1]);
  CHECK(file.trajectory.robot.stand_joints == *doc.robot.stand_joints);
  CHECK(file.trajectory.landing_mode == plan.landing_mode);
  REQUIRE(file.target);
  CHECK(file.target->x == plan.target.x);
  CHECK(file.target->z == plan.target.z);
  CHECK(file.target->pitch == plan.target.pitch);
  CHECK(file.target->apex == plan.target.apex);
  CHECK(file.robot_name == ctx.model.name);
  REQUIRE(file.phases);
  REQUIRE(file.phases->size() == 3);
  CHECK((*file.phases)[2].name == "flight");
  CHECK(file.takeoff_time() == doc.phases[2].start);
  CHECK((*file.phases)[0].contact == doc.phases[0].contact);
  REQUIRE(file.start);
  CHECK(file.start->pos == doc.samples[0].base_pos);
  CHECK(file.start->rpy == doc.samples[0].base_rpy);
  REQUIRE(file.start->feet);
  CHECK((*file.start->feet)[3] == doc.samples[0].foot_pos[3]);
  REQUIRE(file.has_whole_body.size() == doc.samples.size());
  REQUIRE(file.has_whole_body[100]);
  CHECK(file.trajectory.samples[100].com_pos == doc.samples[100].com_pos);
  CHECK(file.trajectory.samples[100].com_vel == doc.samples[100].com_vel);
  CHECK(file.trajectory.samples[100].h_ang == doc.samples[100].h_ang);
  REQUIRE(file.terrain);
  REQUIRE(doc.terrain);
  CHECK(file.terrain->ground_land == doc.terrain->ground_land);
  CHECK(file.terrain->edge == doc.terrain->edge);
  CHECK(file.terrain->heading == doc.terrain->heading);
  CHECK(file.terrain->obstacles.size() == doc.terrain->obstacles.size());

  // The trajectory is the one load_plan_file of a JointTrajectory reads.
  dlc::robot::JointTrajectory tr;
  REQUIRE(dlc::robot::load_plan_file(path, &tr) == "");
  REQUIRE(tr.samples.size() == file.trajectory.samples.size());
  CHECK(tr.samples[50].q == file.trajectory.samples[50].q);
  CHECK(tr.robot.geometry.thigh == file.trajectory.robot.geometry.thigh);
}

TEST_CASE("The trajectory loader reads only the trajectory, the plan file reader the rest too",
          "[robot][plan_file]") {
  const dlc::PlannerContext& ctx = dlc_test::context();
  json doc = dlc::plan_to_json(ctx.model, dlc_test::default_plan("vertical_jump"),
                               1.0 / ctx.model.control_rate_hz);
  dlc_test::TempDir dir("plan_reader_rest");
  struct Case {
    const char* what;
    void (*edit)(json&);
    const char* mentions;
  };
  const Case cases[] = {
      {"a terrain with an unknown key", [](json& d) { d["terrain"]["ground_lnd"] = 0.3; },
       "ground_lnd"},
      {"an unordered obstacle",
       [](json& d) {
         d["terrain"]["obstacles"] = {{{"u", {0.3, 0.2}}, {"z", {0.0, 0.5}}}};
       },
       "terrain.obstacles[0].u"},
      {"a target without pitch", [](json& d) { d["target"].erase("pitch"); }, "target.pitch"},
      {"a robot name that is a number", [](json& d) { d["robot"]["name"] = 3; }, "robot.name"},
      {"a flight phase without its start", [](json& d) { d["phases"][2].erase("start"); },
       "phases[2].start"},
      {"no trunk position in the first sample",
       [](json& d) {
         for (json& s : d["samples"]) s.erase("base_pos");
       },
       "samples[0].base_pos"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    json bad = doc;
    c.edit(bad);
    const std::string path = written(dir, "bad.json", bad);
    dlc::robot::PlanFile file;
    file.trajectory.motion = "untouched";
    const std::string err = dlc::robot::load_plan_file(path, &file);
    CHECK_THAT(err, Contains(path) && Contains(c.mentions));
    CHECK(file.trajectory.motion == "untouched");
    dlc::robot::JointTrajectory tr;
    CHECK(dlc::robot::load_plan_file(path, &tr) == "");
  }

  // Whole-robot channels are read where a sample has them: a damaged sample is only absent.
  doc["samples"][7].erase("h_ang");
  doc["samples"][8]["com_vel"] = {1.0, 2.0};
  dlc::robot::PlanFile file;
  REQUIRE(dlc::robot::load_plan_file(written(dir, "partial.json", doc), &file) == "");
  REQUIRE(file.has_whole_body.size() == file.trajectory.samples.size());
  CHECK(file.has_whole_body[6]);
  CHECK_FALSE(file.has_whole_body[7]);
  CHECK_FALSE(file.has_whole_body[8]);
  CHECK(file.has_whole_body[9]);
}

TEST_CASE("plan_file_json writes the optional keys only when the document has them",
          "[robot][plan_file]") {
  dlc::types::PlanDocument d;
  d.motion = "m";
  d.robot.stand_joints = std::array<double, 3>{0.0, -0.8, 1.6};
  d.robot.links = dlc::types::PlanLinks{};
  json j = dlc::types::plan_file_json(d);
  CHECK_FALSE(j.contains("terrain"));
  CHECK_FALSE(j["robot"].contains("name"));
  CHECK_FALSE(j["controller"].contains("landing_mode"));
  CHECK(j["violated_group"].is_null());
  CHECK(j["stats"]["library_entry"].is_null());
  CHECK(j["target"]["apex"].is_null());
  // The robot's keys in the file's order: the planner's stand pose before the links, the
  // client's (the wire gained it later) after them.
  auto position = [](const json& robot, const std::string& key) {
    int i = 0;
    for (const auto& item : robot.items()) {
      if (item.key() == key) return i;
      ++i;
    }
    return -1;
  };
  CHECK(position(j["robot"], "stand_joints") < position(j["robot"], "links"));
  d.robot.stand_joints_after_links = true;
  d.robot.name = "mini_cheetah";
  d.terrain.emplace();
  d.landing_mode = dlc::types::LandingMode::rear_pair;
  j = dlc::types::plan_file_json(d);
  CHECK(position(j["robot"], "stand_joints") > position(j["robot"], "links"));
  CHECK(position(j["robot"], "name") == 0);
  CHECK(j["terrain"]["edge"].is_null());
  CHECK(j["controller"]["landing_mode"] == "rear_pair");
}
