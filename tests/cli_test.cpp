// dlc_plan's command-line contract: exit 2 with a message on stderr for invalid input, 0 for a
// feasible plan with the plan file written, 3 for a best-effort plan, consistent with the file.
#include <algorithm>
#include <catch2/catch.hpp>
#include <cctype>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {
using Catch::Matchers::Contains;

struct BadInput {
  const char* what;
  std::string args;
  std::vector<std::string> mentions;  // stderr must name the problem: one of these, any case
};

bool mentions_any(const std::string& text, const std::vector<std::string>& words) {
  std::string lower = text;
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  for (std::string w : words) {
    std::transform(w.begin(), w.end(), w.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    if (lower.find(w) != std::string::npos) return true;
  }
  return false;
}
}  // namespace

TEST_CASE("dlc_plan rejects invalid input with exit code 2 and a message", "[cli]") {
  dlc_test::TempDir dir("cli_bad");
  const std::string out = dir.file("plan.json");
  const std::vector<BadInput> cases = {
      {"unknown motion", "--motion moonwalk", {"moonwalk"}},
      {"x not a number", "--motion front_jump --x nan", {"finite", "nan"}},
      {"x out of range", "--motion front_jump --x 5", {"range"}},
      {"x negative infinity", "--motion front_jump --x -inf", {"finite", "inf"}},
      {"z out of range", "--motion front_jump --z 0.05", {"range"}},
      {"x not numeric", "--motion front_jump --x abc", {"abc"}},
      {"unknown flag", "--motion front_jump --frobnicate 1", {"frobnicate"}},
      {"missing motion", "--x 0.5", {"--motion"}},
      {"apex for a motion without apex", "--motion front_jump --apex 0.6", {"apex"}},
      {"apex out of range", "--motion vertical_jump --apex 2.0", {"apex"}},
      {"a heading the feet cannot push in",
       "--motion front_jump --x 0.4 --y 0.4 --beyond-range",
       {"passes outside the FL/FR feet"}},
      {"a plane turned beyond the documented range",
       "--motion front_jump --x 0.4 --y 0.2",
       {"outside its range (at most 0.35 rad)"}},
      {"a target off the requested plane",
       "--motion front_jump --y 0.2 --heading 0",
       {"off the jump plane"}},
      {"roll in a sagittal motion", "--motion front_jump --roll 0.3", {"roll ="}},
      {"a desk without its edge", "--motion front_jump --ground-land 0.2", {"edge"}},
  };
  for (const BadInput& c : cases) {
    const dlc_test::ToolRun r = dlc_test::run_tool(dir, "dlc_plan", c.args + " --out " + out);
    INFO(c.what << ": dlc_plan " << c.args << "\nstderr: " << r.err << "\nstdout: " << r.out);
    CHECK(r.exit_code == 2);
    CHECK_FALSE(r.err.empty());
    CHECK(mentions_any(r.err, c.mentions));
    // Nothing is planned, so no plan file appears.
    CHECK_FALSE(std::filesystem::exists(out));
  }
  // A --data-dir that is no directory is a bad option; one without the data files an internal
  // error, not "invalid input".
  dlc_test::ToolRun r = dlc_test::run_tool(
      dir, "dlc_plan", "--motion front_jump --data-dir " + dir.file("no_such_dir"));
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 2);
  CHECK_THAT(r.err, Contains("no_such_dir"));
  std::filesystem::create_directories(dir.file("empty_data"));
  r = dlc_test::run_tool(dir, "dlc_plan",
                         "--motion front_jump --data-dir " + dir.file("empty_data"));
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("empty_data"));
}

TEST_CASE("dlc_plan plans the default front jump, exit 0, and writes the plan file", "[cli]") {
  dlc_test::TempDir dir("cli_ok");
  const std::string out = dir.file("front.json");
  const dlc_test::ToolRun r =
      dlc_test::run_tool(dir, "dlc_plan", "--motion front_jump --seed 1 --out " + out);
  INFO("stderr: " << r.err << "\nstdout: " << r.out);
  REQUIRE(r.exit_code == 0);
  REQUIRE(std::filesystem::exists(out));
  CHECK_FALSE(std::filesystem::exists(out + ".tmp"));
  const nlohmann::json j = nlohmann::json::parse(dlc_test::read_text(out));
  CHECK(j.at("schema") == "dlc.plan/2");
  CHECK(j.at("motion") == "front_jump");
  CHECK(j.at("feasible") == true);
  CHECK(j.at("violated_group").is_null());
  CHECK(j.at("target").at("x").get<double>() == Approx(0.6));
  CHECK(j.at("samples").size() > 100u);
  CHECK_THAT(r.out, Contains("feasible"));
}

