// The one obstacle file parser (dlc_types/obstacle_file.hpp): the rectangles of a good file, and
// messages naming the file and the entry for a missing key, a NaN, infinite or inverted interval, a
// document that is not JSON or not a list. The planner's and the client's readers give the same
// rectangles.
#include "dlc_types/obstacle_file.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <nlohmann/json.hpp>
#include <string>

#include "dlc.pb.h"
#include "dlc/terrain.hpp"
#include "dlc_client/obstacle_file.hpp"
#include "test_support.hpp"

namespace {

using Catch::Matchers::Contains;
using dlc::types::obstacles_from_json;
using dlc::types::read_obstacle_file;

constexpr const char* kWindow =
    R"({"obstacles": [{"u": [0.28, 0.33], "z": [0.62, 1.5]}, {"u": [0.28, 0.33], "z": [-0.1, 0.32]}]})";

}  // namespace

TEST_CASE("obstacle file: a good file, as an object or a bare array", "[obstacles]") {
  dlc_test::TempDir dir("obstacle_file");
  const std::string path = dir.file("window.json");
  dlc_test::write_text(path, kWindow);
  const std::vector<dlc::types::Rectangle> r = read_obstacle_file(path);
  REQUIRE(r.size() == 2);
  CHECK(r[0].u_min == 0.28);
  CHECK(r[0].u_max == 0.33);
  CHECK(r[0].z_min == 0.62);
  CHECK(r[0].z_max == 1.5);
  CHECK(r[1].z_min == -0.1);
  CHECK(r[1].z_max == 0.32);
  CHECK(obstacles_from_json(nlohmann::json::parse(kWindow).at("obstacles"), "x").size() == 2);
  CHECK(obstacles_from_json(nlohmann::json::parse(R"({"obstacles": []})"), "x").empty());

  // The planner and the client read the same rectangles from it.
  const std::vector<dlc::Obstacle> planner = dlc::load_obstacles_json(path);
  dlc::v1::Terrain client;
  dlc::client::read_obstacle_file(path, &client);
  REQUIRE(planner.size() == 2);
  REQUIRE(client.obstacles_size() == 2);
  for (int i = 0; i < 2; ++i) {
    const auto k = static_cast<std::size_t>(i);
    CHECK(planner[k].u_min == r[k].u_min);
    CHECK(planner[k].u_max == r[k].u_max);
    CHECK(planner[k].z_min == r[k].z_min);
    CHECK(planner[k].z_max == r[k].z_max);
    CHECK(client.obstacles(i).u_min() == r[k].u_min);
    CHECK(client.obstacles(i).u_max() == r[k].u_max);
    CHECK(client.obstacles(i).z_min() == r[k].z_min);
    CHECK(client.obstacles(i).z_max() == r[k].z_max);
  }
}

TEST_CASE("obstacle file: a bad entry is named by file, index and key", "[obstacles]") {
  using nlohmann::json;
  const auto parse = [](const json& doc) {
    return obstacles_from_json(doc, "obstacle file test.json");
  };
  const std::string second = "obstacle file test.json: obstacles[1]: ";
  const json good = {{"u", {0.2, 0.3}}, {"z", {0.0, 1.0}}};
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {0.2, 0.3}}}})),
                    Contains(second + "'z' must be [min, max]"));
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {0.2}}, {"z", {0.0, 1.0}}}})),
                    Contains(second + "'u' must be [min, max]"));
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {"a", 0.3}}, {"z", {0.0, 1.0}}}})),
                    Contains(second + "'u' must be [min, max]"));
  CHECK_THROWS_WITH(parse(json::array({good, 3})), Contains(second + "'u' must be [min, max]"));
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {0.2, 0.3}}, {"z", {std::nan(""), 1.0}}}})),
                    Contains(second + "'z' must be finite with min < max"));
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {0.2, HUGE_VAL}}, {"z", {0.0, 1.0}}}})),
                    Contains(second + "'u' must be finite with min < max"));
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {0.3, 0.2}}, {"z", {0.0, 1.0}}}})),
                    Contains(second + "'u' must be finite with min < max"));
  CHECK_THROWS_WITH(parse(json::array({good, {{"u", {0.2, 0.2}}, {"z", {0.0, 1.0}}}})),
                    Contains(second + "'u' must be finite with min < max"));
  CHECK_THROWS_WITH(parse(json{{"walls", json::array()}}),
                    Contains("obstacle file test.json: expected an array 'obstacles'"));
  CHECK_THROWS_WITH(parse(json{{"obstacles", 1}}), Contains("expected an array 'obstacles'"));
}

TEST_CASE("obstacle file: a missing file or one that is not JSON is named", "[obstacles]") {
  dlc_test::TempDir dir("obstacle_file_bad");
  const std::string path = dir.file("bad.json");
  CHECK_THROWS_WITH(read_obstacle_file(path), "obstacle file " + path + ": cannot open");
  dlc_test::write_text(path, "{\"obstacles\": [{\"u\": [0.2, NaN]}]}");
  CHECK_THROWS_WITH(read_obstacle_file(path),
                    Contains("obstacle file " + path + ": not valid JSON"));
  dlc_test::write_text(path, "u 0.2 0.3\n");
  CHECK_THROWS_WITH(read_obstacle_file(path),
                    Contains("obstacle file " + path + ": not valid JSON"));
  // An infinite bound written as an overflowing number is refused by the JSON parser already.
  dlc_test::write_text(path, R"([{"u": [0.2, 1e999], "z": [0.0, 1.0]}])");
  CHECK_THROWS_WITH(read_obstacle_file(path),
                    Contains("obstacle file " + path + ": not valid JSON") && Contains("1e999"));
}
