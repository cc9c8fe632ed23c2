// Independent verification of exported plan files (dlc.plan/2). dlc_plan writes the file; this test
// reads it back with nothing but the file's contents, the Mini Cheetah's leg formula and
// Newton–Euler: the whole robot's CoM c and angular momentum h are re-derived from each sample's
// trunk state, joint angles and rates and the file's links (its own kinematics, link velocities by
// finite differences), and the centroidal laws m c̈ = Σf + m g and ḣ = Σ (p_i − c) × f_i are
// integrated from the first sample with the exported forces and compared with them at every sample
// (in flight: c ballistic, h constant; p_i is the foot sphere's lowest point, foot_radius below
// foot_pos). Every sample is also checked against the physical limits, the leg kinematics (FK of q
// gives foot_pos) and the legs' dynamics (τ by Kane's equations from the links' motion and the
// ground force). No planner code is used here on purpose: the file must be right on its own.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.hpp"

namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using nlohmann::json;

// ---- Mini Cheetah leg geometry, independent of the planner's model code.
constexpr double kL1 = 0.062, kL2 = 0.209, kL3 = 0.195, kL4 = 0.004;
constexpr double kHipX = 0.19, kHipY = 0.049;
constexpr int kLegCount = 4;
const char* kLegNames[] = {"FR", "FL", "HR", "HL"};