TEST_CASE("dlc_plan exit code 3 means a best-effort plan, still written and flagged", "[cli]") {
  dlc_test::TempDir dir("cli_best_effort");
  const std::string out = dir.file("flip.json");
  // Four random candidates and no evolution are far too few for a back-flip (started cold: a
  // library entry near the target could be feasible at once).
  const dlc_test::ToolRun r = dlc_test::run_tool(
      dir, "dlc_plan",
      "--motion backflip --seed 1 --population 4 --max-generations 0 --no-library --out " + out);
  INFO("stderr: " << r.err << "\nstdout: " << r.out);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));
  REQUIRE(std::filesystem::exists(out));
  const nlohmann::json j = nlohmann::json::parse(dlc_test::read_text(out));
  CHECK(j.at("feasible").get<bool>() == (r.exit_code == 0));
  CHECK(j.at("violated_group").is_null() == (r.exit_code == 0));
  CHECK(r.exit_code == 3);
  if (r.exit_code == 3) CHECK(j.at("violated_group").is_string());
}

TEST_CASE("dlc_plan --sequence chains jumps, each from where the previous one landed", "[cli]") {
  dlc_test::TempDir dir("cli_sequence");
  const std::string seq = dir.file("seq.json"), out = dir.file("plans");
  dlc_test::write_text(seq, R"({"settle_time": 0.5, "jumps": [
      {"motion": "front_jump", "x": 0.4},
      {"motion": "desk_jump", "ground_land": 0.2, "edge": 0.35, "x": 0.6},
      {"motion": "vertical_jump", "apex": 0.75}]})");
  const dlc_test::ToolRun r =
      dlc_test::run_tool(dir, "dlc_plan", "--sequence " + seq + " --seed 2 --out " + out);
  INFO("stderr: " << r.err << "\nstdout: " << r.out);
  REQUIRE((r.exit_code == 0 || r.exit_code == 3));
  const nlohmann::json chain = nlohmann::json::parse(dlc_test::read_text(out + "/sequence.json"));
  CHECK(chain.at("schema") == "dlc.sequence/1");
  const nlohmann::json& jumps = chain.at("jumps");
  REQUIRE(jumps.size() == 3u);
  // Frames: the second jump starts 0.4 m ahead, the third 0.6 m further and 0.2 m higher.
  CHECK(jumps[1].at("world_offset")[0].get<double>() == Approx(0.4));
  CHECK(jumps[2].at("world_offset")[0].get<double>() == Approx(1.0));
  CHECK(jumps[2].at("world_offset")[2].get<double>() == Approx(0.2));
  CHECK(chain.at("end_position")[2].get<double>() == Approx(0.2));
  double previous_touchdown = -1;
  for (const nlohmann::json& jmp : jumps) {
    const nlohmann::json plan =
        nlohmann::json::parse(dlc_test::read_text(out + "/" + jmp.at("plan").get<std::string>()));
    CHECK(plan.at("schema") == "dlc.plan/2");
    CHECK(plan.at("motion") == jmp.at("motion"));
    CHECK(plan.at("feasible") == jmp.at("feasible"));
    // Each jump starts after the previous touchdown plus the settle time.
    CHECK(jmp.at("start_time").get<double>() >= previous_touchdown + 0.5 - 1e-9);
    previous_touchdown = jmp.at("touchdown_time").get<double>();
  }
  // The desk jump's plan records its terrain.
  const nlohmann::json desk = nlohmann::json::parse(
      dlc_test::read_text(out + "/" + jumps[1].at("plan").get<std::string>()));
  CHECK(desk.at("terrain").at("ground_land").get<double>() == Approx(0.2));

  // A bad jump anywhere is refused before anything is planned, naming the jump.
  dlc_test::write_text(seq, R"({"jumps": [{"motion": "front_jump"}, {"motion": "moonwalk"}]})");
  const std::string out2 = dir.file("plans2");
  const dlc_test::ToolRun bad =
      dlc_test::run_tool(dir, "dlc_plan", "--sequence " + seq + " --out " + out2);
  CHECK(bad.exit_code == 2);
  CHECK_THAT(bad.err, Contains("moonwalk"));
  CHECK_FALSE(std::filesystem::exists(out2 + "/sequence.json"));
  // A jump's obstacles are read by the obstacle file's parser, which names the jump and entry.
  dlc_test::write_text(seq, R"({"jumps": [{"motion": "front_jump",
      "obstacles": [{"u": [0.3, 0.2], "z": [0.0, 1.0]}]}]})");
  const dlc_test::ToolRun bad_obstacle =
      dlc_test::run_tool(dir, "dlc_plan", "--sequence " + seq + " --out " + out2);
  CHECK(bad_obstacle.exit_code == 2);
  CHECK_THAT(bad_obstacle.err,
             Contains("sequence file " + seq +
                      ": jumps[0]: obstacles[0]: 'u' must be finite with min < max"));
  CHECK_FALSE(std::filesystem::exists(out2 + "/sequence.json"));
}
