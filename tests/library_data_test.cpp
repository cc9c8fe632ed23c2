// The shipped data files: they load, they are current, and damage to them is reported clearly.
#include <catch2/catch.hpp>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dlc/cspace.hpp"
#include "dlc/motion.hpp"
#include "dlc/motion_kind.hpp"
#include "dlc/robot_model.hpp"
#include "test_support.hpp"

namespace {

using dlc_test::error_of;

std::string read_file(const std::string& path) {
  std::ifstream f(path);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

std::string temp_file(const std::string& name, const std::string& content) {
  const auto dir = std::filesystem::temp_directory_path() / "dlc_library_data_test";
  std::filesystem::create_directories(dir);
  std::string path = (dir / name).string();
  std::ofstream(path) << content;
  return path;
}

}  // namespace

TEST_CASE("shipped C-space tables equal freshly generated ones", "[library_data][cspace]") {
  const dlc::RobotModel model = dlc::load_robot_model(dlc::default_robot_path());
  const dlc::CSpaceSet shipped = dlc::CSpaceSet::load(dlc::CSpaceSet::default_dir(model), model);
  for (const dlc::PlaneKind plane : dlc::plane_kinds())
    for (auto mode :
         {dlc::ContactMode::four_feet, dlc::ContactMode::rear_pair, dlc::ContactMode::front_pair}) {
      const dlc::CSpaceGrid fresh =
          dlc::CSpaceGrid::generate(model, plane, mode, dlc::default_cspace_box(plane));
      const dlc::CSpaceGrid& old = shipped.get(plane, mode);
      INFO(dlc::to_string(plane) << " mode " << dlc::to_string(mode)
                                 << ": regenerate with build/bin/dlc_cspace");
      REQUIRE(old.cell_count() == fresh.cell_count());
      std::size_t differing = 0;
      for (std::size_t c = 0; c < fresh.cell_count(); ++c)
        differing += old.feasible(c) != fresh.feasible(c);
      CHECK(differing == 0);
      CHECK(old.feasible_count() > 1000);  // a C-space that is almost empty would be a broken model
    }
}

TEST_CASE("shipped motion catalogue loads and every default target is valid", "[library_data]") {
  const dlc::MotionCatalogue cat = dlc::MotionCatalogue::load(dlc::MotionCatalogue::default_path());
  for (const char* name :
       {"front_jump", "rear_jump", "vertical_jump", "backflip", "two_leg_jump"}) {
    REQUIRE(cat.contains(name));
    const dlc::MotionSpec& m = cat.get(name);
    CHECK(m.validate(m.default_target).empty());
  }
  CHECK(cat.get("vertical_jump").uses_apex());
  CHECK_THROWS_WITH(cat.get("moonwalk"), Catch::Contains("unknown motion 'moonwalk'"));
}

TEST_CASE("motion catalogue: a motion's swing.pose is read, a malformed one refused",
          "[library_data]") {
  const std::string path = dlc::MotionCatalogue::default_path();
  const dlc::MotionCatalogue cat = dlc::MotionCatalogue::load(path);
  REQUIRE(cat.get("window_jump").settings.swing_pose);
  const std::array<double, 3> q = *cat.get("window_jump").settings.swing_pose;
  CHECK(q[0] == Approx(0.0));
  CHECK(q[1] == Approx(-1.6));
  CHECK(q[2] == Approx(2.45));
  CHECK_FALSE(cat.get("front_jump").settings.swing_pose);  // absent: the robot's tuck pose

  const std::string original = read_file(path);
  const std::string line = "pose: [0.0, -1.6, 2.45]";
  REQUIRE(original.find(line) != std::string::npos);
  auto with = [&](const std::string& name, const std::string& replacement) {
    std::string text = original;
    text.replace(text.find(line), line.size(), replacement);
    return temp_file(name, text);
  };
  const std::string two = with("pose_two.yaml", "pose: [-1.6, 2.65]");
  CHECK_THAT(error_of([&] { dlc::MotionCatalogue::load(two); }),
             Catch::Contains("motions.window_jump.swing.pose") && Catch::Contains("3 numbers") &&
                 Catch::Contains(two));
  const std::string scalar = with("pose_scalar.yaml", "pose: 2.65");
  CHECK_THAT(error_of([&] { dlc::MotionCatalogue::load(scalar); }),
             Catch::Contains("motions.window_jump.swing.pose"));
  const std::string inf = with("pose_inf.yaml", "pose: [0.0, .inf, 2.65]");
  CHECK_THAT(error_of([&] { dlc::MotionCatalogue::load(inf); }),
             Catch::Contains("motions.window_jump.swing.pose[1]") && Catch::Contains("not finite"));
  const std::string word = with("pose_word.yaml", "pose: [0.0, fold, 2.65]");
  CHECK_THAT(
      error_of([&] { dlc::MotionCatalogue::load(word); }),
      Catch::Contains("motions.window_jump.swing.pose[1]") && Catch::Contains("must be a number"));
}

TEST_CASE("robot model file: a missing key or a bad value is named in the error",
          "[library_data]") {
  const std::string original = read_file(dlc::default_robot_path());
  REQUIRE(!original.empty());
  const dlc::RobotModel model = dlc::load_robot_model(dlc::default_robot_path());
  CHECK(model.mass == Approx(8.912));
  CHECK(model.torque_limit.z() == Approx(26.0));

  std::string missing = original;
  missing.replace(missing.find("  thigh:"), 2, "  #");  // comment out geometry.thigh
  const std::string p1 = temp_file("missing_thigh.yaml", missing);
  CHECK_THAT(error_of([&] { dlc::load_robot_model(p1); }),
             Catch::Contains("geometry.thigh") && Catch::Contains(p1));

  std::string bad = original;
  bad.replace(bad.find("mass: 3.3"), 9, "mass: -1.0");
  const std::string p2 = temp_file("negative_mass.yaml", bad);
  CHECK_THAT(error_of([&] { dlc::load_robot_model(p2); }), Catch::Contains("links.trunk.mass"));
  // A tensor no rigid body can have (the published thigh's, products included) is refused.
  std::string tensor = original;
  const std::string thigh = "inertia: [0.001983, 0.002103, 0.000408, 0.0, 0.0, 0.0]";
  REQUIRE(tensor.find(thigh) != std::string::npos);
  tensor.replace(tensor.find(thigh), thigh.size(),
                 "inertia: [0.001983, 0.002103, 0.000408, 0.000245, 0.000013, 0.0000015]");
  const std::string p4 = temp_file("thigh_products.yaml", tensor);
  CHECK_THAT(error_of([&] { dlc::load_robot_model(p4); }),
             Catch::Contains("links.thigh.inertia") && Catch::Contains("triangle"));

  const std::string p3 = temp_file("truncated.yaml", original.substr(0, original.size() / 3));
  CHECK_THAT(error_of([&] { dlc::load_robot_model(p3); }), Catch::Contains(p3));
}

TEST_CASE("the robot-model hash changes with any parameter", "[library_data]") {
  dlc::RobotModel model = dlc::load_robot_model(dlc::default_robot_path());
  const std::string h = model.hash();
  CHECK(h.size() == 16);
  model.l2 += 1e-6;
  CHECK(model.hash() != h);
}

// Each numeric key of a motion, with values out of its range, of the wrong kind, or not numbers:
// the load fails naming the motion, the key and the file.
TEST_CASE("motion catalogue: a bad numeric motion key is refused naming the key",
          "[library_data]") {
  struct BadKey {
    const char* motion;
    const char* key;
    std::vector<std::string> values;
  };
  const BadKey cases[] = {
      {"platform_backflip", "min_population", {"2", "40.5", "many"}},
      {"window_jump", "liftoff_lead", {"-0.001", "0.5", "soon"}},
      {"window_jump", "torque_reserve", {"-0.1", "0.6", "some"}},
      {"window_jump", "restart_generations", {"5", "60.5", "often"}},
  };
  const std::string original = read_file(dlc::MotionCatalogue::default_path());
  for (const BadKey& c : cases) {
    const std::string key = std::string("    ") + c.key + ": ";
    const std::size_t at = original.find(key, original.find(std::string("  ") + c.motion + ":"));
    INFO(c.motion << "." << c.key);
    REQUIRE(at != std::string::npos);
    const std::size_t end = original.find('\n', at);
    for (const std::string& bad : c.values) {
      std::string text = original;
      text.replace(at, end - at, key + bad);
      const std::string path = temp_file(std::string("bad_") + c.key + "_catalogue.yaml", text);
      CHECK_THAT(error_of([&] { dlc::MotionCatalogue::load(path); }),
                 Catch::Contains(c.motion) && Catch::Contains(c.key) && Catch::Contains(path));
    }
  }
  const dlc::MotionCatalogue shipped =
      dlc::MotionCatalogue::load(dlc::MotionCatalogue::default_path());
  CHECK(shipped.get("window_jump").settings.torque_reserve == Approx(0.1));
  CHECK(shipped.get("front_jump").settings.torque_reserve == 0.0);  // absent: none
}