double side_of(int leg) {
  return (leg == 0 || leg == 2) ? -1.0 : 1.0;  // FR, HR right (−1); FL, HL left (+1)
}
Vector3d hip_of(int leg) {
  return {leg < 2 ? kHipX : -kHipX, side_of(leg) * kHipY, 0.0};
}
Vector3d my_fk(int leg, const Vector3d& q) {
  const double s = side_of(leg);
  return {kL3 * std::sin(q[1] + q[2]) + kL2 * std::sin(q[1]),
          (kL1 + kL4) * s * std::cos(q[0]) + kL3 * std::sin(q[0]) * std::cos(q[1] + q[2]) +
              kL2 * std::cos(q[1]) * std::sin(q[0]),
          (kL1 + kL4) * s * std::sin(q[0]) - kL3 * std::cos(q[0]) * std::cos(q[1] + q[2]) -
              kL2 * std::cos(q[0]) * std::cos(q[1])};
}
Matrix3d my_rpy(const Vector3d& rpy) {
  const double r = rpy[0], p = rpy[1], y = rpy[2];
  Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  Ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  Rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

// ---- The whole robot from the file's robot.links, written here independently of the planner:
// each link in its own frame (the file's rule: left-leg data, right legs mirror y), frames built
// from the joint axes (abad about x, hip and knee about −y), link velocities by central
// differences of the kinematics along q̇.
struct LinkData {
  double m = 0;
  Vector3d com = Vector3d::Zero();
  Matrix3d I = Matrix3d::Zero();
};
struct Links {
  LinkData trunk, abad, thigh, shank;
  double l1 = 0, l2 = 0, l3 = 0, l4 = 0;
  Vector3d hip = Vector3d::Zero();
  Vector3d armature = Vector3d::Zero();  // per joint abad, hip, knee
  double foot_radius = 0;
  double mass() const { return trunk.m + 4 * (abad.m + thigh.m + shank.m); }
};
LinkData link_data(const json& j) {
  LinkData l;
  l.m = j["mass"].get<double>();
  for (int k = 0; k < 3; ++k) l.com[k] = j["com"][k].get<double>();
  const auto v = [&](int k) { return j["inertia"][k].get<double>(); };
  l.I << v(0), v(3), v(4), v(3), v(1), v(5), v(4), v(5), v(2);
  return l;
}
Links parse_links(const json& links) {
  Links L;
  const json& in = links["inertial"];
  L.trunk = link_data(in["trunk"]);
  L.abad = link_data(in["abad"]);
  L.thigh = link_data(in["thigh"]);
  L.shank = link_data(in["shank"]);
  L.l1 = links["abad_link"].get<double>();
  L.l2 = links["thigh"].get<double>();
  L.l3 = links["shank"].get<double>();
  L.l4 = links["knee_offset_y"].get<double>();
  for (int k = 0; k < 3; ++k) L.hip[k] = links["hip_offset"][k].get<double>();
  for (int k = 0; k < 3; ++k) L.armature[k] = links["armature"][k].get<double>();
  L.foot_radius = links["foot_radius"].get<double>();
  return L;
}
// One rigid body of the robot at joint angles q: mass, CoM and orientation in the trunk frame.
struct BodyPose {
  const LinkData* link;
  Vector3d com;
  Matrix3d R;
  bool mirrored;
};
std::vector<BodyPose> body_poses(const Links& L, const std::array<Vector3d, 4>& q) {
  std::vector<BodyPose> out;
  out.push_back({&L.trunk, L.trunk.com, Matrix3d::Identity(), false});
  const Matrix3d M = Vector3d(1, -1, 1).asDiagonal();
  for (int leg = 0; leg < 4; ++leg) {
    const double side = side_of(leg);
    const bool right = side < 0;
    const Vector3d O(leg < 2 ? L.hip.x() : -L.hip.x(), side * L.hip.y(), L.hip.z());
    const Matrix3d Ra = Eigen::AngleAxisd(q[leg][0], Vector3d::UnitX()).toRotationMatrix();
    const Matrix3d Rt = Ra * Eigen::AngleAxisd(q[leg][1], -Vector3d::UnitY()).toRotationMatrix();
    const Matrix3d Rs = Rt * Eigen::AngleAxisd(q[leg][2], -Vector3d::UnitY()).toRotationMatrix();
    const Vector3d Ot = O + Ra * Vector3d(0, side * L.l1, 0);
    const Vector3d Os = Ot + Rt * Vector3d(0, side * L.l4, -L.l2);
    const LinkData* links[3] = {&L.abad, &L.thigh, &L.shank};
    const Matrix3d* Rs_[3] = {&Ra, &Rt, &Rs};
    const Vector3d origins[3] = {O, Ot, Os};
    for (int k = 0; k < 3; ++k) {
      const Vector3d c = right ? Vector3d(M * links[k]->com) : links[k]->com;
      out.push_back({links[k], origins[k] + *Rs_[k] * c, *Rs_[k], right});
    }
  }
  return out;
}
struct WholeBody {
  Vector3d c, cdot, h;
  Matrix3d A;  // locked inertia about c, world
};
WholeBody whole_body(const Links& L, const Vector3d& pos, const Matrix3d& R, const Vector3d& vel,
                     const Vector3d& omega, const std::array<Vector3d, 4>& q,
                     const std::array<Vector3d, 4>& qd) {
  constexpr double h = 1e-6;
  std::array<Vector3d, 4> qf = q, qb = q;
  for (int l = 0; l < 4; ++l) qf[l] += h * qd[l], qb[l] -= h * qd[l];
  const auto now = body_poses(L, q), fwd = body_poses(L, qf), bwd = body_poses(L, qb);
  const Matrix3d M = Vector3d(1, -1, 1).asDiagonal();
  const double m = L.mass();
  WholeBody w;
  w.c = w.cdot = w.h = Vector3d::Zero();
  w.A = Matrix3d::Zero();
  std::vector<Vector3d> x(now.size()), xd(now.size());
  for (std::size_t k = 0; k < now.size(); ++k) {
    const Vector3d rdot = (fwd[k].com - bwd[k].com) / (2 * h);
    x[k] = pos + R * now[k].com;
    xd[k] = vel + omega.cross(R * now[k].com) + R * rdot;
    w.c += now[k].link->m * x[k] / m;
    w.cdot += now[k].link->m * xd[k] / m;
  }
  for (std::size_t k = 0; k < now.size(); ++k) {
    const LinkData& l = *now[k].link;
    const Matrix3d Ilink = now[k].mirrored ? Matrix3d(M * l.I * M) : l.I;
    const Matrix3d Iw = R * now[k].R * Ilink * now[k].R.transpose() * R.transpose();
    // The link's spin relative to the trunk: vee of Ṙ_k R_kᵀ (trunk frame).
    const Matrix3d W = (fwd[k].R - bwd[k].R) / (2 * h) * now[k].R.transpose();
    const Vector3d w_rel(W(2, 1), W(0, 2), W(1, 0));
    const Vector3d d = x[k] - w.c;
    w.h += Iw * (omega + R * w_rel) + l.m * d.cross(xd[k] - w.cdot);
    w.A += Iw + l.m * (d.squaredNorm() * Matrix3d::Identity() - d * d.transpose());
  }
  return w;
}

// ---- A leg's motor torques by Kane's equations, from its own links (not the planner's
// Euler-about-the-joints form): for each joint j,
//   τ_j = Σ_k ∂ẋ_k/∂q̇_j · m_k (a_k − g) + ∂ω_k/∂q̇_j · (I_k α_k + ω_k × I_k ω_k) + arm_j q̈_j
//         − ∂v_p/∂q̇_j · f,
// p the point of the shank on the ground (foot_radius below the foot centre) where the ground
// pushes with f. Partial velocities by finite differences in q; the links' accelerations by
// central differences of their velocities over the neighbouring samples.
struct LinkMotion {
  std::array<Vector3d, 3> x, v, w;  // world CoM, its velocity, angular velocity
  std::array<Matrix3d, 3> I;        // world inertia about the CoM
};
LinkMotion leg_links(const Links& L, int leg, const Vector3d& pos, const Matrix3d& R,
                     const Vector3d& vel, const Vector3d& omega, const std::array<Vector3d, 4>& q,
                     const std::array<Vector3d, 4>& qd) {
  constexpr double h = 1e-6;
  std::array<Vector3d, 4> qf = q, qb = q;
  qf[leg] += h * qd[leg];
  qb[leg] -= h * qd[leg];
  const auto now = body_poses(L, q), fwd = body_poses(L, qf), bwd = body_poses(L, qb);
  const Matrix3d M = Vector3d(1, -1, 1).asDiagonal();
  LinkMotion out;
  for (int k = 0; k < 3; ++k) {
    const std::size_t b = 1 + 3 * leg + k;
    const Vector3d rdot = (fwd[b].com - bwd[b].com) / (2 * h);
    const Matrix3d W = (fwd[b].R - bwd[b].R) / (2 * h) * now[b].R.transpose();
    out.x[k] = pos + R * now[b].com;
    out.v[k] = vel + omega.cross(R * now[b].com) + R * rdot;
    out.w[k] = omega + R * Vector3d(W(2, 1), W(0, 2), W(1, 0));
    const Matrix3d Ilink = now[b].mirrored ? Matrix3d(M * now[b].link->I * M) : now[b].link->I;
    out.I[k] = R * now[b].R * Ilink * now[b].R.transpose() * R.transpose();
  }
  return out;
}
// ∂ẋ_k/∂q̇_j and ∂ω_k/∂q̇_j (world) of leg `leg`'s links, and ∂v_p/∂q̇_j of its ground point.
struct Partials {
  std::array<Matrix3d, 3> dx, dw;  // column j
  Matrix3d dp;
};
Partials leg_partials(const Links& L, int leg, const Matrix3d& R,
                      const std::array<Vector3d, 4>& q) {
  constexpr double h = 1e-6;
  Partials P;
  const auto now = body_poses(L, q);
  const Matrix3d& Rs = now[3 + 3 * leg].R;  // the shank (trunk frame)
  const Vector3d down = -L.foot_radius * (R.transpose() * Vector3d::UnitZ());
  auto ground_point = [&](const std::array<Vector3d, 4>& qq) {
    const Matrix3d Rs_q = body_poses(L, qq)[3 + 3 * leg].R;
    return Vector3d(hip_of(leg) + my_fk(leg, qq[leg]) + Rs_q * Rs.transpose() * down);
  };
  for (int j = 0; j < 3; ++j) {
    std::array<Vector3d, 4> qf = q, qb = q;
    qf[leg][j] += h;
    qb[leg][j] -= h;
    const auto fwd = body_poses(L, qf), bwd = body_poses(L, qb);
    for (int k = 0; k < 3; ++k) {
      const std::size_t b = 1 + 3 * leg + k;
      P.dx[k].col(j) = R * (fwd[b].com - bwd[b].com) / (2 * h);
      const Matrix3d W = (fwd[b].R - bwd[b].R) / (2 * h) * now[b].R.transpose();
      P.dw[k].col(j) = R * Vector3d(W(2, 1), W(0, 2), W(1, 0));
    }
    P.dp.col(j) = R * (ground_point(qf) - ground_point(qb)) / (2 * h);
  }
  return P;
}

// ---- The jump plane and the ground, from the file's `terrain` (docs/plan-format.md).
struct Rect {
  double u0, u1, z0, z1;
};
struct Plane {
  Vector3d eu{1, 0, 0}, a{0, 1, 0};  // direction and rotation axis a = e_z × e_u
  double ground_start = 0, ground_land = 0;
  bool has_edge = false;
  double edge = 0;
  int land_side = 1;
  std::vector<Rect> obstacles;
  double u(const Vector3d& p) const { return p.dot(eu); }
  bool landing_side(double u) const { return has_edge && land_side * (u - edge) >= 0; }
  double ground(double u) const {
    return has_edge ? (landing_side(u) ? ground_land : ground_start) : ground_start;
  }
  // Depth of a world point below the ground at its u or inside an obstacle (0 when clear).
  double penetration(const Vector3d& p) const {
    const double uu = u(p), z = p.z();
    double depth = std::max(0.0, ground(uu) - z);
    for (const Rect& r : obstacles)
      if (uu > r.u0 && uu < r.u1 && z > r.z0 && z < r.z1)
        depth = std::max(depth, std::min({uu - r.u0, r.u1 - uu, z - r.z0, r.z1 - z}));
    return depth;
  }
};

Plane parse_plane(const json& d) {
  Plane p;
  if (!d.contains("terrain") || d["terrain"].is_null()) return p;
  const json& t = d["terrain"];
  REQUIRE(t.is_object());
  if (t.contains("direction")) {
    REQUIRE(t["direction"].size() == 2u);
    const Eigen::Vector2d e(t["direction"][0].get<double>(), t["direction"][1].get<double>());
    CHECK(std::abs(e.norm() - 1) < 1e-3);
    p.eu = Vector3d(e.x(), e.y(), 0).normalized();
    if (t.contains("heading")) {
      const double h = t["heading"].get<double>();
      CHECK(std::abs(std::remainder(std::atan2(e.y(), e.x()) - h, 2 * M_PI)) < 1e-3);
    }
  } else if (t.contains("heading")) {
    const double h = t["heading"].get<double>();
    p.eu = Vector3d(std::cos(h), std::sin(h), 0);
  }
  // A "3d" plane turns the body about the vertical (a yaw spin); otherwise a = e_z × e_u.
  const bool vertical = t.contains("plane") && t["plane"] == "3d";
  p.a = vertical ? Vector3d::UnitZ() : Vector3d::UnitZ().cross(p.eu);
  if (t.contains("ground_start")) p.ground_start = t["ground_start"].get<double>();
  if (t.contains("ground_land")) p.ground_land = t["ground_land"].get<double>();
  if (t.contains("edge") && !t["edge"].is_null()) {
    p.has_edge = true;
    p.edge = t["edge"].get<double>();
  }
  if (p.ground_start != p.ground_land) CHECK(p.has_edge);
  if (t.contains("land_side")) p.land_side = t["land_side"].get<int>();
  CHECK((p.land_side == 1 || p.land_side == -1));
  if (t.contains("obstacles"))
    for (const json& o : t["obstacles"])
      p.obstacles.push_back({o["u"][0].get<double>(), o["u"][1].get<double>(),
                             o["z"][0].get<double>(), o["z"][1].get<double>()});
  return p;
}

// ---- Parsed file.
struct Sample {
  double t = 0;
  Vector3d base, rpy, vel, omega;  // the trunk frame
  Matrix3d R;                      // from base_quat
  Vector3d com, com_vel, h;        // the whole robot, as exported
  std::array<int, kLegCount> contact{};
  std::array<Vector3d, kLegCount> foot, grf;
  std::array<Vector3d, kLegCount> q, qd, tau;
};
struct PhaseInfo {
  std::string name;
  double start = 0, end = 0;
  std::array<int, kLegCount> contact{};
};
struct PlanFile {
  json doc;
  double dt = 0, mass = 0, mu = 0, gravity = 9.81, vel_limit = 0;
  double foot_radius = 0;  // robot.links.foot_radius
  Vector3d torque_limit, joint_min, joint_max;
  Plane plane;
  double plane_inertia = 0;  // the stance inertia about a, recomputed from links (see below)
  std::vector<PhaseInfo> phases;
  std::vector<Sample> samples;
};

Vector3d vec3(const json& j) {
  REQUIRE(j.is_array());
  REQUIRE(j.size() == 3u);
  for (const auto& v : j) REQUIRE(v.is_number());
  return {j[0].get<double>(), j[1].get<double>(), j[2].get<double>()};
}

void require_keys(const json& j, const std::vector<std::string>& keys, const std::string& where) {
  for (const std::string& k : keys) {
    INFO("key '" << k << "' in " << where);
    REQUIRE(j.contains(k));
  }
}

PlanFile parse(const std::string& text) {
  PlanFile f;
  f.doc = json::parse(text);
  const json& d = f.doc;
  require_keys(d,
               {"schema", "motion", "target", "feasible", "fitness", "violated_group", "stats",
                "d_res", "phases", "robot", "dt", "samples"},
               "plan");
  CHECK(d["schema"] == "dlc.plan/2");
  require_keys(d["target"], {"x", "y", "z", "roll", "pitch", "yaw", "apex"}, "target");
  require_keys(
      d["stats"],
      {"solve_ms", "generations", "evaluations", "seed", "threads", "warm_start", "library_entry"},
      "stats");
  require_keys(d["robot"],
               {"mass", "mu", "torque_limits", "velocity_limit", "joint_min", "joint_max", "links"},
               "robot");
  REQUIRE(d["feasible"].is_boolean());
  REQUIRE(d["fitness"].is_number());
  REQUIRE((d["violated_group"].is_null() || d["violated_group"].is_string()));
  CHECK(d["violated_group"].is_null() == d["feasible"].get<bool>());
  REQUIRE(d["d_res"].is_array());
  REQUIRE(d["d_res"].size() == 12u);
  const json& r = d["robot"];
  f.mass = r["mass"].get<double>();
  f.foot_radius = r["links"]["foot_radius"].get<double>();
  f.mu = r["mu"].get<double>();
  f.torque_limit = vec3(r["torque_limits"]);
  f.vel_limit = r["velocity_limit"].get<double>();
  f.joint_min = vec3(r["joint_min"]);
  f.joint_max = vec3(r["joint_max"]);
  if (r.contains("gravity")) f.gravity = r["gravity"].get<double>();
  f.dt = d["dt"].get<double>();
  f.plane = parse_plane(d);
  REQUIRE(d["phases"].is_array());
  for (const json& p : d["phases"]) {
    require_keys(p, {"name", "start", "end", "contact"}, "phase");
    PhaseInfo ph;
    ph.name = p["name"].get<std::string>();
    ph.start = p["start"].get<double>();
    ph.end = p["end"].get<double>();
    REQUIRE(p["contact"].size() == 4u);
    for (int l = 0; l < kLegCount; ++l) ph.contact[l] = p["contact"][l].get<int>();
    f.phases.push_back(ph);
  }
  REQUIRE(d["samples"].is_array());
  for (const json& s : d["samples"]) {
    require_keys(s,
                 {"t", "base_pos", "base_rpy", "base_quat", "base_vel", "base_omega", "com_pos",
                  "com_vel", "h_ang", "contact", "foot_pos", "grf", "q", "qd", "tau"},
                 "sample");
    Sample x;
    x.t = s["t"].get<double>();
    x.base = vec3(s["base_pos"]);
    x.rpy = vec3(s["base_rpy"]);
    REQUIRE(s["base_quat"].size() == 4u);
    const Eigen::Quaterniond quat(s["base_quat"][0].get<double>(), s["base_quat"][1].get<double>(),
                                  s["base_quat"][2].get<double>(), s["base_quat"][3].get<double>());
    CHECK(std::abs(quat.norm() - 1) < 1e-9);
    x.R = quat.normalized().toRotationMatrix();
    x.vel = vec3(s["base_vel"]);
    x.omega = vec3(s["base_omega"]);
    x.com = vec3(s["com_pos"]);
    x.com_vel = vec3(s["com_vel"]);
    x.h = vec3(s["h_ang"]);
    REQUIRE(s["contact"].size() == 4u);
    REQUIRE(s["foot_pos"].size() == 4u);
    REQUIRE(s["grf"].size() == 4u);
    REQUIRE(s["q"].size() == 12u);
    REQUIRE(s["qd"].size() == 12u);
    REQUIRE(s["tau"].size() == 12u);
    for (int l = 0; l < kLegCount; ++l) {
      x.contact[l] = s["contact"][l].get<int>();
      x.foot[l] = vec3(s["foot_pos"][l]);
      x.grf[l] = vec3(s["grf"][l]);
      for (int j = 0; j < 3; ++j) {
        x.q[l][j] = s["q"][3 * l + j].get<double>();
        x.qd[l][j] = s["qd"][3 * l + j].get<double>();
        x.tau[l][j] = s["tau"][3 * l + j].get<double>();
      }
    }
    f.samples.push_back(x);
  }
  return f;
}

// Constraint group rank of the file's violated_group name; 0 when unknown.
int group_rank(const std::string& name) {
  if (name.find("reach") != std::string::npos) return 1;
  if (name.find("config") != std::string::npos) return 2;
  if (name.find("contact") != std::string::npos || name.find("friction") != std::string::npos)
    return 3;
  if (name.find("actuator") != std::string::npos || name.find("torque") != std::string::npos)
    return 4;
  if (name.find("flight") != std::string::npos || name.find("clearance") != std::string::npos)
    return 5;
  return 0;
}

// ---- Per-phase force model fitted to the exported samples: each contact foot's force is a
// polynomial of degree ≤ 2 in time during a stance phase (docs/planner.md).
struct PhaseForces {
  double start = 0, end = 0;
  std::array<bool, kLegCount> contact{};
  std::array<Vector3d, kLegCount> foot;
  std::array<Eigen::MatrixXd, kLegCount> coef;  // row = component, column = power of s
  double max_residual = 0;
  Vector3d force(int leg, double t) const {
    const double s = (t - start) / (end - start);
    Eigen::VectorXd powers(coef[leg].cols());
    double v = 1.0;
    for (int k = 0; k < powers.size(); ++k, v *= s) powers[k] = v;
    return coef[leg] * powers;
  }
};

// degree 2: the paper's force parametrisation (per foot). A yaw spin's level-keeping split of the
// vertical force multiplies the CoM path by the forces, so its per-foot forces are of degree 5.
PhaseForces fit_phase(const PlanFile& f, const PhaseInfo& ph, int degree = 2) {
  PhaseForces pf;
  pf.start = ph.start;
  pf.end = ph.end;
  std::vector<const Sample*> in;
  for (const Sample& s : f.samples)
    if (s.t >= ph.start - 1e-12 && s.t < ph.end - 1e-12) in.push_back(&s);
  REQUIRE(in.size() >= 5u);
  Eigen::MatrixXd A(in.size(), degree + 1);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double s = (in[i]->t - ph.start) / (ph.end - ph.start);
    double v = 1.0;
    for (int k = 0; k <= degree; ++k, v *= s) A(i, k) = v;
  }
  const auto qr = A.colPivHouseholderQr();
  for (int l = 0; l < kLegCount; ++l) {
    pf.contact[l] = ph.contact[l] != 0;
    pf.foot[l] = in.front()->foot[l];
    pf.coef[l] = Eigen::MatrixXd::Zero(3, degree + 1);
    if (!pf.contact[l]) continue;
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd b(in.size());
      for (std::size_t i = 0; i < in.size(); ++i) b[i] = in[i]->grf[l][c];
      const Eigen::VectorXd x = qr.solve(b);
      pf.coef[l].row(c) = x.transpose();
      pf.max_residual = std::max(pf.max_residual, (A * x - b).cwiseAbs().maxCoeff());
    }
  }
  return pf;
}

