// C-space tables (paper §III-C): the shipped tables agree with an independent re-derivation of the
// joint-range and hip/knee-height limits at every cell centre, projection lands in the nearest
// feasible cell, and stale or damaged files are refused with a message naming the file.
#include "dlc/cspace.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <random>
#include <sstream>
#include <string>

#include "dlc/kinematics.hpp"
#include "dlc/motion_kind.hpp"
#include "test_support.hpp"

namespace {

using Catch::Matchers::Contains;
using dlc::ContactMode;
using Eigen::Vector3d;

const ContactMode kModes[] = {ContactMode::four_feet, ContactMode::rear_pair,
                              ContactMode::front_pair};

using dlc::PlaneKind;
const PlaneKind kPlanes[] = {PlaneKind::sagittal, PlaneKind::coronal, PlaneKind::yaw};

std::string table_path(ContactMode mode, PlaneKind plane = PlaneKind::sagittal) {
  const dlc::RobotModel& m = dlc_test::context().model;
  return dlc::default_data_dir() + "/cspace/" + m.name + "/" + dlc::cspace_table_name(plane, mode);
}

// The pair at larger u: the front legs (sagittal plane, u = x) or the left legs (coronal, u = y).
bool in_contact(ContactMode mode, PlaneKind plane, int leg) {
  const bool leading = plane == PlaneKind::coronal ? dlc::side_sign(leg) > 0 : dlc::is_front(leg);
  switch (mode) {
    case ContactMode::four_feet:
      return true;
    case ContactMode::rear_pair:
      return !leading;
    case ContactMode::front_pair:
      return leading;
  }
  return false;
}

// Independent feasibility check of a planar CoM pose (u, z relative to the stand CoM and the
// ground, θ about the plane axis) with the stance feet where the stand pose puts them.
bool my_pose_feasible(const dlc::RobotModel& m, ContactMode mode, double x, double z, double theta,
                      PlaneKind plane = PlaneKind::sagittal) {
  Eigen::Matrix3d R;
  const double c = std::cos(theta), s = std::sin(theta);
  if (plane == PlaneKind::sagittal)  // pitch about +y, positive nose-down
    R << c, 0, s, 0, 1, 0, -s, 0, c;
  else if (plane == PlaneKind::coronal)  // e_u = +y, axis e_z × e_y = −x: roll by −θ
    R << 1, 0, 0, 0, c, s, 0, -s, c;
  else  // yaw: a turn about the vertical over the standing feet
    R << c, -s, 0, s, c, 0, 0, 0, 1;
  const Vector3d com = plane == PlaneKind::coronal ? Vector3d(0.0, x, z) : Vector3d(x, 0.0, z);
  const double floor = m.min_joint_height;
  for (int leg = 0; leg < dlc::kLegs; ++leg) {
    if (!in_contact(mode, plane, leg)) continue;
    Vector3d foot = m.hip_location(leg) + dlc::foot_position(m, leg, m.stand_joints);
    foot.z() = 0.0;
    const Vector3d p = R.transpose() * (foot - com) - m.hip_location(leg);
    const dlc::IkResult ik = dlc::inverse_kinematics(m, leg, p);
    if (!ik.reachable) return false;
    if ((dlc::foot_position(m, leg, ik.q) - p).norm() > 1e-9) return false;
    for (int j = 0; j < 3; ++j)
      if (ik.q[j] < m.joint_min[j] || ik.q[j] > m.joint_max[j]) return false;
    const dlc::LegPoints pts = dlc::leg_points(m, leg, ik.q);
    const Vector3d base = com + R * m.hip_location(leg);
    if ((base + R * pts.hip).z() < floor || (base + R * pts.knee).z() < floor) return false;
  }
  return true;
}

struct Index {
  int ix, iz, ip;
};
Index index_of(const dlc::CSpaceGrid& g, std::size_t cell) {
  const auto& n = g.box().cells;
  return {static_cast<int>(cell / (n[1] * n[2])), static_cast<int>((cell / n[2]) % n[1]),
          static_cast<int>(cell % n[2])};
}
std::array<double, 3> my_center(const dlc::CSpaceGrid& g, const Index& i) {
  const auto& b = g.box();
  const int idx[3] = {i.ix, i.iz, i.ip};
  std::array<double, 3> c;
  for (int a = 0; a < 3; ++a)
    c[a] = b.axis[a].min + (idx[a] + 0.5) * (b.axis[a].max - b.axis[a].min) / b.cells[a];
  return c;
}
int manhattan(const Index& a, const Index& b) {
  return std::abs(a.ix - b.ix) + std::abs(a.iz - b.iz) + std::abs(a.ip - b.ip);
}
int chebyshev(const Index& a, const Index& b) {
  return std::max({std::abs(a.ix - b.ix), std::abs(a.iz - b.iz), std::abs(a.ip - b.ip)});
}

std::string load_error(const std::string& path, const std::string& hash) {
  try {
    dlc::CSpaceGrid::load(path, hash);
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("Shipped C-space tables match the robot model and the default box", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  for (PlaneKind plane : kPlanes)
    for (ContactMode mode : kModes) {
      INFO(dlc::to_string(plane) << " " << dlc::to_string(mode));
      const dlc::CSpaceBox box = dlc::default_cspace_box(plane);
      const dlc::CSpaceGrid g = dlc::CSpaceGrid::load(table_path(mode, plane), m.hash());
      CHECK(g.mode() == mode);
      CHECK(g.plane() == plane);
      CHECK(g.model_hash() == m.hash());
      CHECK(g.cell_count() == 125000u);
      for (int a = 0; a < 3; ++a) {
        CHECK(g.box().cells[a] == 50);
        CHECK(g.box().axis[a].min == Approx(box.axis[a].min));
        CHECK(g.box().axis[a].max == Approx(box.axis[a].max));
      }
      // Non-trivial: some cells feasible, most not.
      CHECK(g.feasible_count() > 1000u);
      CHECK(g.feasible_count() < g.cell_count() / 2);
      // The stand pose itself (CoM ≈0.28 m above the ground, level) is feasible in every mode.
      const double stand_z = dlc::standard_setup(m, dlc::Target{}).start.z;
      CHECK(stand_z == Approx(0.2815).margin(5e-4));
      CHECK(g.feasible(g.cell_of(0.0, stand_z, 0.0)));
      // The feasible bounds enclose every feasible cell.
      for (std::size_t c = 0; c < g.cell_count(); ++c) {
        if (!g.feasible(c)) continue;
        const auto b = g.cell_bounds(c);
        for (int a = 0; a < 3; ++a) {
          CHECK(b[a].min >= g.feasible_bounds()[a].min - 1e-12);
          CHECK(b[a].max <= g.feasible_bounds()[a].max + 1e-12);
        }
      }
    }
}

TEST_CASE("Every C-space cell agrees with an independent limit check at its centre", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  std::mt19937_64 rng(17);
  for (PlaneKind plane : kPlanes)
    for (ContactMode mode : kModes) {
      INFO(dlc::to_string(plane) << " " << dlc::to_string(mode));
      const dlc::JumpSetup stand = dlc::stand_setup(m, dlc::base_plane(plane));
      const dlc::CSpaceGrid g = dlc::CSpaceGrid::load(table_path(mode, plane), m.hash());
      std::size_t feasible_bad = 0, infeasible_bad = 0, infeasible = 0;
      std::vector<std::size_t> infeasible_cells;
      for (std::size_t c = 0; c < g.cell_count(); ++c) {
        const auto ctr = my_center(g, index_of(g, c));
        const bool mine = my_pose_feasible(m, mode, ctr[0], ctr[1], ctr[2], plane);
        if (g.feasible(c)) {
          if (!mine) ++feasible_bad;
          // The library predicate agrees for every feasible cell.
          if (!dlc::pose_in_cspace(m, stand, mode, ctr[0], ctr[1], ctr[2])) ++feasible_bad;
        } else {
          ++infeasible;
          if (mine) ++infeasible_bad;
          infeasible_cells.push_back(c);
        }
      }
      CHECK(feasible_bad == 0u);
      CHECK(infeasible_bad == 0u);
      // A random sample of ≥ 2000 infeasible cells also fails the library predicate.
      std::shuffle(infeasible_cells.begin(), infeasible_cells.end(), rng);
      REQUIRE(infeasible_cells.size() >= 2000u);
      std::size_t passed = 0;
      for (std::size_t i = 0; i < 2000; ++i) {
        const auto ctr = g.cell_center(infeasible_cells[i]);
        passed += dlc::pose_in_cspace(m, stand, mode, ctr[0], ctr[1], ctr[2]);
      }
      CHECK(passed == 0u);
    }
}

TEST_CASE("Fewer contact legs never shrink the C-space", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  const dlc::CSpaceGrid four = dlc::CSpaceGrid::load(table_path(ContactMode::four_feet), m.hash());
  const dlc::CSpaceGrid rear = dlc::CSpaceGrid::load(table_path(ContactMode::rear_pair), m.hash());
  const dlc::CSpaceGrid front =
      dlc::CSpaceGrid::load(table_path(ContactMode::front_pair), m.hash());
  // Four feet feasible ⇒ each pair's legs feasible: Ω_four ⊆ Ω_rear ∩ Ω_front.
  std::size_t violations = 0;
  for (std::size_t c = 0; c < four.cell_count(); ++c)
    if (four.feasible(c) && !(rear.feasible(c) && front.feasible(c))) ++violations;
  CHECK(violations == 0u);
  CHECK(rear.feasible_count() > four.feasible_count());
  CHECK(front.feasible_count() > four.feasible_count());
}

TEST_CASE("project() moves infeasible poses into the nearest feasible cell", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  std::mt19937_64 rng(23);
  for (ContactMode mode : kModes) {
    INFO(dlc::to_string(mode));
    const dlc::CSpaceGrid g = dlc::CSpaceGrid::load(table_path(mode), m.hash());
    std::vector<Index> feasible;
    for (std::size_t c = 0; c < g.cell_count(); ++c)
      if (g.feasible(c)) feasible.push_back(index_of(g, c));
    const auto& box = g.box().axis;
    std::uniform_real_distribution<double> ux(box[0].min - 0.1, box[0].max + 0.1),
        uz(box[1].min - 0.1, box[1].max + 0.1), up(box[2].min - 0.3, box[2].max + 0.3);
    int tried = 0, landed_outside = 0;
    while (tried < 300) {
      double x = ux(rng), z = uz(rng), th = up(rng);
      const std::size_t from = g.cell_of(x, z, th);
      if (g.feasible(from)) {
        // A pose inside a feasible cell (and inside the box) is left where it is.
        if (x > box[0].min && x < box[0].max && z > box[1].min && z < box[1].max &&
            th > box[2].min && th < box[2].max) {
          double px = x, pz = z, pt = th;
          g.project(&px, &pz, &pt);
          CHECK(px == x);
          CHECK(pz == z);
          CHECK(pt == th);
        }
        continue;
      }
      ++tried;
      const double x0 = x, z0 = z, th0 = th;
      g.project(&x, &z, &th);
      const std::size_t to = g.cell_of(x, z, th);
      INFO("pose (" << x0 << ", " << z0 << ", " << th0 << ") → (" << x << ", " << z << ", " << th
                    << ")");
      // The projected pose lies in (or on the boundary of) a feasible cell ...
      bool in_feasible_cell = g.feasible(to);
      if (!in_feasible_cell) {
        ++landed_outside;
        // ... at least on the closed boundary of one: try the cells touching the point.
        const auto& n = g.box().cells;
        const Index ti = index_of(g, to);
        for (int d0 = -1; d0 <= 1 && !in_feasible_cell; ++d0)
          for (int d1 = -1; d1 <= 1 && !in_feasible_cell; ++d1)
            for (int d2 = -1; d2 <= 1 && !in_feasible_cell; ++d2) {
              const Index j{ti.ix + d0, ti.iz + d1, ti.ip + d2};
              if (j.ix < 0 || j.iz < 0 || j.ip < 0 || j.ix >= n[0] || j.iz >= n[1] || j.ip >= n[2])
                continue;
              const std::size_t jc = (j.ix * n[1] + j.iz) * n[2] + j.ip;
              if (!g.feasible(jc)) continue;
              const auto b = g.cell_bounds(jc);
              in_feasible_cell = x >= b[0].min && x <= b[0].max && z >= b[1].min && z <= b[1].max &&
                                 th >= b[2].min && th <= b[2].max;
            }
      }
      REQUIRE(in_feasible_cell);
      // ... and that cell is as close as any feasible cell in a grid metric (steps counted in L1,
      // 6-neighbourhood, or in L∞, 26-neighbourhood).
      const Index fi = index_of(g, from);
      int best_l1 = 1 << 30, best_linf = 1 << 30, got_l1 = 1 << 30, got_linf = 1 << 30;
      for (const Index& f : feasible) {
        best_l1 = std::min(best_l1, manhattan(fi, f));
        best_linf = std::min(best_linf, chebyshev(fi, f));
        const std::size_t fc = (f.ix * g.box().cells[1] + f.iz) * g.box().cells[2] + f.ip;
        const auto b = g.cell_bounds(fc);
        if (x >= b[0].min && x <= b[0].max && z >= b[1].min && z <= b[1].max && th >= b[2].min &&
            th <= b[2].max) {
          got_l1 = std::min(got_l1, manhattan(fi, f));
          got_linf = std::min(got_linf, chebyshev(fi, f));
        }
      }
      INFO("grid steps to the chosen cell: L1 " << got_l1 << " (nearest " << best_l1 << "), Linf "
                                                << got_linf << " (nearest " << best_linf << ")");
      CHECK((got_l1 == best_l1 || got_linf == best_linf));
    }
    INFO(landed_outside << " of " << tried << " projected poses lie on a face that cell_of() "
                        << "assigns to an infeasible cell");
    CHECK(landed_outside == 0);
  }
}

// Regression: project() once clamped onto the closed bounds of the nearest feasible cell, so a pose
// landed on a face that cell_of() (floor) assigns to the infeasible neighbour it came from.
TEST_CASE("project() result is a feasible cell according to cell_of()", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  for (ContactMode mode : kModes) {
    INFO(dlc::to_string(mode));
    const dlc::CSpaceGrid g = dlc::CSpaceGrid::load(table_path(mode), m.hash());
    int bad = 0, total = 0;
    std::string example;
    for (std::size_t c = 0; c < g.cell_count(); c += 97) {
      if (g.feasible(c)) continue;
      const auto ctr = g.cell_center(c);
      double x = ctr[0], z = ctr[1], th = ctr[2];
      g.project(&x, &z, &th);
      ++total;
      if (!g.feasible(g.cell_of(x, z, th))) {
        if (bad++ == 0) {
          std::ostringstream s;
          s.precision(17);
          s << "cell " << c << " centre (" << ctr[0] << ", " << ctr[1] << ", " << ctr[2] << ") → ("
            << x << ", " << z << ", " << th << ") in cell " << g.cell_of(x, z, th);
          example = s.str();
        }
      }
    }
    INFO(bad << " of " << total << " projected cell centres are in an infeasible cell, e.g. "
             << example);
    CHECK(bad == 0);
  }
}

TEST_CASE("A C-space table with a wrong robot-model hash is refused", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  const std::string path = table_path(ContactMode::four_feet);
  // Loaded for another robot model.
  const std::string e1 = load_error(path, "0123456789abcdef");
  CHECK_THAT(e1, Contains("hash"));
  CHECK_THAT(e1, Contains(path));
  // A table stamped with another model's hash.
  dlc_test::TempDir dir("cspace_hash");
  const std::string copy = dir.file("four_feet.yaml");
  std::string text = dlc_test::read_text(path);
  const std::size_t at = text.find(m.hash());
  REQUIRE(at != std::string::npos);
  text.replace(at, m.hash().size(), "00000000deadbeef");
  dlc_test::write_text(copy, text);
  const std::string e2 = load_error(copy, m.hash());
  CHECK_THAT(e2, Contains("hash"));
  CHECK_THAT(e2, Contains(copy));
  // The untouched copy loads.
  dlc_test::write_text(copy, dlc_test::read_text(path));
  CHECK(load_error(copy, m.hash()).empty());
}

TEST_CASE("Truncated or corrupted C-space tables fail with a message naming the file", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  const std::string original = dlc_test::read_text(table_path(ContactMode::rear_pair));
  REQUIRE(original.size() > 1000);
  dlc_test::TempDir dir("cspace_damage");
  const std::string bits_key = "bits_base64: ";
  const std::size_t bits_at = original.find(bits_key);
  REQUIRE(bits_at != std::string::npos);
  const std::size_t data_at = bits_at + bits_key.size();

  struct Damage {
    const char* what;
    std::string text;
  };
  std::vector<Damage> damages;
  damages.push_back({"cut in half", original.substr(0, original.size() / 2)});
  damages.push_back(
      {"last base64 quantum missing", original.substr(0, original.size() - 5) + "\n"});
  {
    std::string t = original;
    const std::size_t i = data_at + 1000;
    t[i] = t[i] == 'A' ? 'B' : 'A';  // one flipped bitset character
    damages.push_back({"flipped bit", t});
  }
  {
    // Two neighbouring characters swapped: same number of feasible cells, different bits.
    std::string t = original;
    std::size_t i = data_at + 500;
    while (t[i] == t[i + 1]) ++i;
    std::swap(t[i], t[i + 1]);
    damages.push_back({"swapped characters", t});
  }
  {
    std::string t = original;
    t[data_at + 10] = '*';
    damages.push_back({"not base64", t});
  }
  damages.push_back({"header only", original.substr(0, bits_at)});
  damages.push_back({"empty", ""});
  {
    std::string t = original;
    t.replace(t.find("format: dlc.cspace/1"), 20, "format: dlc.cspace/9");
    damages.push_back({"wrong format", t});
  }
  {
    std::string t = original;
    t.replace(t.find("cells: [50, 50, 50]"), 19, "cells: [50, 50, 49]");
    damages.push_back({"wrong cell count", t});
  }
  int k = 0;
  for (const Damage& d : damages) {
    const std::string path = dir.file("rear_pair_" + std::to_string(k++) + ".yaml");
    dlc_test::write_text(path, d.text);
    const std::string err = load_error(path, m.hash());
    INFO(d.what << ": " << err);
    CHECK_FALSE(err.empty());
    CHECK_THAT(err, Contains(path));
  }
  // A missing file is named too.
  const std::string missing = dir.file("nope.yaml");
  CHECK_THAT(load_error(missing, m.hash()), Contains(missing));

  // The whole set refuses a directory with one damaged table, naming that table.
  for (PlaneKind plane : kPlanes)
    for (ContactMode mode : kModes)
      dlc_test::write_text(dir.file(dlc::cspace_table_name(plane, mode)),
                           dlc_test::read_text(table_path(mode, plane)));
  CHECK_NOTHROW(dlc::CSpaceSet::load(dir.path().string(), m));
  const std::string front = dir.file("front_pair.yaml");
  const std::string text = dlc_test::read_text(front);
  dlc_test::write_text(front, text.substr(0, text.size() * 2 / 3));
  CHECK_THROWS_WITH(dlc::CSpaceSet::load(dir.path().string(), m), Contains(front));
}

TEST_CASE("A generated C-space table survives save and load", "[cspace]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  dlc::CSpaceBox box = dlc::default_cspace_box();
  box.cells = {12, 10, 8};
  const dlc::CSpaceGrid g =
      dlc::CSpaceGrid::generate(m, PlaneKind::sagittal, ContactMode::rear_pair, box);
  dlc_test::TempDir dir("cspace_save");
  const std::string path = dir.file("rear_pair.yaml");
  g.save(path);
  const dlc::CSpaceGrid h = dlc::CSpaceGrid::load(path, m.hash());
  REQUIRE(h.cell_count() == g.cell_count());
  CHECK(h.feasible_count() == g.feasible_count());
  CHECK(g.feasible_count() > 0u);
  for (std::size_t c = 0; c < g.cell_count(); ++c) {
    CHECK(h.feasible(c) == g.feasible(c));
    const auto ctr = my_center(g, index_of(g, c));
    CHECK(g.feasible(c) == my_pose_feasible(m, ContactMode::rear_pair, ctr[0], ctr[1], ctr[2]));
  }
}
