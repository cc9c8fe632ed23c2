// Leg kinematics of the Mini Cheetah: FK/IK round trips over the joint ranges, the
// workspace boundary, link lengths, frame and side-sign conventions, the Jacobian.
#include "dlc/kinematics.hpp"

#include <Eigen/Dense>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dlc/whole_body.hpp"
#include "test_support.hpp"

namespace {

using dlc::kLegs;
using Eigen::Vector3d;

const dlc::RobotModel& model() {
  return dlc_test::context().model;
}

const char* leg_name(int leg) {
  static const char* names[] = {"FR", "FL", "HR", "HL"};
  return names[leg];
}

Vector3d random_q(std::mt19937_64& rng, const dlc::RobotModel& m) {
  Vector3d q;
  for (int j = 0; j < 3; ++j)
    q[j] = std::uniform_real_distribution<double>(m.joint_min[j], m.joint_max[j])(rng);
  return q;
}

// Leg extension below the hip axis in the leg plane; when it is negative the foot is above the
// hip axis and the same foot is also reached with the other abad branch.
double leg_extension(const dlc::RobotModel& m, const Vector3d& q) {
  return m.l3 * std::cos(q[1] + q[2]) + m.l2 * std::cos(q[1]);
}

}  // namespace

TEST_CASE("Robot model has the Mini Cheetah's geometry", "[kinematics]") {
  const dlc::RobotModel& m = model();
  CHECK(m.l1 == Approx(0.062));
  CHECK(m.l2 == Approx(0.209));
  CHECK(m.l3 == Approx(0.195));
  CHECK(m.l4 == Approx(0.004));
  // One mass: the links and rotors of Cheetah-Software's model (3.3 + 4 × (0.54 + 0.634 + 0.064) +
  // 12 × 0.055 kg), the paper's 9 kg to 1 %.
  CHECK(m.mass == Approx(8.912));
  double sum = m.links[0].mass;
  for (int k = 1; k < dlc::kLinkKinds; ++k) sum += kLegs * m.links[k].mass;
  CHECK(sum == Approx(m.mass));
  // The standing robot's composite pitch inertia is the paper's planning inertia 0.26 kg·m² to
  // 1 %.
  std::array<Vector3d, kLegs> stand;
  stand.fill(m.stand_joints);
  CHECK(dlc::locked_inertia(m, stand)(1, 1) == Approx(0.26).epsilon(0.01));
  // Abad joints at (±0.19, ±0.049, 0) from the CoM; legs FR, FL, HR, HL; right legs at y < 0.
  const double sx[] = {1, 1, -1, -1}, sy[] = {-1, 1, -1, 1};
  for (int leg = 0; leg < kLegs; ++leg) {
    INFO(leg_name(leg));
    CHECK(dlc::side_sign(leg) == sy[leg]);
    CHECK(dlc::is_front(leg) == (sx[leg] > 0));
    const Vector3d h = m.hip_location(leg);
    CHECK(h.x() == Approx(0.19 * sx[leg]));
    CHECK(h.y() == Approx(0.049 * sy[leg]));
    CHECK(h.z() == Approx(0.0).margin(1e-15));
  }
}

TEST_CASE("Stand pose puts the foot about 0.28 m under the hip, on the correct side",
          "[kinematics]") {
  const dlc::RobotModel& m = model();
  const Vector3d stand(0.0, -0.8, 1.6);
  for (int leg = 0; leg < kLegs; ++leg) {
    INFO(leg_name(leg));
    const Vector3d p = dlc::foot_position(m, leg, stand);
    CHECK(p.z() == Approx(-0.2815).margin(5e-4));
    CHECK(p.x() == Approx((0.195 - 0.209) * std::sin(0.8)).margin(1e-9));  // ≈ −0.010
    CHECK(std::abs(p.y()) == Approx(0.066).margin(1e-12));
    // At q0 = 0 the foot sits outboard of the abad joint: right legs at y < 0, left at y > 0.
    if (leg == dlc::FR || leg == dlc::HR)
      CHECK(p.y() < 0);
    else
      CHECK(p.y() > 0);
    // q = 0: the leg hangs straight down, l2 + l3 under the hip.
    const Vector3d down = dlc::foot_position(m, leg, Vector3d::Zero());
    CHECK(down.x() == Approx(0.0).margin(1e-15));
    CHECK(down.y() == Approx(0.066 * dlc::side_sign(leg)).margin(1e-15));
    CHECK(down.z() == Approx(-0.404).margin(1e-12));
  }
}