// The whole robot's centroidal state (CoM, its velocity, angular momentum about it), integrated
// with RK4 from the fitted foot forces: m c̈ = Σ f + m g, ḣ = Σ (p − c) × f (no forces: flight).
struct Centroid {
  Vector3d c, v, h;
};

Centroid rk4(const PlanFile& f, const PhaseForces* ph, Centroid b, double t0, double t1) {
  if (t1 <= t0) return b;
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / 1e-5)));
  const double h = (t1 - t0) / n;
  auto deriv = [&](double t, const Centroid& y) {
    Vector3d F = Vector3d::Zero(), M = Vector3d::Zero();
    for (int l = 0; ph && l < kLegCount; ++l) {
      if (!ph->contact[l]) continue;
      const Vector3d fl = ph->force(l, t);
      F += fl;
      // The ground pushes at the foot sphere's lowest point.
      M += (ph->foot[l] - Vector3d(0, 0, f.foot_radius) - y.c).cross(fl);
    }
    return Centroid{y.v, F / f.mass - Vector3d(0, 0, f.gravity), M};
  };
  auto step = [](const Centroid& y, double s, const Centroid& d) {
    return Centroid{y.c + s * d.c, y.v + s * d.v, y.h + s * d.h};
  };
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    const Centroid k1 = deriv(t, b);
    const Centroid k2 = deriv(t + h / 2, step(b, h / 2, k1));
    const Centroid k3 = deriv(t + h / 2, step(b, h / 2, k2));
    const Centroid k4 = deriv(t + h, step(b, h, k3));
    b.c += h / 6 * (k1.c + 2 * k2.c + 2 * k3.c + k4.c);
    b.v += h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v);
    b.h += h / 6 * (k1.h + 2 * k2.h + 2 * k3.h + k4.h);
  }
  return b;
}

