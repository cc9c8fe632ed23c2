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
      {"a heading the feet cannot push in", "--motion front_jump --x 0.4 --y 0.4", {"heading"}},
      {"a target off the requested plane",
       "--motion front_jump --y 0.2 --heading 0",
       {"off the jump plane"}},
      {"roll in a sagittal motion", "--motion front_jump --roll 0.3", {"roll ="}},
      {"a desk without its edge", "--motion front_jump --ground-land 0.2", {"--edge"}},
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
  // Missing data: an internal error, not "invalid input".
  const dlc_test::ToolRun r = dlc_test::run_tool(
      dir, "dlc_plan", "--motion front_jump --data-dir " + dir.file("no_such_dir"));
  INFO("stderr: " << r.err);
  CHECK(r.exit_code == 1);
  CHECK_THAT(r.err, Contains("no_such_dir"));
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
  CHECK(j.at("schema") == "dlc.plan/1");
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
