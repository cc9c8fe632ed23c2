// Independent verification of exported plan files (dlc.plan/1). dlc_plan writes the file; this test
// reads it back with nothing but the file's contents, the DESIGN.md leg formula and Newton–Euler:
// the single-rigid-body dynamics are re-integrated from the exported forces and compared with the
// exported CoM trajectory, and every sample is checked against the physical limits, the leg
// kinematics (FK of q gives foot_pos) and the statics (τ = Jᵀ(−Rᵀ f)).
// The jump plane comes from the file's `terrain` (direction e_u, axis a = e_z × e_u, ground
// heights, edge, obstacles): the body turns about a by θ, the CoM moves in the vertical plane
// through the start CoM along e_u, and the flight conserves the whole robot's angular momentum
// about a. No planner code is used here on purpose: the file must be right on its own.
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

// ---- Mini Cheetah leg geometry (DESIGN.md §2), independent of the planner's model code.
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
Matrix3d my_fd_jacobian(int leg, const Vector3d& q) {
  const double h = 1e-6;
  Matrix3d J;
  for (int j = 0; j < 3; ++j) {
    Vector3d a = q, b = q;
    a[j] += h;
    b[j] -= h;
    J.col(j) = (my_fk(leg, a) - my_fk(leg, b)) / (2 * h);
  }
  return J;
}
Matrix3d my_rpy(const Vector3d& rpy) {
  const double r = rpy[0], p = rpy[1], y = rpy[2];
  Matrix3d Rx, Ry, Rz;
  Rx << 1, 0, 0, 0, std::cos(r), -std::sin(r), 0, std::sin(r), std::cos(r);
  Ry << std::cos(p), 0, std::sin(p), 0, 1, 0, -std::sin(p), 0, std::cos(p);
  Rz << std::cos(y), -std::sin(y), 0, std::sin(y), std::cos(y), 0, 0, 0, 1;
  return Rz * Ry * Rx;
}

// Whole-robot pitch momentum from the file's own link data, written here independently of the
// planner: point masses for the trunk, abad, thigh and shank CoMs in the body x–z plane, plus the
// links' own inertias. Returns {A, C} with L = A·ω + C about the whole-body CoM.
std::pair<double, double> pitch_momentum(const json& links, const std::array<Vector3d, 4>& q,
                                         const std::array<Vector3d, 4>& qd) {
  struct P {
    double m, x, z, vx, vz;
  };
  std::vector<P> pts;
  const double hx = links["hip_offset"][0].get<double>(), l2 = links["thigh"].get<double>();
  auto lk = [&](const char* name, const char* key) { return links[name][key].get<double>(); };
  pts.push_back({lk("body", "mass"), 0, 0, 0, 0});
  double spin_inertia = lk("body", "iyy"), relative_spin = 0;
  for (int leg = 0; leg < 4; ++leg) {
    const double x0 = leg < 2 ? hx : -hx;  // FR, FL front; HR, HL hind
    const double a = q[leg][1], b = q[leg][1] + q[leg][2];
    const double wa = qd[leg][1], wb = qd[leg][1] + qd[leg][2];
    const double tcx = links["hip"]["com_xz"][0].get<double>(),
                 tcz = links["hip"]["com_xz"][1].get<double>();
    const double scx = links["knee"]["com_xz"][0].get<double>(),
                 scz = links["knee"]["com_xz"][1].get<double>();
    // A link-frame point (u, w) at joint angle a (axis −y): (u cos a − w sin a, u sin a + w cos a).
    const double tx = tcx * std::cos(a) - tcz * std::sin(a),
                 tz = tcx * std::sin(a) + tcz * std::cos(a);
    const double kx = l2 * std::sin(a), kz = -l2 * std::cos(a);
    const double sx = scx * std::cos(b) - scz * std::sin(b),
                 sz = scx * std::sin(b) + scz * std::cos(b);
    pts.push_back({lk("abad", "mass"), x0, 0, 0, 0});
    pts.push_back({lk("hip", "mass"), x0 + tx, tz, -wa * tz, wa * tx});
    pts.push_back(
        {lk("knee", "mass"), x0 + kx + sx, kz + sz, -wa * kz - wb * sz, wa * kx + wb * sx});
    spin_inertia += lk("abad", "iyy") + lk("hip", "iyy") + lk("knee", "iyy");
    relative_spin += lk("hip", "iyy") * wa + lk("knee", "iyy") * wb;
  }
  double M = 0, cx = 0, cz = 0;
  for (const P& p : pts) M += p.m, cx += p.m * p.x, cz += p.m * p.z;
  cx /= M;
  cz /= M;
  double A = spin_inertia, C = -relative_spin;
  for (const P& p : pts) {
    A += p.m * ((p.x - cx) * (p.x - cx) + (p.z - cz) * (p.z - cz));
    C += p.m * ((p.z - cz) * p.vx - (p.x - cx) * p.vz);
  }
  return {A, C};
}