struct Tally {
  int checked = 0, failed = 0;
  double worst = 0;
  std::string first;
  void add(bool ok, double amount, const std::string& where) {
    ++checked;
    if (!ok) {
      if (failed++ == 0) first = where;
      worst = std::max(worst, amount);
    }
  }
  std::string report(const char* what) const {
    std::ostringstream s;
    s << what << ": " << failed << " of " << checked << " checks fail";
    if (failed) s << ", worst excess " << worst << ", first at " << first;
    return s.str();
  }
};

std::string at(const Sample& s, int leg) {
  std::ostringstream o;
  o << "t=" << s.t << " " << kLegNames[leg];
  return o.str();
}

// Where a time falls: the phase it is in before the stance phases' ends, else 2 (flight).
int phase_of(const PlanFile& f, double t) {
  for (int i = 0; i < 2; ++i)
    if (t < f.phases[i].end - 1e-12) return i;
  return 2;
}

// Constraint groups ranked above a plan's violated one (rank) hold; a feasible plan's all (rank 6).
bool group_holds(int rank, int group) {
  return group < rank;
}

// A plane turned about the vertical, its axis along none of the world's.
bool is_turned_plane(const Vector3d& a) {
  return std::abs(a.x()) < 1 - 1e-9 && std::abs(a.y()) < 1 - 1e-9 && std::abs(a.z()) < 1 - 1e-9;
}

// The file's motion and feasibility, which dlc_plan's exit code says too. Returns the rank of
// group_holds.
int check_feasibility(const PlanFile& f, const std::string& motion, int exit_code) {
  const json& d = f.doc;
  CHECK(d["motion"] == motion);
  const bool feasible = d["feasible"].get<bool>();
  CHECK(feasible == (exit_code == 0));
  // Every target checked here (the catalogue's defaults and a few range ends) is one the planner
  // must solve: an infeasible plan is a failure, not a warning (the checks below still say which
  // groups hold).
  CHECK(feasible);
  const std::string violated = feasible ? "" : d["violated_group"].get<std::string>();
  // Groups ranked above the violated one are satisfied; a feasible plan satisfies all.
  const int rank = feasible ? 6 : group_rank(violated);
  if (!feasible)
    WARN(motion << " is infeasible (best effort, violated group '" << violated
                << "'): checking only the groups above it, the dynamics and the kinematics");
  return rank;
}

// ---- Robot block and timing: one mass, the sum of the links (Cheetah-Software's model with
// its rotors: 8.912 kg, the paper's 9 kg to 1 %). Returns the file's links.
Links check_robot_block(const PlanFile& f) {
  const json& d = f.doc;
  const json& links = d["robot"]["links"];
  require_keys(links, {"hip_offset", "abad_link", "knee_offset_y", "thigh", "shank", "inertial"},
               "robot.links");
  for (const char* link : {"trunk", "abad", "thigh", "shank"})
    require_keys(links["inertial"][link], {"mass", "com", "inertia"},
                 std::string("robot.links.inertial.") + link);
  Links L = parse_links(links);
  CHECK(f.mass == Approx(L.mass()).epsilon(1e-12));
  CHECK(f.mass == Approx(8.912).margin(1e-3));
  CHECK(f.dt == Approx(0.002));
  for (int j = 0; j < 3; ++j) CHECK(f.joint_min[j] < f.joint_max[j]);
  // The file's leg geometry is the one of my FK.
  CHECK(links["abad_link"].get<double>() == Approx(kL1));
  CHECK(links["knee_offset_y"].get<double>() == Approx(kL4));
  CHECK(links["thigh"].get<double>() == Approx(kL2));
  CHECK(links["shank"].get<double>() == Approx(kL3));
  CHECK(vec3(links["hip_offset"]).isApprox(Vector3d(kHipX, kHipY, 0.0)));
  return L;
}

