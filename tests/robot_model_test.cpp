// One robot: the description the planner loads, the MJCF the simulator runs and the whole-body
// quantities the plans are built on must agree. The MuJoCo part compiles the shipped MJCF and
// compares what MuJoCo computes (masses, CoMs, inertias, geometry, limits, and its own CoM and
// angular momentum of a moving robot) with the robot description and the planner's whole_body.
#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <fstream>
#include <random>
#include <sstream>

#include "dlc/kinematics.hpp"
#include "dlc/robot_mjcf.hpp"
#include "dlc/whole_body.hpp"
#include "test_support.hpp"
#ifdef DLC_HAVE_SIM
#include <mujoco/mujoco.h>
#endif

namespace {

std::string shipped_mjcf_path() {
  return dlc::default_data_dir() + "/sim/mini_cheetah.xml";
}

}  // namespace

TEST_CASE("the shipped MJCF is the one generated from the robot description", "[robot]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  std::ifstream f(shipped_mjcf_path(), std::ios::binary);
  REQUIRE(f);
  std::ostringstream text;
  text << f.rdbuf();
  INFO("regenerate with: dlc_model mjcf --out library_data/sim/mini_cheetah.xml");
  CHECK(text.str() == dlc::robot_mjcf(m));
}

TEST_CASE("the robot description: one mass, physical tensors, the published rotors", "[robot]") {
  const dlc::RobotModel& m = dlc_test::context().model;
  double sum = m.published[0].mass + 4 * 3 * m.rotor_mass;  // 12 rotors
  for (int k = 1; k < dlc::kLinkKinds; ++k) sum += 4 * m.published[k].mass;
  CHECK(m.mass == Approx(sum));
  CHECK(m.mass == Approx(8.912).margin(1e-9));
  // The shank is a rod along its own z axis: its small moment is about z (Cheetah-Software's
  // tensor is given before the RY(π/2) that makes it so).
  const Eigen::Matrix3d& shank = m.published[static_cast<int>(dlc::LinkKind::shank)].inertia;
  CHECK(shank(2, 2) < 0.1 * shank(0, 0));
  for (const dlc::LinkInertia& l : m.links) {
    const Eigen::Vector3d p =
        Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.inertia).eigenvalues();
    CHECK(p.minCoeff() > 0);
    CHECK(p[2] <= p[0] + p[1] + 1e-12);  // triangle inequality
  }
  // Right legs mirror the left ones.
  const dlc::LinkInertia left = m.link(dlc::LinkKind::abad, dlc::FL);
  const dlc::LinkInertia right = m.link(dlc::LinkKind::abad, dlc::FR);
  CHECK(right.com.y() == Approx(-left.com.y()));
  CHECK(right.inertia(0, 1) == Approx(-left.inertia(0, 1)));
  CHECK(right.inertia(0, 2) == Approx(left.inertia(0, 2)));
}

#ifdef DLC_HAVE_SIM
namespace {

const char* kLegNames[4] = {"FR", "FL", "HR", "HL"};

struct MjModel {
  mjModel* m = nullptr;
  explicit MjModel(const std::string& path) {
    char error[1000] = "";
    m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
    INFO(error);
    REQUIRE(m != nullptr);
  }
  ~MjModel() { mj_deleteModel(m); }
  int body(const std::string& name) const { return mj_name2id(m, mjOBJ_BODY, name.c_str()); }
  int joint(const std::string& name) const { return mj_name2id(m, mjOBJ_JOINT, name.c_str()); }
  // Joint j (0 abad, 1 hip, 2 knee) of leg FR, FL, HR, HL.
  int leg_joint(int leg, int j) const {
    static const char* kJoint[3] = {"abad", "hip", "knee"};
    return joint(std::string(kLegNames[leg]) + "_" + kJoint[j]);
  }
};

Eigen::Matrix3d full_inertia(const mjModel* m, int b) {
  const Eigen::Quaterniond q(m->body_iquat[4 * b], m->body_iquat[4 * b + 1],
                             m->body_iquat[4 * b + 2], m->body_iquat[4 * b + 3]);
  const Eigen::Matrix3d R = q.toRotationMatrix();
  const Eigen::Vector3d d(m->body_inertia[3 * b], m->body_inertia[3 * b + 1],
                          m->body_inertia[3 * b + 2]);
  return R * d.asDiagonal() * R.transpose();
}

Eigen::Vector3d v3(const double* p) {
  return {p[0], p[1], p[2]};
}

}  // namespace