// Whole-robot angular momentum about a body axis a (unit; the trunk turns about a, so a is the same
// in the body and the world frame) from the file's link data, written independently of the
// planner: point masses at the abad joints and at the thigh and shank CoMs on their links (full
// 3-D leg kinematics, abad included), the links' own roll/pitch inertias projected on a
// (ixx·a_x² + iyy·a_y²), and their spin relative to the trunk. L·a = A·(ω·a) + C.
struct AxisMomentum {
  double A = 0;     // composite inertia about a through the whole-body CoM
  double C = 0;     // momentum of the joint motion about a (point masses + link spin)
  double spin = 0;  // the link-spin part of C
};
AxisMomentum axis_momentum_3d(const json& links, const Vector3d& a,
                              const std::array<Vector3d, 4>& q, const std::array<Vector3d, 4>& qd) {
  auto num = [&](const char* key) { return links[key].get<double>(); };
  auto lk = [&](const char* name, const char* key) { return links[name][key].get<double>(); };
  const double l1 = num("abad_link"), l4 = num("knee_offset_y"), l2 = num("thigh"),
               l3 = num("shank");
  const double hx = links["hip_offset"][0].get<double>(), hy = links["hip_offset"][1].get<double>(),
               hz = links["hip_offset"][2].get<double>();
  const double tcx = links["hip"]["com_xz"][0].get<double>(),
               tcz = links["hip"]["com_xz"][1].get<double>();
  const double scx = links["knee"]["com_xz"][0].get<double>(),
               scz = links["knee"]["com_xz"][1].get<double>();
  // Body-frame CoMs of a leg's abad link, thigh and shank: the leg turns about the body x axis by
  // q0 (abad), its thigh and shank about the (abad-turned) −y axis by q1 and q1 + q2.
  auto coms = [&](int leg, const Vector3d& qq) {
    const double side = side_of(leg);
    const Vector3d base(leg < 2 ? hx : -hx, side * hy, hz);
    const Matrix3d Rx = Eigen::AngleAxisd(qq[0], Vector3d::UnitX()).toRotationMatrix();
    const double s1 = std::sin(qq[1]), c1 = std::cos(qq[1]);
    const double s12 = std::sin(qq[1] + qq[2]), c12 = std::cos(qq[1] + qq[2]);
    const Vector3d hip = base + Rx * Vector3d(0, side * l1, 0);
    const Vector3d knee = base + Rx * Vector3d(l2 * s1, side * (l1 + l4), -l2 * c1);
    const Vector3d foot =
        base + Rx * Vector3d(l2 * s1 + l3 * s12, side * (l1 + l4), -l2 * c1 - l3 * c12);
    // com_xz: z along the link (negative: from the joint towards the next one), x across it.
    const Vector3d thigh =
        hip + (knee - hip) * (std::abs(tcz) / l2) + tcx * (Rx * Vector3d(c1, 0, s1));
    const Vector3d shank =
        knee + (foot - knee) * (std::abs(scz) / l3) + scx * (Rx * Vector3d(c12, 0, s12));
    return std::array<Vector3d, 3>{base, thigh, shank};
  };
  struct P {
    double m;
    Vector3d r, v;
  };
  std::vector<P> pts;
  pts.push_back({lk("body", "mass"), Vector3d::Zero(), Vector3d::Zero()});
  const double ax2 = a.x() * a.x(), ay2 = a.y() * a.y(), az2 = a.z() * a.z();
  const char* names[3] = {"abad", "hip", "knee"};
  AxisMomentum out;
  out.A = lk("body", "ixx") * ax2 + lk("body", "iyy") * ay2 + lk("body", "izz") * az2;
  constexpr double h = 1e-6;  // s: velocities by central differences of the kinematics
  for (int leg = 0; leg < 4; ++leg) {
    const auto now = coms(leg, q[leg]);
    const auto fwd = coms(leg, q[leg] + h * qd[leg]), bwd = coms(leg, q[leg] - h * qd[leg]);
    // Angular velocities of the links relative to the trunk (body frame).
    const Vector3d x_axis = Vector3d::UnitX();
    const Vector3d pitch_axis = -(Eigen::AngleAxisd(q[leg][0], x_axis) * Vector3d::UnitY());
    const Vector3d w_rel[3] = {qd[leg][0] * x_axis, qd[leg][0] * x_axis + qd[leg][1] * pitch_axis,
                               qd[leg][0] * x_axis + (qd[leg][1] + qd[leg][2]) * pitch_axis};
    for (int k = 0; k < 3; ++k) {
      pts.push_back({lk(names[k], "mass"), now[k], (fwd[k] - bwd[k]) / (2 * h)});
      const double ixx = lk(names[k], "ixx"), iyy = lk(names[k], "iyy"), izz = lk(names[k], "izz");
      out.A += ixx * ax2 + iyy * ay2 + izz * az2;
      out.spin +=
          ixx * w_rel[k].x() * a.x() + iyy * w_rel[k].y() * a.y() + izz * w_rel[k].z() * a.z();
    }
  }
  double M = 0;
  Vector3d c = Vector3d::Zero();
  for (const P& p : pts) M += p.m, c += p.m * p.r;
  c /= M;
  for (const P& p : pts) {
    const Vector3d r = p.r - c;
    out.A += p.m * (r.squaredNorm() - r.dot(a) * r.dot(a));
    out.C += p.m * a.dot(r.cross(p.v));
  }
  out.C += out.spin;
  return out;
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

// θ ∈ (−π, π] of a rotation about a (R = rotation about a by θ: ½ vee(R − Rᵀ) = sin θ · a).
double rotation_angle(const Matrix3d& R, const Vector3d& a) {
  const Vector3d vee(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * a.dot(vee), 0.5 * (R.trace() - 1));
}

// ---- Parsed file.
struct Sample {
  double t = 0;
  Vector3d com, rpy, vel, omega;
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
  Vector3d inertia, torque_limit, joint_min, joint_max;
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
  CHECK(d["schema"] == "dlc.plan/1");
  require_keys(d["target"], {"x", "y", "z", "roll", "pitch", "yaw", "apex"}, "target");
  require_keys(
      d["stats"],
      {"solve_ms", "generations", "evaluations", "seed", "threads", "warm_start", "library_entry"},
      "stats");
  require_keys(
      d["robot"],
      {"mass", "inertia", "mu", "torque_limits", "velocity_limit", "joint_min", "joint_max"},
      "robot");
  REQUIRE(d["feasible"].is_boolean());
  REQUIRE(d["fitness"].is_number());
  REQUIRE((d["violated_group"].is_null() || d["violated_group"].is_string()));
  CHECK(d["violated_group"].is_null() == d["feasible"].get<bool>());
  REQUIRE(d["d_res"].is_array());
  REQUIRE(d["d_res"].size() == 12u);
  const json& r = d["robot"];
  f.mass = r["mass"].get<double>();
  f.inertia = vec3(r["inertia"]);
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
                 {"t", "com_pos", "com_rpy", "com_vel", "com_omega", "contact", "foot_pos", "grf",
                  "q", "qd", "tau"},
                 "sample");
    Sample x;
    x.t = s["t"].get<double>();
    x.com = vec3(s["com_pos"]);
    x.rpy = vec3(s["com_rpy"]);
    x.vel = vec3(s["com_vel"]);
    x.omega = vec3(s["com_omega"]);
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

// Constraint group rank (DESIGN.md §4) of the file's violated_group name; 0 when unknown.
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
// polynomial of degree ≤ 2 in time during a stance phase (DESIGN.md §4).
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

// Single rigid body turning about the plane axis a, with 3-D translation: (p, v, θ, ω·a).
struct Body {
  Vector3d p, v;
  double theta = 0, omega = 0;
};

Body rk4(const PlanFile& f, const PhaseForces& ph, Body b, double t0, double t1) {
  if (t1 <= t0) return b;
  const int n = std::max(1, static_cast<int>(std::ceil((t1 - t0) / 1e-5)));
  const double h = (t1 - t0) / n;
  struct D {
    Vector3d dp, dv;
    double dth, dom;
  };
  auto deriv = [&](double t, const Body& y) {
    Vector3d F = Vector3d::Zero();
    double tau_a = 0;
    for (int l = 0; l < kLegCount; ++l) {
      if (!ph.contact[l]) continue;
      const Vector3d fl = ph.force(l, t);
      const Vector3d r = ph.foot[l] - y.p;
      F += fl;
      tau_a += r.cross(fl).dot(f.plane.a);
    }
    return D{y.v, F / f.mass - Vector3d(0, 0, f.gravity), y.omega, tau_a / f.plane_inertia};
  };
  auto step = [](const Body& y, double s, const D& d) {
    Body o = y;
    o.p += s * d.dp;
    o.v += s * d.dv;
    o.theta += s * d.dth;
    o.omega += s * d.dom;
    return o;
  };
  for (int i = 0; i < n; ++i) {
    const double t = t0 + i * h;
    const D k1 = deriv(t, b);
    const D k2 = deriv(t + h / 2, step(b, h / 2, k1));
    const D k3 = deriv(t + h / 2, step(b, h / 2, k2));
    const D k4 = deriv(t + h, step(b, h, k3));
    b.p += h / 6 * (k1.dp + 2 * k2.dp + 2 * k3.dp + k4.dp);
    b.v += h / 6 * (k1.dv + 2 * k2.dv + 2 * k3.dv + k4.dv);
    b.theta += h / 6 * (k1.dth + 2 * k2.dth + 2 * k3.dth + k4.dth);
    b.omega += h / 6 * (k1.dom + 2 * k2.dom + 2 * k3.dom + k4.dom);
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

// Runs dlc_plan for a motion (at its default target, or with `args`) and verifies the written file.
void verify_plan_file(const std::string& motion, const std::string& args = "") {
  dlc_test::TempDir dir("planfile_" + motion);
  const std::string out = dir.file(motion + ".json");
  const dlc_test::ToolRun run = dlc_test::run_tool(
      dir, "dlc_plan", "--motion " + motion + " --seed 1 " + args + " --out " + out);
  INFO(motion << " " << args << ": dlc_plan exit " << run.exit_code << "\n" << run.out << run.err);
  REQUIRE((run.exit_code == 0 || run.exit_code == 3));
  REQUIRE(std::filesystem::exists(out));
  PlanFile f = parse(dlc_test::read_text(out));
  const json& d = f.doc;
  const Plane& plane = f.plane;
  const Vector3d& a = plane.a;
  CHECK(d["motion"] == motion);
  const bool feasible = d["feasible"].get<bool>();
  CHECK(feasible == (run.exit_code == 0));
  const std::string violated = feasible ? "" : d["violated_group"].get<std::string>();
  // Groups ranked above the violated one are satisfied; a feasible plan satisfies all.
  const int rank = feasible ? 6 : group_rank(violated);
  if (!feasible)
    WARN(motion << " is infeasible (best effort, violated group '" << violated
                << "'): checking only the groups above it, the dynamics and the kinematics");
  auto group_holds = [&](int g) { return g < rank; };

  // ---- Robot block and timing.
  CHECK(f.mass == Approx(9.0));
  CHECK(f.inertia.y() == Approx(0.26));
  CHECK(f.dt == Approx(0.002));
  for (int j = 0; j < 3; ++j) CHECK(f.joint_min[j] < f.joint_max[j]);
  const json& links = d["robot"]["links"];
  require_keys(
      links,
      {"hip_offset", "abad_link", "knee_offset_y", "thigh", "shank", "body", "abad", "hip", "knee"},
      "robot.links");
  for (const char* link : {"body", "abad", "hip", "knee"})
    require_keys(links[link], {"mass", "iyy", "ixx"}, std::string("robot.links.") + link);
  // The file's leg geometry is the one of my FK (DESIGN.md §2).
  CHECK(links["abad_link"].get<double>() == Approx(kL1));
  CHECK(links["knee_offset_y"].get<double>() == Approx(kL4));
  CHECK(links["thigh"].get<double>() == Approx(kL2));
  CHECK(links["shank"].get<double>() == Approx(kL3));
  CHECK(vec3(links["hip_offset"]).isApprox(Vector3d(kHipX, kHipY, 0.0)));

  // ---- Phases: contiguous from 0, consistent with d_res durations.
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
  const double t3 = f.phases[2].end;

  // ---- Samples: one per dt from 0 to touchdown, the last one exactly at touchdown.
  const std::size_t n = f.samples.size();
  const std::size_t expected = static_cast<std::size_t>(std::ceil(t3 / f.dt - 1e-9)) + 1;
  INFO("touchdown " << t3 << " s, " << n << " samples");
  REQUIRE(n == expected);
  for (std::size_t k = 0; k + 1 < n; ++k) CHECK(f.samples[k].t == Approx(k * f.dt).margin(1e-12));
  CHECK(f.samples.back().t == Approx(t3).margin(1e-12));
  const double last_step = f.samples[n - 1].t - f.samples[n - 2].t;
  CHECK(last_step > 0);
  CHECK(last_step <= f.dt + 1e-12);
  const Sample& s0 = f.samples.front();

  // ---- Contact schedule by the plane: the "rear" pair is the pair of start feet at smaller u.
  // It pushes last (four_then_rear), the other pair does in the rear jump (four_then_front),
  // all four do in the vertical jump.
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

  auto phase_of = [&](double t) {
    for (int i = 0; i < 2; ++i)
      if (t < f.phases[i].end - 1e-12) return i;
    return 2;
  };
  for (const Sample& s : f.samples) {
    INFO("t = " << s.t);
    CHECK(s.contact == f.phases[phase_of(s.t)].contact);
  }

  // ---- Start at rest above the world origin; planar motion in the file's jump plane.
  CHECK(s0.vel.norm() < 1e-9);
  CHECK(s0.omega.norm() < 1e-9);
  CHECK(std::hypot(s0.com.x(), s0.com.y()) < 1e-9);
  // θ of every sample: the angle of its rotation about a, unwrapped by integrating ω·a.
  std::vector<double> theta(n);
  Tally planar, rotation_axis, pair_moment, unwrapped;
  const bool pitch_plane = std::abs(a.y()) > 1 - 1e-9, roll_plane = std::abs(a.x()) > 1 - 1e-9;
  // A turned plane: a is not a principal axis of the body (checked below by the total moment).
  const bool turned_plane = !pitch_plane && !roll_plane && a.z() < 1 - 1e-9;
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = f.samples[i];
    const Matrix3d R = my_rpy(s.rpy);
    const std::string where = at(s, 0);
    const double th = rotation_angle(R, a);
    if (i == 0) {
      theta[i] = th;
    } else {
      const Sample& p = f.samples[i - 1];
      const double predicted = theta[i - 1] + 0.5 * (s.t - p.t) * (p.omega + s.omega).dot(a);
      theta[i] = predicted + std::remainder(th - predicted, 2 * M_PI);
    }
    // The body turns about a only, the CoM stays on the plane and moves along it.
    rotation_axis.add((R * a - a).norm() < 1e-9, (R * a - a).norm(), where);
    // (A vertical axis: the CoM stays on the vertical plane along e_u.)
    const Vector3d normal = a.z() > 1 - 1e-9 ? Vector3d(Vector3d::UnitZ().cross(plane.eu)) : a;
    const double off =
        std::max({std::abs((s.com - s0.com).dot(normal)), std::abs(s.vel.dot(normal)),
                  (s.omega - s.omega.dot(a) * a).norm()});
    planar.add(off < 1e-9, off, where);
    // In the base planes the exported angle is θ itself, unwrapped (a back-flip ends at −2π).
    if (pitch_plane || roll_plane) {
      const double exported = pitch_plane ? a.y() * s.rpy.y() : a.x() * s.rpy.x();
      unwrapped.add(std::abs(exported - theta[i]) < 1e-9, std::abs(exported - theta[i]), where);
    }
    // Each pair's resultant lies in the plane: its moment about the CoM is along a. (A yaw
    // spin's tangential forces pair up across the body: there the total moment is along a. A
    // turned plane adds internal forces between the feet: its total moment is checked below.)
    for (int pair = 0; pair < 2 && !turned_plane; ++pair) {
      Vector3d moment = Vector3d::Zero();
      for (int l = 0; l < kLegCount; ++l)
        if (a.z() > 1 - 1e-9 || rear[l] == (pair == 0))
          moment += (s.foot[l] - s.com).cross(s.grf[l]);
      const double m_off = (moment - moment.dot(a) * a).norm();
      pair_moment.add(m_off < 1e-6, m_off, where);
    }
  }
  {
    INFO(planar.report("planarity (CoM on the plane, omega along a)"));
    CHECK(planar.failed == 0);
  }
  {
    INFO(rotation_axis.report("body rotation about a"));
    CHECK(rotation_axis.failed == 0);
  }
  {
    INFO(pair_moment.report("pair moments along a"));
    CHECK(pair_moment.failed == 0);
  }
  {
    INFO(unwrapped.report("exported angle = unwrapped theta"));
    CHECK(unwrapped.failed == 0);
  }

  // ---- The stance inertia about a: the paper's Iyy for the pitch axis, otherwise the composite
  // inertia of the robot standing in its first-sample pose (joints at rest).
  const bool pitch_axis = a.y() > 1 - 1e-9;
  {
    std::array<Vector3d, 4> rest;
    rest.fill(Vector3d::Zero());
    f.plane_inertia = pitch_axis ? f.inertia.y() : axis_momentum_3d(links, a, s0.q, rest).A;
    REQUIRE(d.contains("plane_inertia"));
    INFO("plane inertia: file " << d["plane_inertia"].get<double>() << ", recomputed "
                                << f.plane_inertia);
    CHECK(d["plane_inertia"].get<double>() == Approx(f.plane_inertia).epsilon(1e-6));
  }

  // ---- A turned plane: for the body to turn about a alone, the stance feet's forces must sum to
  // m (c̈ − g) and their moment about the CoM to I α + ω × I ω, with the plan's own α = θ̈ a and
  // ω = θ̇ a and I the world inertia of the standing robot (recomputed from the links: the tensor
  // from the quadratic form A(n) = nᵀ I n about six axes). α and c̈ by central differences of
  // the exported rates within a stance phase. In the one-pair push the moment about the pair's
  // foot line is fixed by the pair's resultant; the planner picks θ̈ to match it for the level
  // body, so there the tolerance allows the part that comes from the body's turn.
  if (turned_plane) {
    std::array<Vector3d, 4> rest;
    rest.fill(Vector3d::Zero());
    auto about = [&](const Vector3d& axis) {
      return axis_momentum_3d(links, axis.normalized(), s0.q, rest).A;
    };
    Matrix3d Ib;
    for (int i = 0; i < 3; ++i) Ib(i, i) = about(Vector3d::Unit(i));
    for (int i = 0; i < 3; ++i)
      for (int j = i + 1; j < 3; ++j)
        Ib(i, j) = Ib(j, i) =
            about(Vector3d::Unit(i) + Vector3d::Unit(j)) - 0.5 * (Ib(i, i) + Ib(j, j));
    Tally body_moment, body_force;
    double worst_moment[2] = {0, 0}, largest_moment[2] = {0, 0};  // per stance phase
    int checked = 0;
    for (std::size_t i = 1; i + 1 < n; ++i) {
      const Sample &p = f.samples[i - 1], &s = f.samples[i], &q = f.samples[i + 1];
      const int ph = phase_of(s.t);
      if (ph == 2 || phase_of(p.t) != ph || phase_of(q.t) != ph) continue;
      const double h = q.t - p.t;
      const Vector3d alpha = (q.omega - p.omega) / h, acc = (q.vel - p.vel) / h;
      const Matrix3d R = my_rpy(s.rpy);
      const Matrix3d I = R * Ib * R.transpose();
      const Vector3d need = I * alpha + s.omega.cross(I * s.omega);
      Vector3d M = Vector3d::Zero(), F = Vector3d::Zero();
      for (int l = 0; l < kLegCount; ++l) {
        if (!s.contact[l]) continue;
        M += (s.foot[l] - s.com).cross(s.grf[l]);
        F += s.grf[l];
      }
      const Vector3d F_need = f.mass * (acc + Vector3d(0, 0, f.gravity));
      const double ef = (F - F_need).norm();
      body_force.add(ef < 0.01 * F_need.norm() + 0.1, ef, at(s, 0));
      const double em = (M - need).norm();
      const double bound = ph == 0 ? 0.01 * need.norm() + 0.01 : 0.03 * need.norm() + 0.1;
      body_moment.add(em < bound, em, at(s, 0));
      worst_moment[ph] = std::max(worst_moment[ph], em);
      largest_moment[ph] = std::max(largest_moment[ph], need.norm());
      ++checked;
    }
    INFO(body_force.report("total force = m (c'' - g)"));
    INFO(body_moment.report("total moment = I alpha + omega x I omega")
         << " (worst " << worst_moment[0] << " and " << worst_moment[1]
         << " N m in the two stance phases, largest moment " << largest_moment[0] << " and "
         << largest_moment[1] << " N m)");
    CHECK(checked > 20);
    CHECK(body_force.failed == 0);
    CHECK(body_moment.failed == 0);
  }

  // ---- Re-integrate the SRB dynamics from the first sample with the exported forces and feet.
  const bool vertical_axis = a.z() > 1 - 1e-9;
  // A turned plane's internal forces follow θ̈, θ̇² and the body's orientation: smooth, not
  // polynomial, so they are fitted by a polynomial of high degree.
  const int degree = vertical_axis ? 5 : (turned_plane ? 10 : 2);
  const double fit_tolerance = turned_plane ? 1e-3 : 1e-6;
  const PhaseForces p1 = fit_phase(f, f.phases[0], degree), p2 = fit_phase(f, f.phases[1], degree);
  INFO("force fit residuals " << p1.max_residual << ", " << p2.max_residual << " N");
  CHECK(p1.max_residual < fit_tolerance);  // the forces are piecewise quadratic in time
  CHECK(p2.max_residual < fit_tolerance);
  std::vector<Body> sim(n);
  Body b{s0.com, s0.vel, theta[0], s0.omega.dot(a)};
  double t = 0;
  std::size_t k = 0;
  std::array<Body, 3> waypoints;  // s(t1/2), s(t1), s(t2)
  const PhaseForces* stance[2] = {&p1, &p2};
  for (int ph = 0; ph < 2; ++ph) {
    const PhaseForces& pf = *stance[ph];
    std::vector<double> events;
    for (std::size_t i = k; i < n && f.samples[i].t < pf.end - 1e-12; ++i)
      events.push_back(f.samples[i].t);
    if (ph == 0) events.push_back(0.5 * pf.end);
    std::sort(events.begin(), events.end());
    for (double e : events) {
      b = rk4(f, pf, b, t, e);
      t = e;
      if (ph == 0 && e == 0.5 * pf.end) waypoints[0] = b;
      if (k < n && std::abs(f.samples[k].t - e) < 1e-12) sim[k++] = b;
    }
    b = rk4(f, pf, b, t, pf.end);
    t = pf.end;
    waypoints[ph + 1] = b;
  }
  // Flight: the CoM is ballistic from take-off; θ follows from the conservation of the whole
  // robot's angular momentum about a with the exported leg motion (the trunk counter-rotates
  // when the legs swing): ω = (L − C)/A, L fixed at take-off, θ integrated by the trapezoid rule.
  // The pitch axis has its sagittal model; any other axis the 3-D one (which, about +y, is the
  // sagittal one: cross-checked on the way).
  const Body takeoff = b;
  const std::size_t first_flight = k;
  Tally momentum_models;
  auto momentum = [&](const Sample& s) {
    const AxisMomentum m3 = axis_momentum_3d(links, a, s.q, s.qd);
    if (!pitch_axis) return m3;
    const auto [A, C] = pitch_momentum(links, s.q, s.qd);
    const double e = std::max(std::abs(A - m3.A), std::abs(C - m3.C));
    momentum_models.add(e < 1e-6, e, at(s, 0));
    AxisMomentum m;
    m.A = A;
    m.C = C;
    m.spin = m3.spin;
    return m;
  };
  REQUIRE(first_flight < n);
  // L from the first flight sample (a fraction of a control period after take-off, where the
  // exported rate still equals the re-integrated take-off rate: checked below). The same with
  // the link spin left out of C, to tell a missing spin term from other errors.
  double L = 0, L_nospin = 0;
  {
    const Sample& s = f.samples[first_flight];
    const AxisMomentum m = momentum(s);
    L = m.A * s.omega.dot(a) + m.C;
    L_nospin = L - m.spin;
    CHECK(std::abs(s.omega.dot(a) - takeoff.omega) < 0.05);
  }
  double prev_omega = takeoff.omega, prev_t = f.phases[2].start, th = takeoff.theta;
  double prev_omega_ns = takeoff.omega, th_ns = takeoff.theta;
  double err_th_ns = 0, err_om_ns = 0;  // flight errors of the spin-free variant
  for (; k < n; ++k) {
    const Sample& s = f.samples[k];
    const double tau = s.t - f.phases[2].start;
    Body y = takeoff;
    y.p = takeoff.p + takeoff.v * tau - Vector3d(0, 0, 0.5 * f.gravity * tau * tau);
    y.v = takeoff.v - Vector3d(0, 0, f.gravity * tau);
    const AxisMomentum m = momentum(s);
    y.omega = (L - m.C) / m.A;
    th += 0.5 * (s.t - prev_t) * (prev_omega + y.omega);
    y.theta = th;
    const double omega_ns = (L_nospin - (m.C - m.spin)) / m.A;
    th_ns += 0.5 * (s.t - prev_t) * (prev_omega_ns + omega_ns);
    err_th_ns = std::max(err_th_ns, std::abs(th_ns - theta[k]));
    err_om_ns = std::max(err_om_ns, std::abs(omega_ns - s.omega.dot(a)));
    prev_omega = y.omega;
    prev_omega_ns = omega_ns;
    prev_t = s.t;
    sim[k] = y;
  }
  {
    INFO(momentum_models.report("3-D momentum about +y = sagittal momentum"));
    CHECK(momentum_models.failed == 0);
  }
  double err_p = 0, err_v = 0, err_th = 0, err_om = 0, err_th_flight = 0, err_om_flight = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = f.samples[i];
    err_p = std::max(err_p, (sim[i].p - s.com).norm());
    err_v = std::max(err_v, (sim[i].v - s.vel).norm());
    const double e_th = std::abs(sim[i].theta - theta[i]);
    const double e_om = std::abs(sim[i].omega - s.omega.dot(a));
    err_th = std::max(err_th, e_th);
    err_om = std::max(err_om, e_om);
    if (i >= first_flight) {
      err_th_flight = std::max(err_th_flight, e_th);
      err_om_flight = std::max(err_om_flight, e_om);
    }
  }
  const double err_th_stance = [&] {
    double e = 0;
    for (std::size_t i = 0; i < first_flight; ++i)
      e = std::max(e, std::abs(sim[i].theta - theta[i]));
    return e;
  }();
  std::ostringstream errors;
  errors << motion << " " << args << ": re-integrated vs exported: |dp| " << err_p << " m, |dv| "
         << err_v << " m/s, |dtheta| " << err_th << " rad, |domega| " << err_om
         << " rad/s (flight without the link spin: |dtheta| " << err_th_ns << ", |domega| "
         << err_om_ns << ")";
  std::printf("%s\n", errors.str().c_str());
  INFO(errors.str());
  CHECK(err_p < 2e-3);
  CHECK(err_v < 1e-2);
  CHECK(err_th_stance < 5e-3);
  // The flight conserves the whole robot's angular momentum about a, the links' spin included
  // (the spin-free variant above is printed to tell a missing spin term from other errors).
  CHECK(err_th_flight < 5e-3);
  CHECK(err_om_flight < 2e-2);
  // The waypoints of d_res are where the re-integrated body is at t1/2, t1 and t2 (plane
  // coordinates: u along e_u from the world origin under the start CoM, z, θ).
  for (int w = 0; w < 3; ++w) {
    INFO("waypoint " << w << ": (" << plane.u(waypoints[w].p) << ", " << waypoints[w].p.z() << ", "
                     << waypoints[w].theta << ") vs d_res (" << dres[3 * w] << ", "
                     << dres[3 * w + 1] << ", " << dres[3 * w + 2] << ")");
    CHECK(std::abs(plane.u(waypoints[w].p) - dres[3 * w]) < 2e-3);
    CHECK(std::abs(waypoints[w].p.z() - dres[3 * w + 1]) < 2e-3);
    CHECK(std::abs(waypoints[w].theta - dres[3 * w + 2]) < 5e-3);
  }
  // The re-integrated landing state reaches the target. The target's θ: its pitch (roll) in the
  // sagittal (coronal) planes, unwrapped; otherwise the angle of its rotation about a, taken
  // nearest to the landing θ (no full turns out of the base planes).
  const json& target = d["target"];
  const Body& land = sim.back();
  const Vector3d target_rpy(target["roll"].get<double>(), target["pitch"].get<double>(),
                            target["yaw"].get<double>());
  double target_theta = 0;
  if (pitch_plane) {
    target_theta = a.y() * target_rpy.y();
  } else if (roll_plane) {
    target_theta = a.x() * target_rpy.x();
  } else {
    const Matrix3d Rt = my_rpy(target_rpy);
    CHECK((Rt * a - a).norm() < 1e-9);
    const double th_t = rotation_angle(Rt, a);
    target_theta = land.theta + std::remainder(th_t - land.theta, 2 * M_PI);
  }
  INFO("landing (" << land.p.transpose() << ", theta " << land.theta << ") vs target ("
                   << target["x"] << ", " << target["y"] << ", " << target["z"] << ", theta "
                   << target_theta << ")");
  CHECK(std::abs(land.p.x() - target["x"].get<double>()) < 0.02);
  CHECK(std::abs(land.p.y() - target["y"].get<double>()) < 0.02);
  CHECK(std::abs(land.p.z() - target["z"].get<double>()) < 0.02);
  CHECK(std::abs(land.theta - target_theta) < 0.05);
  if (target["apex"].is_number()) {
    const double apex = takeoff.p.z() + takeoff.v.z() * takeoff.v.z() / (2 * f.gravity);
    CHECK(std::abs(apex - target["apex"].get<double>()) < 0.02);
  }

  // ---- Per-sample limits, contact, kinematics and statics.
  Tally unilateral, friction, swing_force, foot_still, foot_ground, fk, statics, swing_tau;
  Tally stance_range, stance_torque, stance_speed, swing_range, swing_speed, qd_consistent,
      swing_clear, landing;
  std::array<Vector3d, kLegCount> stance_foot;
  std::array<bool, kLegCount> stance_seen{};
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = f.samples[i];
    const Matrix3d R = my_rpy(s.rpy);
    for (int l = 0; l < kLegCount; ++l) {
      const std::string where = at(s, l);
      const Vector3d& fl = s.grf[l];
      // My FK of q, placed at the CoM pose, is the exported foot position.
      const Vector3d foot = s.com + R * (hip_of(l) + my_fk(l, s.q[l]));
      fk.add((foot - s.foot[l]).norm() < 1e-6, (foot - s.foot[l]).norm(), where);
      if (s.contact[l]) {
        unilateral.add(fl.z() >= -1e-9, -fl.z(), where);
        const double ft = std::hypot(fl.x(), fl.y());
        friction.add(ft <= f.mu * fl.z() + 1e-6, ft - f.mu * fl.z(), where);
        // The stance foot is fixed on the start ground, on the start side of the edge.
        if (!stance_seen[l]) {
          stance_seen[l] = true;
          stance_foot[l] = s.foot[l];
        }
        foot_still.add((s.foot[l] - stance_foot[l]).norm() < 1e-9,
                       (s.foot[l] - stance_foot[l]).norm(), where);
        const double dz = std::abs(s.foot[l].z() - plane.ground_start);
        const bool start_side = !plane.landing_side(plane.u(s.foot[l]));
        foot_ground.add(dz < 1e-9 && start_side, dz, where);
        // τ = Jᵀ(−Rᵀ f), J from finite differences of my FK.
        const Vector3d tau = my_fd_jacobian(l, s.q[l]).transpose() * (-(R.transpose() * fl));
        const double dtau = (tau - s.tau[l]).cwiseAbs().maxCoeff();
        statics.add(dtau < 1e-5 * std::max(1.0, tau.norm()), dtau, where);
        for (int j = 0; j < 3; ++j) {
          const double lo = f.joint_min[j] - s.q[l][j], hi = s.q[l][j] - f.joint_max[j];
          stance_range.add(lo <= 1e-9 && hi <= 1e-9, std::max(lo, hi), where);
          stance_torque.add(std::abs(s.tau[l][j]) <= f.torque_limit[j] + 1e-6,
                            std::abs(s.tau[l][j]) - f.torque_limit[j], where);
          stance_speed.add(std::abs(s.qd[l][j]) <= f.vel_limit + 1e-6,
                           std::abs(s.qd[l][j]) - f.vel_limit, where);
        }
      } else {
        swing_force.add(fl.norm() == 0.0, fl.norm(), where);
        // A foot in the air stays above the terrain at its u (the start or the landing ground
        // by the side of the edge) and out of the obstacles (2 mm tolerance at lift-off and
        // touchdown).
        const double depth = plane.penetration(s.foot[l]);
        swing_clear.add(depth <= 0.002, depth - 0.002, where);
        swing_tau.add(s.tau[l].norm() == 0.0, s.tau[l].norm(), where);
        for (int j = 0; j < 3; ++j) {
          const double lo = f.joint_min[j] - s.q[l][j], hi = s.q[l][j] - f.joint_max[j];
          swing_range.add(lo <= 1e-9 && hi <= 1e-9, std::max(lo, hi), where);
          swing_speed.add(std::abs(s.qd[l][j]) <= f.vel_limit + 1e-6,
                          std::abs(s.qd[l][j]) - f.vel_limit, where);
        }
      }
      // qd is the time derivative of q: over two sample periods inside one phase, the change of
      // q equals the integral of qd (Simpson's rule, exact to O(h⁵) even for fast swings).
      if (i > 0 && i + 1 < n - 1 && phase_of(f.samples[i - 1].t) == phase_of(s.t) &&
          phase_of(f.samples[i + 1].t) == phase_of(s.t)) {
        const Vector3d dq = f.samples[i + 1].q[l] - f.samples[i - 1].q[l];
        const Vector3d integral =
            f.dt / 3 * (f.samples[i - 1].qd[l] + 4 * s.qd[l] + f.samples[i + 1].qd[l]);
        const double e = (dq - integral).cwiseAbs().maxCoeff();
        qd_consistent.add(e < 2e-4 + 1e-3 * dq.cwiseAbs().maxCoeff(), e, where);
      }
    }
  }
  // At touchdown the landing feet (the rear pair of the plane for two_leg_jump, else all four)
  // reach the landing ground, on its side of the edge.
  for (int l = 0; l < kLegCount; ++l) {
    const bool lands = motion != "two_leg_jump" || rear[l];
    const Sample& s = f.samples.back();
    const double dz = std::abs(s.foot[l].z() - plane.ground_land);
    const bool side = !plane.has_edge || plane.landing_side(plane.u(s.foot[l]));
    if (lands) landing.add(dz < 1e-3 && side, dz, at(s, l));
  }
  // Always: kinematics, statics, stationary feet and force-free swing legs.
  auto expect = [](const Tally& tally, const char* what) {
    INFO(tally.report(what));
    CHECK(tally.failed == 0);
  };
  expect(fk, "FK(q) = foot_pos");
  expect(statics, "tau = J^T(-R^T f)");
  expect(foot_still, "stance feet fixed");
  expect(foot_ground, "stance feet on the start ground");
  expect(swing_force, "swing feet carry no force");
  expect(swing_tau, "swing legs have no feed-forward torque");
  CHECK(stance_range.checked > 0);
  CHECK(swing_range.checked > 0);
  // Limits, by constraint group.
  auto limit = [&](int group, const Tally& tally, const char* what) {
    const std::string msg = tally.report(what);
    if (group_holds(group)) {
      INFO(msg);
      CHECK(tally.failed == 0);
    } else if (tally.failed) {
      WARN(motion << " (infeasible) " << msg);
    }
  };
  limit(2, stance_range, "stance joint range");
  limit(3, unilateral, "fz >= 0");
  limit(3, friction, "friction cone");
  limit(4, stance_torque, "stance |tau| <= limit");
  limit(4, stance_speed, "stance |qd| <= limit");
  // An IK branch switch at a kinematic singularity makes q kink (and qd exceed the speed limit):
  // only plans within the speed limits are required to be smooth.
  limit(4, qd_consistent, "qd = dq/dt");
  limit(5, swing_clear, "swing feet above the terrain, out of the obstacles");
  limit(5, landing, "landing feet on the landing ground at touchdown");
  limit(5, swing_range, "swing joint range");
  limit(5, swing_speed, "swing |qd| <= limit");
}

}  // namespace