// ---- Phases: contiguous from 0, consistent with d_res durations. Returns d_res.
std::vector<double> check_phases(const PlanFile& f) {
  const json& d = f.doc;
  REQUIRE(f.phases.size() == 3u);
  std::vector<double> dres;
  for (const json& v : d["d_res"]) dres.push_back(v.get<double>());
  const double T1 = dres[9], T2 = dres[10], T3 = dres[11];
  CHECK(f.phases[0].start == Approx(0.0).margin(1e-12));
  CHECK(f.phases[0].end == Approx(T1).margin(1e-9));
  CHECK(f.phases[1].start == Approx(f.phases[0].end).margin(1e-12));
  CHECK(f.phases[1].end == Approx(T1 + T2).margin(1e-9));
  CHECK(f.phases[2].start == Approx(f.phases[1].end).margin(1e-12));
  CHECK(f.phases[2].end == Approx(T1 + T2 + T3).margin(1e-9));
  return dres;
}

// ---- Samples: one per dt from 0 to touchdown t3, the last one exactly at touchdown.
void check_sample_times(const PlanFile& f, double t3) {
  const std::size_t n = f.samples.size();
  const std::size_t expected = static_cast<std::size_t>(std::ceil(t3 / f.dt - 1e-9)) + 1;
  REQUIRE(n == expected);
  for (std::size_t k = 0; k + 1 < n; ++k) CHECK(f.samples[k].t == Approx(k * f.dt).margin(1e-12));
  CHECK(f.samples.back().t == Approx(t3).margin(1e-12));
  const double last_step = f.samples[n - 1].t - f.samples[n - 2].t;
  CHECK(last_step > 0);
  CHECK(last_step <= f.dt + 1e-12);
}

// ---- Contact schedule by the plane: the "rear" pair is the pair of start feet at smaller u.
// It pushes last (four_then_rear), the other pair does in the rear jump (four_then_front),
// all four do in the vertical jump. Returns which legs are the rear pair.
std::array<bool, 4> check_contact_schedule(const PlanFile& f, const std::string& motion) {
  const Plane& plane = f.plane;
  const Sample& s0 = f.samples.front();
  std::array<int, 4> by_u{0, 1, 2, 3};
  std::sort(by_u.begin(), by_u.end(),
            [&](int i, int j) { return plane.u(s0.foot[i]) < plane.u(s0.foot[j]); });
  std::array<bool, 4> rear{};
  rear[by_u[0]] = rear[by_u[1]] = true;
  {
    INFO("pairs are separated along e_u: u = " << plane.u(s0.foot[by_u[1]]) << " < "
                                               << plane.u(s0.foot[by_u[2]]));
    CHECK(plane.u(s0.foot[by_u[2]]) - plane.u(s0.foot[by_u[1]]) > 0.05);
  }
  std::array<int, 4> push{};
  for (int l = 0; l < kLegCount; ++l)
    push[l] = (motion == "vertical_jump" || motion == "yaw_spin" || motion == "window_jump")
                  ? 1
                  : (motion == "rear_jump" ? !rear[l] : rear[l]);
  CHECK(f.phases[0].contact == (std::array<int, 4>{1, 1, 1, 1}));
  {
    INFO("push pair " << push[0] << push[1] << push[2] << push[3]);
    CHECK(f.phases[1].contact == push);
  }
  CHECK(f.phases[2].contact == (std::array<int, 4>{0, 0, 0, 0}));
  for (const Sample& s : f.samples) {
    INFO("t = " << s.t);
    CHECK(s.contact == f.phases[phase_of(f, s.t)].contact);
  }
  return rear;
}

// ---- The whole robot re-derived from each sample's trunk state and joints: the exported CoM,
// its velocity, the angular momentum and the attitude are its. Returns it per sample.
std::vector<WholeBody> check_whole_body(const PlanFile& f, const Links& L) {
  const std::size_t n = f.samples.size();
  std::vector<WholeBody> wb(n);
  Tally com_field, vel_field, h_field, attitude_field;
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = f.samples[i];
    wb[i] = whole_body(L, s.base, s.R, s.vel, s.omega, s.q, s.qd);
    const std::string where = at(s, 0);
    com_field.add((wb[i].c - s.com).norm() < 1e-6, (wb[i].c - s.com).norm(), where);
    vel_field.add((wb[i].cdot - s.com_vel).norm() < 1e-4, (wb[i].cdot - s.com_vel).norm(), where);
    h_field.add((wb[i].h - s.h).norm() < 1e-4, (wb[i].h - s.h).norm(), where);
    // The exported roll-pitch-yaw is the quaternion's attitude (with the plane's angle unwrapped).
    const double e = Eigen::AngleAxisd(my_rpy(s.rpy).transpose() * s.R).angle();
    attitude_field.add(std::abs(e) < 1e-6, std::abs(e), where);
  }
  {
    INFO(com_field.report("com_pos = the CoM of trunk and links"));
    CHECK(com_field.failed == 0);
  }
  {
    INFO(vel_field.report("com_vel = its velocity"));
    CHECK(vel_field.failed == 0);
  }
  {
    INFO(h_field.report("h_ang = the angular momentum about it"));
    CHECK(h_field.failed == 0);
  }
  {
    INFO(attitude_field.report("base_rpy = base_quat"));
    CHECK(attitude_field.failed == 0);
  }
  return wb;
}

// ---- Start at rest in the stand, trunk above the world origin. Returns the momentum angle's
// inertia: the standing robot's composite inertia about the plane axis a.
double check_start_at_rest(const PlanFile& f, const std::vector<WholeBody>& wb) {
  const json& d = f.doc;
  const Sample& s0 = f.samples.front();
  const Vector3d& a = f.plane.a;
  CHECK(s0.vel.norm() < 1e-9);
  CHECK(s0.omega.norm() < 1e-9);
  CHECK(wb[0].cdot.norm() < 1e-9);
  CHECK(wb[0].h.norm() < 1e-9);
  CHECK(std::hypot(s0.base.x(), s0.base.y()) < 1e-9);
  REQUIRE(d.contains("plane_inertia"));
  const double plane_inertia = a.dot(wb[0].A * a);
  CHECK(d["plane_inertia"].get<double>() == Approx(plane_inertia).epsilon(1e-6));
  return plane_inertia;
}

// Outside a turned plane the forces turn the robot about a alone: h stays along a.
void check_h_along_axis(const PlanFile& f, const std::vector<WholeBody>& wb) {
  const Vector3d& a = f.plane.a;
  if (is_turned_plane(a)) return;
  Tally along;
  for (std::size_t i = 0; i < f.samples.size(); ++i) {
    const double off = (wb[i].h - wb[i].h.dot(a) * a).norm();
    along.add(off < 1e-6, off, at(f.samples[i], 0));
  }
  INFO(along.report("h along the plane axis"));
  CHECK(along.failed == 0);
}

// Each stance phase's per-foot forces fitted by polynomials (the transformation's are quadratic;
// a turned plane's internal forces follow the body's turn: a high-degree fit).
struct StanceFits {
  PhaseForces p1, p2;
  double fit_tolerance;  // N (the weight is 87 N)
};

StanceFits fit_stance_forces(const PlanFile& f) {
  const Vector3d& a = f.plane.a;
  const bool vertical_axis = a.z() > 1 - 1e-9;
  const bool turned_plane = is_turned_plane(a);
  const int degree = vertical_axis ? 5 : (turned_plane ? 10 : 2);
  const double fit_tolerance = turned_plane ? 1e-2 : 1e-6;
  return {fit_phase(f, f.phases[0], degree), fit_phase(f, f.phases[1], degree), fit_tolerance};
}

