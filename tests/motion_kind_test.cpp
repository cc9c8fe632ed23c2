// The motion-kind registry (motion_kind.hpp): each registered plane kind and contact schedule is
// consistent with itself, with the geometry of its plane, with the shipped C-space tables and
// with the shipped catalogue; names round-trip, and unknown names are refused listing the
// registered ones.
#include "dlc/motion_kind.hpp"

#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <functional>
#include <set>
#include <string>

#include "dlc/cspace.hpp"
#include "dlc/jump_plane.hpp"
#include "dlc/library_grid.hpp"
#include "test_support.hpp"

namespace {

using dlc_test::error_of;

using Catch::Matchers::Contains;
using dlc::ContactMode;
using dlc::PlaneKind;

const ContactMode kModes[] = {ContactMode::four_feet, ContactMode::rear_pair,
                              ContactMode::front_pair};

// A motion of the plane kind whose ranges hold u = 0.5 but not u = −0.5, so that a target on
// the mirrored plane resolves to it and not to the base plane.
dlc::MotionSpec motion_of(PlaneKind plane) {
  dlc::MotionSpec m;
  m.name = "probe";
  m.plane = plane;
  m.mirror = true;
  m.range_u = {0.1, 1.0};
  m.range_z = {0.0, 1.0};
  m.range_theta = {-1.0, 1.0};
  return m;
}

// The body orientation of a target's roll, pitch and yaw (Z-Y-X, as the plan file's rpy).
Eigen::Matrix3d orientation_of(const dlc::Target& t) {
  return (Eigen::AngleAxisd(t.yaw, Eigen::Vector3d::UnitZ()) *
          Eigen::AngleAxisd(t.pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(t.roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

// An error message lists every registered name.
template <class Kinds>
void check_lists_every_name(const std::string& message, const Kinds& kinds) {
  INFO(message);
  for (const auto kind : kinds) CHECK_THAT(message, Contains(dlc::to_string(kind)));
}

// text with the first occurrence of from, at or after the line `after`, replaced by to.
std::string replaced(std::string text, const std::string& after, const std::string& from,
                     const std::string& to) {
  const std::size_t at = text.find(from, text.find(after));
  REQUIRE(at != std::string::npos);
  return text.replace(at, from.size(), to);
}

}  // namespace

TEST_CASE("Every plane kind and schedule round-trips its name, unknown names are refused",
          "[motion_kind]") {
  REQUIRE(!dlc::plane_kinds().empty());
  std::set<std::string> names, plan_names, prefixes;
  for (const PlaneKind kind : dlc::plane_kinds()) {
    const dlc::PlaneKindInfo& info = dlc::plane_kind_info(kind);
    INFO(info.name);
    CHECK(info.kind == kind);
    CHECK(dlc::plane_kind_named(dlc::to_string(kind)) == kind);
    CHECK(names.insert(info.name).second);
    CHECK(plan_names.insert(info.plan_file_name).second);
    CHECK(prefixes.insert(info.cspace_prefix).second);
  }
  std::set<std::string> schedule_names;
  for (const dlc::Schedule schedule : dlc::schedules()) {
    const dlc::ScheduleInfo& info = dlc::schedule_info(schedule);
    INFO(info.name);
    CHECK(info.kind == schedule);
    CHECK(dlc::schedule_named(dlc::to_string(schedule)) == schedule);
    CHECK(schedule_names.insert(info.name).second);
  }
  CHECK_FALSE(dlc::plane_kind_named("diagonal"));
  CHECK_FALSE(dlc::schedule_named("four_then_side"));
  check_lists_every_name(dlc::plane_kind_names(), dlc::plane_kinds());
  check_lists_every_name(dlc::schedule_names(), dlc::schedules());
}

TEST_CASE("A plane kind's theta field and sign are the body rotation of its plane",
          "[motion_kind][plane]") {
  for (const PlaneKind kind : dlc::plane_kinds()) {
    const dlc::PlaneKindInfo& info = dlc::plane_kind_info(kind);
    const dlc::MotionSpec motion = motion_of(kind);
    for (const bool mirrored : {false, true}) {
      INFO(info.name << (mirrored ? " mirrored" : ""));
      const dlc::JumpPlane plane = dlc::base_plane(kind, mirrored);
      CHECK(plane.vertical_axis == info.vertical_axis);
      const double u = 0.5, z = 0.3, theta = 0.4;
      const dlc::Target t = dlc::world_target(motion, plane, mirrored, u, z, theta, std::nullopt);
      // u lies along the kind's u field (negated in the mirrored plane), θ turns the body as the
      // target's angles do.
      CHECK(dlc::target_field(t, info.u_field) == Approx(mirrored ? -u : u));
      CHECK(plane.rotation(theta).isApprox(orientation_of(t), 1e-12));
      CHECK(t.*info.theta_field.member == Approx(info.theta_sign_in(mirrored) * theta));
      // The inverse mapping gives the plane coordinates back.
      dlc::PlaneResolution r;
      REQUIRE(dlc::resolve_jump_plane(motion, t, std::nullopt, 0.0, &r).empty());
      CHECK(r.mirrored == mirrored);
      CHECK(r.u == Approx(u));
      CHECK(r.theta == Approx(theta));
      // The angles other than θ must be 0.
      for (const char* other : {"roll", "pitch", "yaw"}) {
        if (std::string(other) == info.theta_field.name) continue;
        dlc::Target off = t;
        dlc::set_target_field(off, other, 0.1);
        CHECK_THAT(dlc::resolve_jump_plane(motion, off, std::nullopt, 0.0, &r),
                   Contains(std::string(other) + " = 0.1 must be 0"));
      }
    }
  }
}

TEST_CASE("Every plane kind has its C-space tables shipped, over the kind's box",
          "[motion_kind][cspace]") {
  const dlc::RobotModel& model = dlc_test::context().model;
  const std::string dir = dlc::CSpaceSet::default_dir(model);
  for (const PlaneKind kind : dlc::plane_kinds())
    for (const ContactMode mode : kModes) {
      const std::string path = dir + "/" + dlc::cspace_table_name(kind, mode);
      INFO(path << ": generate it with dlc_cspace");
      REQUIRE(std::filesystem::is_regular_file(path));
      const dlc::CSpaceGrid grid = dlc::CSpaceGrid::load(path, model.hash());
      CHECK(grid.plane() == kind);
      CHECK(grid.mode() == mode);
      for (int a = 0; a < 3; ++a) {
        CHECK(grid.box().axis[a].min == dlc::plane_kind_info(kind).cspace_box[a].min);
        CHECK(grid.box().axis[a].max == dlc::plane_kind_info(kind).cspace_box[a].max);
      }
    }
  // A table of a plane nobody registered is refused, naming the registered ones.
  const std::string sagittal = dir + "/" + dlc::cspace_table_name(PlaneKind::sagittal, kModes[0]);
  const dlc_test::TempDir tmp("motion_kind");
  const std::string bad = tmp.file("diagonal_four_feet.yaml");
  dlc_test::write_text(bad, replaced(dlc_test::read_text(sagittal), "format:", "plane: sagittal",
                                     "plane: diagonal"));
  const std::string message = error_of([&] { dlc::CSpaceGrid::load(bad, model.hash()); });
  CHECK_THAT(message, Contains(bad) && Contains("'plane' must be"));
  check_lists_every_name(message, dlc::plane_kinds());
}

TEST_CASE("The shipped catalogue's motions use registered kinds consistently",
          "[motion_kind][library_data]") {
  const dlc::MotionCatalogue& catalogue = dlc_test::context().catalogue;
  for (const std::string& name : catalogue.names()) {
    const dlc::MotionSpec& m = catalogue.get(name);
    INFO(name << ": schedule " << dlc::to_string(m.schedule));
    // The last waypoint s(t2) lies in the C-space of the feet that push in phase 2.
    CHECK(m.waypoint_modes == dlc::schedule_info(m.schedule).waypoint_modes());
  }
  // A catalogue row of an unregistered plane or schedule is refused, naming the registered ones.
  const std::string original = dlc_test::read_text(dlc::MotionCatalogue::default_path());
  const dlc_test::TempDir tmp("motion_kind");
  const std::string bad_plane = tmp.file("bad_plane.yaml");
  dlc_test::write_text(bad_plane,
                       replaced(original, "  side_jump:", "plane: coronal", "plane: diagonal"));
  std::string message = error_of([&] { dlc::MotionCatalogue::load(bad_plane); });
  CHECK_THAT(message, Contains("motions.side_jump.plane' must be"));
  check_lists_every_name(message, dlc::plane_kinds());
  const std::string bad_schedule = tmp.file("bad_schedule.yaml");
  dlc_test::write_text(bad_schedule, replaced(original, "  front_jump:", "schedule: four_then_rear",
                                              "schedule: four_then_side"));
  message = error_of([&] { dlc::MotionCatalogue::load(bad_schedule); });
  CHECK_THAT(message, Contains("motions.front_jump.schedule' must be"));
  check_lists_every_name(message, dlc::schedules());
}