TEST_CASE("Exported front_jump plan re-integrates and respects every limit", "[planfile]") {
  verify_plan_file("front_jump");
}

TEST_CASE("Exported vertical_jump plan re-integrates and respects every limit", "[planfile]") {
  verify_plan_file("vertical_jump");
}

TEST_CASE("Exported backflip plan re-integrates (limits checked if feasible)", "[planfile]") {
  verify_plan_file("backflip");
}

TEST_CASE("Exported two_leg_jump plan re-integrates (limits checked if feasible)", "[planfile]") {
  verify_plan_file("two_leg_jump");
}

TEST_CASE("Exported rear_jump plan re-integrates and respects every limit", "[planfile]") {
  verify_plan_file("rear_jump");
}

TEST_CASE("Exported side_jump plan (coronal plane) re-integrates about the roll axis",
          "[planfile]") {
  verify_plan_file("side_jump");
}

TEST_CASE("Exported side_flip plan (coronal plane, mirrored) re-integrates about the roll axis",
          "[planfile]") {
  verify_plan_file("side_flip");
}

TEST_CASE("Exported side_flip plans at the ends of the range re-integrate (fast fold in flight)",
          "[planfile]") {
  verify_plan_file("side_flip", "--y 0.3 --z 0.2 --roll 6.283185307179586");
  verify_plan_file("side_flip", "--y -0.3 --z 0.3");
}

TEST_CASE("Exported desk_jump plan lands on the higher ground beyond the edge", "[planfile]") {
  verify_plan_file("desk_jump");
}

TEST_CASE("Exported platform_backflip plan lands on the lower ground behind the edge",
          "[planfile]") {
  verify_plan_file("platform_backflip");
}

TEST_CASE("Exported front_jump plan in a plane turned by 0.3 rad re-integrates about its axis",
          "[planfile]") {
  // The target on the plane of heading 0.3: (0.45, 0.45 tan 0.3).
  verify_plan_file("front_jump", "--heading 0.3 --x 0.45 --y 0.139201");
}

TEST_CASE("Exported yaw_spin plan re-integrates about the vertical and turns by its target",
          "[planfile]") {
  verify_plan_file("yaw_spin");
}

TEST_CASE("Exported window_jump plan keeps its feet out of the window's wall", "[planfile]") {
  verify_plan_file("window_jump");
}