// The centroidal laws integrated from the start with the fitted forces: at every sample, and at
// the waypoints of d_res (t1/2, t1, t2) with the momentum angle Θ = ∫ h·a / I_p.
struct LawRun {
  std::vector<Centroid> law;  // per sample
  std::array<Centroid, 3> at_waypoints;
  std::array<double, 3> theta_waypoints{};
};

LawRun integrate_laws(const PlanFile& f, const PhaseForces& p1, const PhaseForces& p2,
                      const WholeBody& start, double plane_inertia) {
  const std::size_t n = f.samples.size();
  const Vector3d& a = f.plane.a;
  const PhaseForces* by_phase[3] = {&p1, &p2, nullptr};
  LawRun r;
  r.law.resize(n);
  Centroid y{start.c, start.cdot, start.h};
  double t = 0, theta_m = 0;
  const double wp_times[3] = {0.5 * f.phases[0].end, f.phases[0].end, f.phases[1].end};
  std::vector<double> events;
  for (const Sample& s : f.samples) events.push_back(s.t);
  for (double w : wp_times) events.push_back(w);
  std::sort(events.begin(), events.end());
  std::size_t k = 0;
  for (double e : events) {
    // Step through the phases up to e, stopping at each phase end.
    while (t < e - 1e-15) {
      const int ph = phase_of(f, t + 1e-12);
      const double stop = std::min(e, f.phases[ph].end);
      const Centroid before = y;
      y = rk4(f, by_phase[ph], y, t, stop);
      theta_m += 0.5 * (stop - t) * (before.h + y.h).dot(a) / plane_inertia;
      t = stop;
    }
    for (int w = 0; w < 3; ++w)
      if (e == wp_times[w]) r.at_waypoints[w] = y, r.theta_waypoints[w] = theta_m;
    while (k < n && std::abs(f.samples[k].t - e) < 1e-12) r.law[k++] = y;
  }
  return r;
}

// The integrated laws' largest distances from the re-derived whole robot, and the line saying so.
struct LawErrors {
  double err_c = 0, err_v = 0, err_h = 0;
  std::string text;
};

LawErrors law_errors(const PlanFile& f, const LawRun& laws, const std::vector<WholeBody>& wb,
                     double plane_inertia, const std::string& motion, const std::string& args) {
  const std::vector<Centroid>& law = laws.law;
  double err_c = 0, err_v = 0, err_h = 0;
  std::string worst_at;
  for (std::size_t i = 0; i < f.samples.size(); ++i) {
    err_c = std::max(err_c, (law[i].c - wb[i].c).norm());
    err_v = std::max(err_v, (law[i].v - wb[i].cdot).norm());
    const double eh = (law[i].h - wb[i].h).norm() / plane_inertia;
    if (eh > err_h) err_h = eh, worst_at = at(f.samples[i], 0);
  }
  std::ostringstream errors;
  errors << motion << " " << args << ": integrated laws vs the re-derived whole robot: |dc| "
         << err_c << " m, |dc'| " << err_v << " m/s, |dh|/I_p " << err_h << " rad/s (at "
         << worst_at << ")";
  return {err_c, err_v, err_h, errors.str()};
}

// The waypoints of d_res are the whole robot's CoM (u, z) and momentum angle at t1/2, t1, t2.
void check_waypoints(const PlanFile& f, const LawRun& laws, const std::vector<double>& dres) {
  const Plane& plane = f.plane;
  const std::array<Centroid, 3>& at_waypoints = laws.at_waypoints;
  const std::array<double, 3>& theta_waypoints = laws.theta_waypoints;
  for (int w = 0; w < 3; ++w) {
    INFO("waypoint " << w << ": (" << plane.u(at_waypoints[w].c) << ", " << at_waypoints[w].c.z()
                     << ", " << theta_waypoints[w] << ") vs d_res (" << dres[3 * w] << ", "
                     << dres[3 * w + 1] << ", " << dres[3 * w + 2] << ")");
    CHECK(std::abs(plane.u(at_waypoints[w].c) - dres[3 * w]) < 2e-3);
    CHECK(std::abs(at_waypoints[w].c.z() - dres[3 * w + 1]) < 2e-3);
    CHECK(std::abs(theta_waypoints[w] - dres[3 * w + 2]) < 5e-3);
  }
}

// The trunk lands at the target pose (its roll, pitch, yaw target_rpy). Returns how far the trunk
// is turned off the plane axis (rad).
double check_touchdown_pose(const PlanFile& f, const Vector3d& target_rpy, int rank) {
  const json& target = f.doc["target"];
  const Sample& last = f.samples.back();
  const Vector3d& a = f.plane.a;
  // (The CoM lands where the target trunk in the landing pose puts it; the trunk may be turned
  // off the plane axis by the legs' momentum, up to the 0.15 rad of group 5, which moves it by
  // that turn of the CoM offset, a few millimetres.)
  CHECK(std::abs(last.base.x() - target["x"].get<double>()) < 5e-3);
  CHECK(std::abs(last.base.y() - target["y"].get<double>()) < 5e-3);
  CHECK(std::abs(last.base.z() - target["z"].get<double>()) < 5e-3);
  // About the plane axis the trunk's angle reaches the target (unwrapped: a back-flip −2π).
  const Matrix3d R_target = my_rpy(target_rpy);
  const Eigen::AngleAxisd turn(R_target.transpose() * last.R);
  const Vector3d w = turn.angle() * turn.axis();
  CHECK(std::abs(w.dot(a)) < 2e-3);
  const double off_axis = (w - w.dot(a) * a).norm();
  if (group_holds(rank, 5)) CHECK(off_axis < 0.15 + 1e-6);
  return off_axis;
}

// An apex target is the whole robot's CoM's, ballistic from the first flight sample.
void check_apex(const PlanFile& f, const std::vector<WholeBody>& wb) {
  const json& target = f.doc["target"];
  if (!target["apex"].is_number()) return;
  const std::size_t n = f.samples.size();
  const std::size_t first_flight = [&] {
    std::size_t i = 0;
    while (i < n && phase_of(f, f.samples[i].t) < 2) ++i;
    return i;
  }();
  REQUIRE(first_flight < n);
  const WholeBody& w = wb[first_flight];
  const double apex = w.c.z() + w.cdot.z() * w.cdot.z() / (2 * f.gravity);
  CHECK(std::abs(apex - target["apex"].get<double>()) < 0.02);
}

// ---- Per-sample limits, contact, kinematics and statics, tallied over every sample and leg.
struct SampleTallies {
  Tally unilateral, friction, swing_force, foot_still, foot_ground, fk, dynamics;
  double worst_dynamics = 0;
  Tally stance_range, stance_torque, stance_speed, swing_range, swing_speed, qd_consistent,
      swing_clear, landing;
  std::array<Vector3d, kLegCount> stance_foot;  // where each leg's foot first stood
  std::array<bool, kLegCount> stance_seen{};
};