TEST_CASE("Leg points respect the link lengths and the abad axis is the body x axis",
          "[kinematics]") {
  const dlc::RobotModel& m = model();
  std::mt19937_64 rng(7);
  for (int leg = 0; leg < kLegs; ++leg) {
    for (int i = 0; i < 500; ++i) {
      const Vector3d q = random_q(rng, m);
      const dlc::LegPoints pts = dlc::leg_points(m, leg, q);
      INFO(leg_name(leg) << " q = " << q.transpose());
      CHECK(pts.hip.norm() == Approx(m.l1).margin(1e-12));
      CHECK((pts.knee - pts.hip).norm() == Approx(std::hypot(m.l2, m.l4)).margin(1e-12));
      CHECK((pts.foot - pts.knee).norm() == Approx(m.l3).margin(1e-12));
      CHECK((pts.foot - dlc::foot_position(m, leg, q)).norm() < 1e-15);
      // Rotating the abad joint is a rotation about x: x and the distance to the x axis stay.
      Vector3d q2 = q;
      q2[0] += 0.3;
      const Vector3d p1 = dlc::foot_position(m, leg, q), p2 = dlc::foot_position(m, leg, q2);
      CHECK(p2.x() == Approx(p1.x()).margin(1e-12));
      CHECK(std::hypot(p2.y(), p2.z()) == Approx(std::hypot(p1.y(), p1.z())).margin(1e-12));
      // ... right-handed: the (y, z) angle grows by the same 0.3 rad.
      const double turn =
          std::remainder(std::atan2(p2.z(), p2.y()) - std::atan2(p1.z(), p1.y()), 2 * M_PI);
      CHECK(turn == Approx(0.3).margin(1e-9));
    }
  }
}

TEST_CASE("FK and IK are inverse over the joint ranges of all four legs", "[kinematics]") {
  const dlc::RobotModel& m = model();
  std::mt19937_64 rng(42);
  for (int leg = 0; leg < kLegs; ++leg) {
    int same_q = 0;
    for (int i = 0; i < 3000; ++i) {
      const Vector3d q = random_q(rng, m);
      const Vector3d p = dlc::foot_position(m, leg, q);
      const dlc::IkResult ik = dlc::inverse_kinematics(m, leg, p);
      INFO(leg_name(leg) << " q = " << q.transpose());
      REQUIRE(ik.reachable);
      CHECK(ik.excess == 0.0);
      // IK(FK(q)) reaches the same foot ...
      CHECK((dlc::foot_position(m, leg, ik.q) - p).norm() < 1e-9);
      // ... on the knee-positive branch ...
      CHECK(ik.q[2] > 0);
      // ... on the abad branch with the smaller |q0| (two branches reach every foot; this one keeps
      // the abad joint continuous when the foot crosses the hip axis in a strongly pitched
      // stance) ...
      CHECK(std::abs(ik.q[0]) <= std::abs(q[0]) + 1e-9);
      // ... and when that is the branch FK started from, the other joints agree as well. In the
      // sagittal plane (q0 = 0) it always is, with the foot below or above the hip axis.
      Vector3d q_sagittal = q;
      q_sagittal[0] = 0.0;
      const dlc::IkResult ik0 =
          dlc::inverse_kinematics(m, leg, dlc::foot_position(m, leg, q_sagittal));
      CHECK((ik0.q - q_sagittal).cwiseAbs().maxCoeff() < 1e-9);
      if (std::abs(ik.q[0] - q[0]) < 1e-6) {
        CHECK((ik.q - q).cwiseAbs().maxCoeff() < 1e-9);
        same_q += leg_extension(m, q) < 0;
      }
    }
    CHECK(same_q > 20);  // the foot-above-axis case was exercised
  }
}