TEST_CASE("MuJoCo's robot has the description's masses, inertias, geometry and limits", "[robot]") {
  const dlc::RobotModel& rm = dlc_test::context().model;
  const MjModel mj(shipped_mjcf_path());
  const mjModel* m = mj.m;
  CHECK(mj_getTotalmass(const_cast<mjModel*>(m)) == Approx(rm.mass).epsilon(1e-9));
  auto compare = [&](int b, const dlc::LinkInertia& l, const std::string& name) {
    INFO(name);
    REQUIRE(b >= 0);
    CHECK(m->body_mass[b] == Approx(l.mass).epsilon(1e-9));
    CHECK((v3(m->body_ipos + 3 * b) - l.com).norm() < 1e-9);
    CHECK((full_inertia(m, b) - l.inertia).norm() < 1e-9);
  };
  compare(mj.body("trunk"), rm.link(dlc::LinkKind::trunk, 0), "trunk");
  for (int leg = 0; leg < 4; ++leg) {
    const std::string n = kLegNames[leg];
    compare(mj.body(n + "_abad"), rm.link(dlc::LinkKind::abad, leg), n + " abad");
    compare(mj.body(n + "_hip"), rm.link(dlc::LinkKind::thigh, leg), n + " thigh");
    compare(mj.body(n + "_knee"), rm.link(dlc::LinkKind::shank, leg), n + " shank");
    // Geometry: the abad joint at the hip location, the hip l1 out along y, the knee l2 down and
    // l4 out, the foot sphere l3 below the knee.
    const double s = dlc::side_sign(leg);
    CHECK((v3(m->body_pos + 3 * mj.body(n + "_abad")) - rm.hip_location(leg)).norm() < 1e-12);
    CHECK((v3(m->body_pos + 3 * mj.body(n + "_hip")) - Eigen::Vector3d(0, s * rm.l1, 0)).norm() <
          1e-12);
    CHECK((v3(m->body_pos + 3 * mj.body(n + "_knee")) - Eigen::Vector3d(0, s * rm.l4, -rm.l2))
              .norm() < 1e-12);
    const int foot = mj_name2id(m, mjOBJ_GEOM, (n + "_foot").c_str());
    REQUIRE(foot >= 0);
    CHECK((v3(m->geom_pos + 3 * foot) - Eigen::Vector3d(0, 0, -rm.l3)).norm() < 1e-12);
    CHECK(m->geom_size[3 * foot] == Approx(rm.foot_radius));
    const char* joints[3] = {"abad", "hip", "knee"};
    for (int j = 0; j < 3; ++j) {
      const int id = mj.joint(n + "_" + joints[j]);
      REQUIRE(id >= 0);
      INFO(n << " " << joints[j]);
      CHECK(m->jnt_range[2 * id] == Approx(rm.joint_min[j]));
      CHECK(m->jnt_range[2 * id + 1] == Approx(rm.joint_max[j]));
      CHECK(m->dof_armature[m->jnt_dofadr[id]] == Approx(rm.armature(j)));
      const int act = mj_name2id(m, mjOBJ_ACTUATOR, (n + "_" + joints[j]).c_str());
      REQUIRE(act >= 0);
      CHECK(m->actuator_ctrlrange[2 * act] == Approx(-rm.torque_limit[j]));
      CHECK(m->actuator_ctrlrange[2 * act + 1] == Approx(rm.torque_limit[j]));
    }
  }
}