// A stance leg: its force in the friction cone, its foot fixed on the start ground, its joints
// within their range and limits.
void tally_stance_leg(const PlanFile& f, const Sample& s, int l, const std::string& where,
                      SampleTallies* t) {
  const Plane& plane = f.plane;
  const Vector3d& fl = s.grf[l];
  t->unilateral.add(fl.z() >= -1e-4 * f.mass * f.gravity, -fl.z(), where);
  const double ft = std::hypot(fl.x(), fl.y());
  t->friction.add(ft <= f.mu * fl.z() + 1e-6, ft - f.mu * fl.z(), where);
  // The stance foot is fixed on the start ground, on the start side of the edge.
  if (!t->stance_seen[l]) {
    t->stance_seen[l] = true;
    t->stance_foot[l] = s.foot[l];
  }
  t->foot_still.add((s.foot[l] - t->stance_foot[l]).norm() < 1e-9,
                    (s.foot[l] - t->stance_foot[l]).norm(), where);
  const double dz = std::abs(s.foot[l].z() - plane.ground_start);
  const bool start_side = !plane.landing_side(plane.u(s.foot[l]));
  t->foot_ground.add(dz < 1e-9 && start_side, dz, where);

  for (int j = 0; j < 3; ++j) {
    const double lo = f.joint_min[j] - s.q[l][j], hi = s.q[l][j] - f.joint_max[j];
    t->stance_range.add(lo <= 1e-9 && hi <= 1e-9, std::max(lo, hi), where);
    t->stance_torque.add(std::abs(s.tau[l][j]) <= f.torque_limit[j] + 1e-6,
                         std::abs(s.tau[l][j]) - f.torque_limit[j], where);
    t->stance_speed.add(std::abs(s.qd[l][j]) <= f.vel_limit + 1e-6,
                        std::abs(s.qd[l][j]) - f.vel_limit, where);
  }
}

// A swing leg: no force, its foot clear of the terrain, its joints within their range and speed.
void tally_swing_leg(const PlanFile& f, const Sample& s, int l, const std::string& where,
                     SampleTallies* t) {
  const Vector3d& fl = s.grf[l];
  const double t3 = f.phases[2].end;
  t->swing_force.add(fl.norm() == 0.0, fl.norm(), where);
  // A foot in the air stays above the terrain at its u (the start or the landing ground by the
  // side of the edge) and out of the obstacles (2 mm tolerance at lift-off and touchdown).
  // (In the last 10 ms the landing feet reach for the ground: the landing check below.)
  const double depth = f.plane.penetration(s.foot[l]);
  if (s.t < t3 - 0.01) t->swing_clear.add(depth <= 0.002, depth - 0.002, where);

  for (int j = 0; j < 3; ++j) {
    const double lo = f.joint_min[j] - s.q[l][j], hi = s.q[l][j] - f.joint_max[j];
    t->swing_range.add(lo <= 1e-9 && hi <= 1e-9, std::max(lo, hi), where);
    t->swing_speed.add(std::abs(s.qd[l][j]) <= f.vel_limit + 1e-6,
                       std::abs(s.qd[l][j]) - f.vel_limit, where);
  }
}

// τ = the leg's own dynamics (Kane) with the ground force at the foot's lowest point, from
// samples i ± 1 inside one phase (accelerations jump at phase changes).
void tally_leg_dynamics(const PlanFile& f, const Links& L, std::size_t i, int l,
                        const std::string& where, SampleTallies* t) {
  const std::size_t n = f.samples.size();
  if (!(i > 0 && i + 1 < n - 1 &&
        phase_of(f, f.samples[i - 1].t) == phase_of(f, f.samples[i + 1].t)))
    return;
  const Sample& s = f.samples[i];
  const Sample &b = f.samples[i - 1], &a = f.samples[i + 1];
  const LinkMotion lb = leg_links(L, l, b.base, b.R, b.vel, b.omega, b.q, b.qd);
  const LinkMotion ln = leg_links(L, l, s.base, s.R, s.vel, s.omega, s.q, s.qd);
  const LinkMotion la = leg_links(L, l, a.base, a.R, a.vel, a.omega, a.q, a.qd);
  const Partials P = leg_partials(L, l, s.R, s.q);
  const double span = a.t - b.t;
  const LinkData* data[3] = {&L.abad, &L.thigh, &L.shank};
  Vector3d tau = Vector3d::Zero();
  for (int k = 0; k < 3; ++k) {
    const Vector3d acc = (la.v[k] - lb.v[k]) / span, alpha = (la.w[k] - lb.w[k]) / span;
    const Vector3d linear = data[k]->m * (acc + Vector3d(0, 0, f.gravity));
    const Vector3d angular = ln.I[k] * alpha + ln.w[k].cross(ln.I[k] * ln.w[k]);
    tau += P.dx[k].transpose() * linear + P.dw[k].transpose() * angular;
  }
  tau += L.armature.cwiseProduct((a.qd[l] - b.qd[l]) / span);
  tau -= P.dp.transpose() * s.grf[l];
  const double dtau = (tau - s.tau[l]).cwiseAbs().maxCoeff();
  t->dynamics.add(dtau < 0.02 + 2e-3 * tau.norm(), dtau, where);
  t->worst_dynamics = std::max(t->worst_dynamics, dtau);
}

// qd is the time derivative of q: over two sample periods inside one phase, the change of q
// equals the integral of qd (Simpson's rule, exact to O(h⁵) even for fast swings).
void tally_qd_consistency(const PlanFile& f, std::size_t i, int l, const std::string& where,
                          SampleTallies* t) {
  const std::size_t n = f.samples.size();
  const Sample& s = f.samples[i];
  if (!(i > 0 && i + 1 < n - 1 && phase_of(f, f.samples[i - 1].t) == phase_of(f, s.t) &&
        phase_of(f, f.samples[i + 1].t) == phase_of(f, s.t)))
    return;
  const Vector3d dq = f.samples[i + 1].q[l] - f.samples[i - 1].q[l];
  const Vector3d integral =
      f.dt / 3 * (f.samples[i - 1].qd[l] + 4 * s.qd[l] + f.samples[i + 1].qd[l]);
  const double e = (dq - integral).cwiseAbs().maxCoeff();
  t->qd_consistent.add(e < 2e-4 + 1e-3 * dq.cwiseAbs().maxCoeff(), e, where);
}

SampleTallies tally_samples(const PlanFile& f, const Links& L) {
  SampleTallies t;
  for (std::size_t i = 0; i < f.samples.size(); ++i) {
    const Sample& s = f.samples[i];
    const Matrix3d& R = s.R;
    for (int l = 0; l < kLegCount; ++l) {
      const std::string where = at(s, l);
      // My FK of q, placed at the trunk pose, is the exported foot position.
      const Vector3d foot = s.base + R * (hip_of(l) + my_fk(l, s.q[l]));
      t.fk.add((foot - s.foot[l]).norm() < 1e-6, (foot - s.foot[l]).norm(), where);
      if (s.contact[l])
        tally_stance_leg(f, s, l, where, &t);
      else
        tally_swing_leg(f, s, l, where, &t);
      tally_leg_dynamics(f, L, i, l, where, &t);
      tally_qd_consistency(f, i, l, where, &t);
    }
  }
  return t;
}

// At touchdown the landing feet (the rear pair of the plane for two_leg_jump, else all four)
// reach the landing ground, on its side of the edge.
void tally_landing(const PlanFile& f, const std::string& motion, const std::array<bool, 4>& rear,
                   double off_axis, Tally* landing) {
  const Plane& plane = f.plane;
  for (int l = 0; l < kLegCount; ++l) {
    const bool lands = motion != "two_leg_jump" || rear[l];
    const Sample& s = f.samples.back();
    const double dz = std::abs(s.foot[l].z() - plane.ground_land);
    const bool side = !plane.has_edge || plane.landing_side(plane.u(s.foot[l]));
    // (A trunk turned off the plane axis tilts the landing pose: its feet, within 0.25 m of the
    // trunk, are then that much off the ground.)
    if (lands) landing->add(dz < 1e-3 + 0.25 * off_axis && side, dz, at(s, l));
  }
}