TEST_CASE("IK reachability matches the geometric workspace, far targets report an excess",
          "[kinematics]") {
  const dlc::RobotModel& m = model();
  const double L = m.l1 + m.l4;
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int reachable = 0, unreachable = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    for (int i = 0; i < 4000; ++i) {
      const Vector3d p(u(rng), u(rng), u(rng));
      // Geometry: the foot must be at least L from the abad (x) axis, and the hip-axis-to-foot
      // distance d must lie in [|l2 − l3|, l2 + l3].
      const double yz2 = p.y() * p.y() + p.z() * p.z();
      const double d = std::sqrt(p.x() * p.x() + std::max(0.0, yz2 - L * L));
      const bool inside = yz2 > L * L && d < m.l2 + m.l3 && d > std::abs(m.l2 - m.l3);
      const double margin = 1e-6;
      const bool clear = std::abs(yz2 - L * L) > margin && std::abs(d - (m.l2 + m.l3)) > margin &&
                         std::abs(d - std::abs(m.l2 - m.l3)) > margin;
      if (!clear) continue;
      const dlc::IkResult ik = dlc::inverse_kinematics(m, leg, p);
      INFO(leg_name(leg) << " p = " << p.transpose() << " d = " << d);
      REQUIRE(ik.reachable == inside);
      if (inside) {
        ++reachable;
        CHECK((dlc::foot_position(m, leg, ik.q) - p).norm() < 1e-9);
        CHECK(ik.excess == 0.0);
      } else {
        ++unreachable;
        CHECK(ik.excess > 0);
      }
    }
  }
  CHECK(reachable > 1000);
  CHECK(unreachable > 1000);

  // Straight down beyond the fully stretched leg: unreachable, and the excess grows with distance.
  for (int leg = 0; leg < kLegs; ++leg) {
    const double y = L * dlc::side_sign(leg);
    const dlc::IkResult a = dlc::inverse_kinematics(m, leg, Vector3d(0.0, y, -0.45));
    const dlc::IkResult b = dlc::inverse_kinematics(m, leg, Vector3d(0.0, y, -0.60));
    const dlc::IkResult c = dlc::inverse_kinematics(m, leg, Vector3d(0.9, y, -0.2));
    CHECK_FALSE(a.reachable);
    CHECK_FALSE(b.reachable);
    CHECK_FALSE(c.reachable);
    CHECK(a.excess > 0);
    CHECK(b.excess > a.excess);
    CHECK(c.excess > 0);
    // Just inside the stretched leg: reachable with an almost straight knee.
    const dlc::IkResult d = dlc::inverse_kinematics(m, leg, Vector3d(0.0, y, -0.403));
    REQUIRE(d.reachable);
    CHECK(d.q[2] < 0.15);
  }
}

TEST_CASE("Foot Jacobian matches central finite differences", "[kinematics]") {
  const dlc::RobotModel& m = model();
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  const double h = 1e-6;
  for (int leg = 0; leg < kLegs; ++leg) {
    for (int i = 0; i < 500; ++i) {
      const Vector3d q(u(rng), u(rng), u(rng));
      const Eigen::Matrix3d J = dlc::foot_jacobian(m, leg, q);
      Eigen::Matrix3d fd;
      for (int j = 0; j < 3; ++j) {
        Vector3d qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        fd.col(j) = (dlc::foot_position(m, leg, qp) - dlc::foot_position(m, leg, qm)) / (2 * h);
      }
      INFO(leg_name(leg) << " q = " << q.transpose() << "\nJ =\n" << J << "\nFD =\n" << fd);
      CHECK((J - fd).cwiseAbs().maxCoeff() < 1e-6);
    }
  }
}

TEST_CASE("Combined points-and-Jacobian agrees with the separate functions", "[kinematics]") {
  const dlc::RobotModel& m = model();
  std::mt19937_64 rng(13);
  std::uniform_real_distribution<double> u(-3.0, 3.0);
  for (int leg = 0; leg < kLegs; ++leg) {
    for (int i = 0; i < 300; ++i) {
      const Vector3d q(u(rng), u(rng), u(rng));
      Eigen::Matrix3d J;
      const dlc::LegPoints a = dlc::leg_points_and_jacobian(m, leg, q, &J);
      const dlc::LegPoints b = dlc::leg_points(m, leg, q);
      INFO(leg_name(leg) << " q = " << q.transpose());
      CHECK((a.hip - b.hip).norm() < 1e-14);
      CHECK((a.knee - b.knee).norm() < 1e-14);
      CHECK((a.foot - b.foot).norm() < 1e-14);
      CHECK((J - dlc::foot_jacobian(m, leg, q)).cwiseAbs().maxCoeff() < 1e-14);
    }
  }
}

TEST_CASE("rotation_rpy is a Z-Y-X rotation and positive pitch is nose-down", "[kinematics]") {
  auto rx = [](double a) {
    Eigen::Matrix3d R;
    R << 1, 0, 0, 0, std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a);
    return R;
  };
  auto ry = [](double a) {
    Eigen::Matrix3d R;
    R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
    return R;
  };
  auto rz = [](double a) {
    Eigen::Matrix3d R;
    R << std::cos(a), -std::sin(a), 0, std::sin(a), std::cos(a), 0, 0, 0, 1;
    return R;
  };
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int i = 0; i < 200; ++i) {
    const double r = u(rng), p = u(rng), y = u(rng);
    const Eigen::Matrix3d R = dlc::rotation_rpy(r, p, y);
    CHECK((R * R.transpose() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK(R.determinant() == Approx(1.0).margin(1e-12));
    CHECK((R - rz(y) * ry(p) * rx(r)).cwiseAbs().maxCoeff() < 1e-12);
  }
  // Nose-down: the body's forward axis points below the horizon for a positive pitch.
  const Vector3d nose = dlc::rotation_rpy(0, 0.3, 0) * Vector3d::UnitX();
  CHECK(nose.z() < 0);
  CHECK(nose.z() == Approx(-std::sin(0.3)));
}