TEST_CASE("the planner's whole-robot CoM and angular momentum are MuJoCo's", "[robot]") {
  // Random poses and velocities of the free-floating robot: MuJoCo's subtree CoM, its velocity
  // and angular momentum about it (its own multibody code) against whole_body.hpp.
  const dlc::RobotModel& rm = dlc_test::context().model;
  const MjModel mj(shipped_mjcf_path());
  mjData* d = mj_makeData(mj.m);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int trunk = mj.body("trunk");
  for (int trial = 0; trial < 20; ++trial) {
    INFO("trial " << trial);
    dlc::TrunkState s;
    s.pos = Eigen::Vector3d(u(rng), u(rng), 0.3 + 0.2 * u(rng));
    const Eigen::Quaterniond quat = Eigen::Quaterniond(
        Eigen::AngleAxisd(2.0 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    s.R = quat.toRotationMatrix();
    s.vel = 2.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    s.omega = 5.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    std::array<Eigen::Vector3d, dlc::kLegs> q, qd;
    for (int leg = 0; leg < 4; ++leg) {
      q[leg] = Eigen::Vector3d(0.5 * u(rng), -0.8 + u(rng), 1.5 + 0.8 * u(rng));
      qd[leg] = 15.0 * Eigen::Vector3d(u(rng), u(rng), u(rng));
    }
    // MuJoCo's free joint: qpos = position, quaternion (w x y z); qvel = world linear velocity
    // of the body origin and the body-frame angular velocity.
    for (int k = 0; k < 3; ++k) d->qpos[k] = s.pos[k];
    d->qpos[3] = quat.w();
    d->qpos[4] = quat.x();
    d->qpos[5] = quat.y();
    d->qpos[6] = quat.z();
    const Eigen::Vector3d w_body = s.R.transpose() * s.omega;
    for (int k = 0; k < 3; ++k) {
      d->qvel[k] = s.vel[k];
      d->qvel[3 + k] = w_body[k];
    }
    for (int leg = 0; leg < 4; ++leg)
      for (int j = 0; j < 3; ++j) {
        const int id = mj.leg_joint(leg, j);
        d->qpos[mj.m->jnt_qposadr[id]] = q[leg][j];
        d->qvel[mj.m->jnt_dofadr[id]] = qd[leg][j];
      }
    mj_forward(mj.m, d);
    mj_subtreeVel(mj.m, d);
    const dlc::CentroidalState c = dlc::centroidal_state(rm, s, q, qd);
    CHECK((v3(d->subtree_com + 3 * trunk) - c.com).norm() < 1e-9);
    CHECK((v3(d->subtree_linvel + 3 * trunk) - c.com_vel).norm() < 1e-9);
    CHECK((v3(d->subtree_angmom + 3 * trunk) - c.h).norm() < 1e-9);
  }
  mj_deleteData(d);
}

TEST_CASE("the legs' inverse dynamics are MuJoCo's", "[robot]") {
  // Random moving states with random joint and trunk accelerations and a random force on each
  // foot: MuJoCo's inverse dynamics (mj_inverse, joint rows, less the foot forces' share) against
  // leg_inverse_dynamics, which differences the motion at t ± h.
  const dlc::RobotModel& rm = dlc_test::context().model;
  const MjModel mj(shipped_mjcf_path());
  for (int i = 0; i < mj.m->nv; ++i) mj.m->dof_damping[i] = 0;  // no passive forces
  mjData* d = mj_makeData(mj.m);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  auto rand3 = [&](double scale) {
    return Eigen::Vector3d(scale * u(rng), scale * u(rng), scale * u(rng));
  };
  constexpr double h = 1e-4;
  for (int trial = 0; trial < 20; ++trial) {
    INFO("trial " << trial);
    dlc::TrunkState s;
    s.pos = Eigen::Vector3d(u(rng), u(rng), 0.4);
    s.R = Eigen::Quaterniond(Eigen::AngleAxisd(2.0 * u(rng), rand3(1.0).normalized()))
              .toRotationMatrix();
    s.vel = rand3(2.0);
    s.omega = rand3(5.0);
    const Eigen::Vector3d acc = rand3(20.0), alpha = rand3(100.0);  // world
    std::array<Eigen::Vector3d, dlc::kLegs> q, qd, qdd, force;
    for (int leg = 0; leg < 4; ++leg) {
      q[leg] = Eigen::Vector3d(0.5 * u(rng), -0.8 + u(rng), 1.5 + 0.8 * u(rng));
      qd[leg] = rand3(15.0);
      qdd[leg] = rand3(300.0);
      force[leg] = rand3(60.0);
    }
    mj_resetData(mj.m, d);
    const Eigen::Quaterniond quat(s.R);
    for (int k = 0; k < 3; ++k) d->qpos[k] = s.pos[k];
    d->qpos[3] = quat.w();
    d->qpos[4] = quat.x();
    d->qpos[5] = quat.y();
    d->qpos[6] = quat.z();
    const Eigen::Vector3d w_body = s.R.transpose() * s.omega, alpha_body = s.R.transpose() * alpha;
    for (int k = 0; k < 3; ++k) {
      d->qvel[k] = s.vel[k];
      d->qvel[3 + k] = w_body[k];
      d->qacc[k] = acc[k];
      d->qacc[3 + k] = alpha_body[k];
    }
    std::array<std::array<int, 3>, 4> dof{};
    for (int leg = 0; leg < 4; ++leg)
      for (int j = 0; j < 3; ++j) {
        const int id = mj.leg_joint(leg, j);
        dof[leg][j] = mj.m->jnt_dofadr[id];
        d->qpos[mj.m->jnt_qposadr[id]] = q[leg][j];
        d->qvel[dof[leg][j]] = qd[leg][j];
        d->qacc[dof[leg][j]] = qdd[leg][j];
      }
    mj_inverse(mj.m, d);
    REQUIRE(d->ncon == 0);
    // The same motion a step h before and after (constant accelerations).
    auto motion = [&](int leg, double dt) {
      dlc::LegMotion x;
      x.trunk.pos = s.pos + dt * s.vel + 0.5 * dt * dt * acc;
      x.trunk.R = dlc::rotation_exp(dt * s.omega + 0.5 * dt * dt * alpha) * s.R;
      x.trunk.vel = s.vel + dt * acc;
      x.trunk.omega = s.omega + dt * alpha;
      x.q = q[leg] + dt * qd[leg] + 0.5 * dt * dt * qdd[leg];
      x.qd = qd[leg] + dt * qdd[leg];
      return x;
    };
    for (int leg = 0; leg < 4; ++leg) {
      INFO("leg " << kLegNames[leg]);
      const int foot =
          mj_name2id(mj.m, mjOBJ_GEOM, (std::string(kLegNames[leg]) + "_foot").c_str());
      std::vector<double> jac(3 * mj.m->nv);
      // The force acts at the sphere's lowest point (its contact with level ground).
      double contact[3] = {d->geom_xpos[3 * foot], d->geom_xpos[3 * foot + 1],
                           d->geom_xpos[3 * foot + 2] - mj.m->geom_size[3 * foot]};
      mj_jac(mj.m, d, jac.data(), nullptr, contact, mj.m->geom_bodyid[foot]);
      const Eigen::Vector3d tau = dlc::leg_inverse_dynamics(
          rm, leg, motion(leg, -h), motion(leg, 0), motion(leg, h), h, h, force[leg]);
      for (int j = 0; j < 3; ++j) {
        const int v = dof[leg][j];
        double jtf = 0;
        for (int k = 0; k < 3; ++k) jtf += jac[k * mj.m->nv + v] * force[leg][k];
        CHECK(tau[j] == Approx(d->qfrc_inverse[v] - jtf).margin(1e-4));
      }
    }
  }
  mj_deleteData(d);
}
#endif
