// The robot is chosen by configuration, not code: the catalogue's `robot` key names the robot
// description, its C-space tables and its simulator model. A second robot is a data directory
// with those files, planned and simulated by the unchanged programs.
#include <catch2/catch.hpp>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>

#include "dlc/planner.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

// A copy of the shipped data without the library (it was made for the Mini Cheetah), whose
// catalogue names `robot`.
void copy_data_for_robot(const fs::path& to, const std::string& robot) {
  const fs::path from = dlc::default_data_dir();
  fs::create_directories(to / "robots");
  fs::create_directories(to / "sim");
  fs::copy(from / "robots", to / "robots", fs::copy_options::recursive);
  const std::string catalogue = dlc_test::read_text((from / "motions.yaml").string());
  dlc_test::write_text((to / "motions.yaml").string(),
                       std::regex_replace(catalogue, std::regex("\nrobot: mini_cheetah\n"),
                                          "\nrobot: " + robot + "\n"));
}

}  // namespace

TEST_CASE("The catalogue's robot key chooses the robot files", "[cli]") {
  dlc_test::TempDir dir("robot_selection");
  const fs::path data = dir.path() / "data";

  SECTION("a robot without a description is refused naming the file") {
    copy_data_for_robot(data, "no_such_robot");
    REQUIRE_THROWS_WITH(dlc::PlannerContext::load(data.string()),
                        Catch::Contains("robots/no_such_robot.yaml"));
  }
  SECTION("a description whose name is another robot's is refused") {
    copy_data_for_robot(data, "other_cheetah");
    fs::copy_file(data / "robots" / "mini_cheetah.yaml", data / "robots" / "other_cheetah.yaml");
    REQUIRE_THROWS_WITH(dlc::PlannerContext::load(data.string()),
                        Catch::Contains("other_cheetah") && Catch::Contains("mini_cheetah"));
  }
  SECTION("a name that is not a plain file name is refused") {
    copy_data_for_robot(data, "../robots/mini_cheetah");
    REQUIRE_THROWS_WITH(dlc::PlannerContext::load(data.string()), Catch::Contains("'robot'"));
  }
  SECTION("a second robot plans and simulates through the unchanged programs") {
    copy_data_for_robot(data, "heavy_cheetah");
    // The Mini Cheetah with a 0.4 kg heavier trunk (a payload), under its own name.
    std::string yaml = dlc_test::read_text((data / "robots" / "mini_cheetah.yaml").string());
    yaml = std::regex_replace(yaml, std::regex("\nname: mini_cheetah"), "\nname: heavy_cheetah");
    yaml = std::regex_replace(yaml, std::regex("trunk:\n    mass: 3.3 "), "trunk:\n    mass: 3.7 ");
    const std::string robot_file = (data / "robots" / "heavy_cheetah.yaml").string();
    dlc_test::write_text(robot_file, yaml);
    const std::string env = "DLC_DATA_DIR='" + data.string() + "' ";
    auto run = [&](const std::string& tool, const std::string& args) {
      return dlc_test::run_tool(dir, tool, args);
    };
    // Its C-space tables and simulator model, made by the tools from its description.
    const dlc_test::ToolRun cspace =
        run("dlc_cspace", "--robot '" + robot_file + "' --out '" +
                              (data / "cspace" / "heavy_cheetah").string() + "'");
    INFO(cspace.err);
    REQUIRE(cspace.exit_code == 0);
    const dlc_test::ToolRun mjcf =
        run("dlc_model", "--robot '" + robot_file + "' mjcf --out '" +
                             (data / "sim" / "heavy_cheetah.xml").string() + "'");
    INFO(mjcf.err);
    REQUIRE(mjcf.exit_code == 0);

    const dlc::PlannerContext ctx = dlc::PlannerContext::load(data.string());
    CHECK(ctx.model.name == "heavy_cheetah");
    CHECK(ctx.model.mass == Approx(dlc_test::context().model.mass + 0.4));

    const std::string plan = dir.file("vertical.json");
    const dlc_test::ToolRun planned = run(
        "dlc_plan", "--data-dir '" + data.string() +
                        "' --no-library --motion vertical_jump --apex 0.45 --out '" + plan + "'");
    INFO(planned.out << planned.err);
    REQUIRE(planned.exit_code == 0);
    const nlohmann::json doc = nlohmann::json::parse(dlc_test::read_text(plan));
    CHECK(doc.at("robot").at("name") == "heavy_cheetah");
    CHECK(doc.at("robot").at("mass").get<double>() == Approx(ctx.model.mass));
#ifdef DLC_HAVE_SIM
    // The simulator takes the plan's robot: its model file from the data directory.
    const std::string cmd = env + "'" + DLC_BIN_DIR + "/dlc_sim' run '" + plan + "' --out '" +
                            dir.file("sim") + "' >'" + dir.file("sim.txt") + "' 2>&1";
    const int status = std::system(cmd.c_str());
    INFO(dlc_test::read_text(dir.file("sim.txt")));
    CHECK(WIFEXITED(status));
    CHECK(WEXITSTATUS(status) == 0);
    CHECK_THAT(dlc_test::read_text(dir.file("sim.txt")), Catch::Contains("landed"));
    // A plan naming a robot without a simulator model is bad input.
    nlohmann::json other = doc;
    other["robot"]["name"] = "nameless";
    const std::string other_plan = dir.file("nameless.json");
    dlc_test::write_text(other_plan, other.dump());
    const std::string cmd2 = env + "'" + DLC_BIN_DIR + "/dlc_sim' run '" + other_plan + "' >'" +
                             dir.file("sim2.txt") + "' 2>&1";
    const int status2 = std::system(cmd2.c_str());
    INFO(dlc_test::read_text(dir.file("sim2.txt")));
    CHECK(WEXITSTATUS(status2) == 2);
    CHECK_THAT(dlc_test::read_text(dir.file("sim2.txt")), Catch::Contains("sim/nameless.xml"));
#endif
  }
}