// The tallies' verdicts: kinematics, dynamics, stationary feet and force-free swing legs always;
// the limits by constraint group (for a group an infeasible plan does not satisfy, a warning).
void check_tallies(const SampleTallies& t, const std::string& motion, const std::string& args,
                   int rank) {
  auto expect = [](const Tally& tally, const char* what) {
    INFO(tally.report(what));
    CHECK(tally.failed == 0);
  };
  expect(t.fk, "FK(q) = foot_pos");
  std::printf("%s %s: torques vs the legs' own dynamics (Kane): largest difference %.2e N·m\n",
              motion.c_str(), args.c_str(), t.worst_dynamics);
  expect(t.dynamics, "tau = the legs' dynamics with the ground force");
  expect(t.foot_still, "stance feet fixed");
  expect(t.foot_ground, "stance feet on the start ground");
  expect(t.swing_force, "swing feet carry no force");
  CHECK(t.stance_range.checked > 0);
  CHECK(t.swing_range.checked > 0);
  auto limit = [&](int group, const Tally& tally, const char* what) {
    const std::string msg = tally.report(what);
    if (group_holds(rank, group)) {
      INFO(msg);
      CHECK(tally.failed == 0);
    } else if (tally.failed) {
      WARN(motion << " (infeasible) " << msg);
    }
  };
  limit(2, t.stance_range, "stance joint range");
  limit(3, t.unilateral, "fz >= 0");
  limit(3, t.friction, "friction cone");
  limit(4, t.stance_torque, "stance |tau| <= limit");
  limit(4, t.stance_speed, "stance |qd| <= limit");
  // An IK branch switch at a kinematic singularity makes q kink (and qd exceed the speed limit):
  // only plans within the speed limits are required to be smooth.
  limit(4, t.qd_consistent, "qd = dq/dt");
  limit(5, t.swing_clear, "swing feet above the terrain, out of the obstacles");
  limit(5, t.landing, "landing feet on the landing ground at touchdown");
  limit(5, t.swing_range, "swing joint range");
  limit(5, t.swing_speed, "swing |qd| <= limit");
}

// Runs dlc_plan for a motion (at its default target, or with `args`), requires a feasible plan and
// verifies the written file. The INFOs here hold for every check after them.
void verify_plan_file(const std::string& motion, const std::string& args = "") {
  dlc_test::TempDir dir("planfile_" + motion);
  const std::string out = dir.file(motion + ".json");
  const dlc_test::ToolRun run = dlc_test::run_tool(
      dir, "dlc_plan", "--motion " + motion + " --seed 1 " + args + " --out " + out);
  INFO(motion << " " << args << ": dlc_plan exit " << run.exit_code << "\n" << run.out << run.err);
  REQUIRE((run.exit_code == 0 || run.exit_code == 3));
  REQUIRE(std::filesystem::exists(out));
  const PlanFile f = parse(dlc_test::read_text(out));
  const json& d = f.doc;
  const int rank = check_feasibility(f, motion, run.exit_code);
  const Links L = check_robot_block(f);
  const std::vector<double> dres = check_phases(f);
  const double t3 = f.phases[2].end;
  INFO("touchdown " << t3 << " s, " << f.samples.size() << " samples");
  check_sample_times(f, t3);
  const std::array<bool, 4> rear = check_contact_schedule(f, motion);
  const std::vector<WholeBody> wb = check_whole_body(f, L);
  const double plane_inertia = check_start_at_rest(f, wb);
  check_h_along_axis(f, wb);

  // ---- The centroidal laws: c, ċ and h integrated from the first sample with the exported
  // forces (fitted per stance phase) must be the re-derived ones at every sample; in flight c is
  // ballistic and h constant.
  const auto [p1, p2, fit_tolerance] = fit_stance_forces(f);
  INFO("force fit residuals " << p1.max_residual << ", " << p2.max_residual << " N");
  CHECK(p1.max_residual < fit_tolerance);
  CHECK(p2.max_residual < fit_tolerance);
  const LawRun laws = integrate_laws(f, p1, p2, wb[0], plane_inertia);
  const auto [err_c, err_v, err_h, errors] = law_errors(f, laws, wb, plane_inertia, motion, args);
  std::printf("%s\n", errors.c_str());
  INFO(errors);
  CHECK(err_c < 3e-3);
  CHECK(err_v < 1e-2);
  CHECK(err_h < 3e-2);
  check_waypoints(f, laws, dres);

  // ---- The trunk lands at the target pose; an apex is the whole robot's CoM's.
  const json& target = d["target"];
  const Sample& last = f.samples.back();
  const Vector3d target_rpy(target["roll"].get<double>(), target["pitch"].get<double>(),
                            target["yaw"].get<double>());
  INFO("touchdown trunk (" << last.base.transpose() << ", rpy " << last.rpy.transpose()
                           << ") vs target (" << target["x"] << ", " << target["y"] << ", "
                           << target["z"] << ", rpy " << target_rpy.transpose() << ")");
  const double off_axis = check_touchdown_pose(f, target_rpy, rank);
  check_apex(f, wb);

  SampleTallies tallies = tally_samples(f, L);
  tally_landing(f, motion, rear, off_axis, &tallies.landing);
  check_tallies(tallies, motion, args, rank);
}

}  // namespace

TEST_CASE("Exported front_jump plan re-integrates and respects every limit", "[planfile][cli]") {
  verify_plan_file("front_jump");
}

TEST_CASE("Exported vertical_jump plan re-integrates and respects every limit", "[planfile][cli]") {
  verify_plan_file("vertical_jump");
}

TEST_CASE("Exported backflip plan re-integrates and respects every limit", "[planfile][cli]") {
  verify_plan_file("backflip");
}

TEST_CASE("Exported two_leg_jump plan re-integrates and respects every limit", "[planfile][cli]") {
  verify_plan_file("two_leg_jump");
}

TEST_CASE("Exported rear_jump plan re-integrates and respects every limit", "[planfile][cli]") {
  verify_plan_file("rear_jump");
}

TEST_CASE("Exported side_jump plan (coronal plane) re-integrates about the roll axis",
          "[planfile][cli]") {
  verify_plan_file("side_jump");
}

TEST_CASE("Exported side_flip plan (coronal plane, mirrored) re-integrates about the roll axis",
          "[planfile][cli]") {
  verify_plan_file("side_flip");
}

TEST_CASE("Exported side_flip plans at the ends of the range re-integrate (fast fold in flight)",
          "[planfile][cli]") {
  verify_plan_file("side_flip", "--y 0.3 --z 0.2 --roll 6.283185307179586");
  verify_plan_file("side_flip", "--y -0.3 --z 0.3");
}

TEST_CASE("Exported desk_jump plan lands on the higher ground beyond the edge", "[planfile][cli]") {
  verify_plan_file("desk_jump");
}

TEST_CASE("Exported platform_backflip plan lands on the lower ground behind the edge",
          "[planfile][cli]") {
  verify_plan_file("platform_backflip");
}

TEST_CASE("Exported front_jump plan in a plane turned by 0.3 rad re-integrates about its axis",
          "[planfile][cli]") {
  // The target on the plane of heading 0.3: (0.45, 0.45 tan 0.3).
  verify_plan_file("front_jump", "--heading 0.3 --x 0.45 --y 0.139201");
}

TEST_CASE("Exported yaw_spin plan re-integrates about the vertical and turns by its target",
          "[planfile][cli]") {
  verify_plan_file("yaw_spin");
}

TEST_CASE("Exported window_jump plan keeps its feet out of the window's wall", "[planfile][cli]") {
  verify_plan_file("window_jump");
}
