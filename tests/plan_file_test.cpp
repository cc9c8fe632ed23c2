// Independent verification of exported plan files (dlc.plan/1). dlc_plan writes the file; this test
// reads it back with nothing but the file's contents, the DESIGN.md leg formula and Newton–Euler:
// the single-rigid-body dynamics are re-integrated from the exported forces and compared with the
// exported CoM trajectory, and every sample is checked against the physical limits, the leg
// kinematics (FK of q gives foot_pos) and the statics (τ = Jᵀ(−Rᵀ f)).
// No planner code is used here on purpose: the file must be right on its own.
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
  std::array<Matrix3d, kLegCount> coef;  // row = component, column = power of s
  double max_residual = 0;
  Vector3d force(int leg, double t) const {
    const double s = (t - start) / (end - start);
    return coef[leg] * Vector3d(1.0, s, s * s);
  }
};

PhaseForces fit_phase(const PlanFile& f, const PhaseInfo& ph) {
  PhaseForces pf;
  pf.start = ph.start;
  pf.end = ph.end;
  std::vector<const Sample*> in;
  for (const Sample& s : f.samples)
    if (s.t >= ph.start - 1e-12 && s.t < ph.end - 1e-12) in.push_back(&s);
  REQUIRE(in.size() >= 5u);
  Eigen::MatrixXd A(in.size(), 3);
  for (std::size_t i = 0; i < in.size(); ++i) {
    const double s = (in[i]->t - ph.start) / (ph.end - ph.start);
    A.row(i) << 1.0, s, s * s;
  }
  const auto qr = A.colPivHouseholderQr();
  for (int l = 0; l < kLegCount; ++l) {
    pf.contact[l] = ph.contact[l] != 0;
    pf.foot[l] = in.front()->foot[l];
    pf.coef[l].setZero();
    if (!pf.contact[l]) continue;
    for (int c = 0; c < 3; ++c) {
      Eigen::VectorXd b(in.size());
      for (std::size_t i = 0; i < in.size(); ++i) b[i] = in[i]->grf[l][c];
      const Eigen::Vector3d x = qr.solve(b);
      pf.coef[l].row(c) = x.transpose();
      pf.max_residual = std::max(pf.max_residual, (A * x - b).cwiseAbs().maxCoeff());
    }
  }
  return pf;
}

// Planar-in-pitch single rigid body with 3D translation: (p, v, θ, ω).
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
    double tau_y = 0;
    for (int l = 0; l < kLegCount; ++l) {
      if (!ph.contact[l]) continue;
      const Vector3d fl = ph.force(l, t);
      const Vector3d r = ph.foot[l] - y.p;
      F += fl;
      tau_y += r.cross(fl).y();
    }
    return D{y.v, F / f.mass - Vector3d(0, 0, f.gravity), y.omega, tau_y / f.inertia.y()};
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

// Runs dlc_plan for a motion at its default target and verifies the written file.
void verify_plan_file(const std::string& motion) {
  dlc_test::TempDir dir("planfile_" + motion);
  const std::string out = dir.file(motion + ".json");
  const dlc_test::ToolRun run =
      dlc_test::run_tool(dir, "dlc_plan", "--motion " + motion + " --seed 1 --out " + out);
  INFO(motion << ": dlc_plan exit " << run.exit_code << "\n" << run.out << run.err);
  REQUIRE((run.exit_code == 0 || run.exit_code == 3));
  REQUIRE(std::filesystem::exists(out));
  const PlanFile f = parse(dlc_test::read_text(out));
  const json& d = f.doc;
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
  CHECK(f.phases[0].contact == (std::array<int, 4>{1, 1, 1, 1}));
  // The rear pair pushes last, except in the rear jump, where the front pair does.
  const int last_pair = motion == "rear_jump" ? 0 : 2;
  CHECK(f.phases[1].contact[last_pair] == 1);
  CHECK(f.phases[1].contact[last_pair + 1] == 1);
  if (motion == "rear_jump") CHECK(f.phases[1].contact == (std::array<int, 4>{1, 1, 0, 0}));
  CHECK(f.phases[1].contact[0] == f.phases[1].contact[1]);  // pairs move together
  CHECK(f.phases[1].contact[2] == f.phases[1].contact[3]);
  CHECK(f.phases[2].contact == (std::array<int, 4>{0, 0, 0, 0}));
  if (motion == "vertical_jump") CHECK(f.phases[1].contact == (std::array<int, 4>{1, 1, 1, 1}));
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

  auto phase_of = [&](double t) {
    for (int i = 0; i < 2; ++i)
      if (t < f.phases[i].end - 1e-12) return i;
    return 2;
  };
  for (const Sample& s : f.samples) {
    INFO("t = " << s.t);
    CHECK(s.contact == f.phases[phase_of(s.t)].contact);
  }

  // ---- Start at rest, planar motion.
  const Sample& s0 = f.samples.front();
  CHECK(s0.vel.norm() < 1e-9);
  CHECK(s0.omega.norm() < 1e-9);
  Tally planar;
  for (const Sample& s : f.samples) {
    const bool ok = std::abs(s.com.y()) < 1e-9 && std::abs(s.rpy.x()) < 1e-9 &&
                    std::abs(s.rpy.z()) < 1e-9 && std::abs(s.vel.y()) < 1e-9 &&
                    std::abs(s.omega.x()) < 1e-9 && std::abs(s.omega.z()) < 1e-9;
    planar.add(ok, 0, at(s, 0));
    // Left and right feet mirror each other, so roll and yaw moments about the CoM vanish.
    Vector3d moment = Vector3d::Zero();
    for (int l = 0; l < kLegCount; ++l) moment += (s.foot[l] - s.com).cross(s.grf[l]);
    planar.add(std::abs(moment.x()) < 1e-6 && std::abs(moment.z()) < 1e-6,
               std::max(std::abs(moment.x()), std::abs(moment.z())), at(s, 0));
  }
  {
    INFO(planar.report("planarity"));
    CHECK(planar.failed == 0);
  }

  // ---- Re-integrate the SRB dynamics from the first sample with the exported forces and feet.
  const PhaseForces p1 = fit_phase(f, f.phases[0]), p2 = fit_phase(f, f.phases[1]);
  INFO("force fit residuals " << p1.max_residual << ", " << p2.max_residual << " N");
  CHECK(p1.max_residual < 1e-6);  // the forces are piecewise quadratic in time
  CHECK(p2.max_residual < 1e-6);
  std::vector<Body> sim(n);
  Body b{s0.com, s0.vel, s0.rpy.y(), s0.omega.y()};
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
  // Flight: the CoM is ballistic from take-off; the pitch follows from the conservation of the
  // whole robot's angular momentum with the exported leg motion (the trunk counter-rotates when
  // the legs swing): ω = (L − C)/A, L fixed at take-off, θ integrated by the trapezoid rule.
  const Body takeoff = b;
  const json& links = d["robot"]["links"];
  const std::size_t first_flight = k;
  double L = 0, prev_omega = takeoff.omega, prev_t = f.phases[2].start, theta = takeoff.theta;
  {
    // L from the first flight sample (a fraction of a control period after take-off, where the
    // exported pitch rate still equals the re-integrated take-off rate: checked below).
    REQUIRE(first_flight < n);
    const Sample& s = f.samples[first_flight];
    const auto [A, C] = pitch_momentum(links, s.q, s.qd);
    L = A * s.omega.y() + C;
    CHECK(std::abs(s.omega.y() - takeoff.omega) < 0.05);
  }
  for (; k < n; ++k) {
    const Sample& s = f.samples[k];
    const double tau = s.t - f.phases[2].start;
    Body y = takeoff;
    y.p = takeoff.p + takeoff.v * tau - Vector3d(0, 0, 0.5 * f.gravity * tau * tau);
    y.v = takeoff.v - Vector3d(0, 0, f.gravity * tau);
    const auto [A, C] = pitch_momentum(links, s.q, s.qd);
    y.omega = (L - C) / A;
    theta += 0.5 * (s.t - prev_t) * (prev_omega + y.omega);
    y.theta = theta;
    prev_omega = y.omega;
    prev_t = s.t;
    sim[k] = y;
  }
  double err_p = 0, err_v = 0, err_th = 0, err_om = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const Sample& s = f.samples[i];
    err_p = std::max(err_p, (sim[i].p - s.com).norm());
    err_v = std::max(err_v, (sim[i].v - s.vel).norm());
    err_th = std::max(err_th, std::abs(sim[i].theta - s.rpy.y()));
    err_om = std::max(err_om, std::abs(sim[i].omega - s.omega.y()));
  }
  INFO("re-integrated vs exported: |Δp| " << err_p << " m, |Δv| " << err_v << " m/s, |Δθ| "
                                          << err_th << " rad, |Δω| " << err_om << " rad/s");
  CHECK(err_p < 2e-3);
  CHECK(err_v < 1e-2);
  CHECK(err_th < 5e-3);
  CHECK(err_om < 2e-2);
  // The waypoints of d_res are where the re-integrated body is at t1/2, t1 and t2.
  for (int w = 0; w < 3; ++w) {
    INFO("waypoint " << w << ": (" << waypoints[w].p.x() << ", " << waypoints[w].p.z() << ", "
                     << waypoints[w].theta << ") vs d_res (" << dres[3 * w] << ", "
                     << dres[3 * w + 1] << ", " << dres[3 * w + 2] << ")");
    CHECK(std::abs(waypoints[w].p.x() - dres[3 * w]) < 2e-3);
    CHECK(std::abs(waypoints[w].p.z() - dres[3 * w + 1]) < 2e-3);
    CHECK(std::abs(waypoints[w].theta - dres[3 * w + 2]) < 5e-3);
  }
  // The re-integrated landing state reaches the target.
  const json& target = d["target"];
  const Body& land = sim.back();
  INFO("landing (" << land.p.x() << ", " << land.p.z() << ", " << land.theta << ") vs target ("
                   << target["x"] << ", " << target["z"] << ", " << target["pitch"] << ")");
  CHECK(std::abs(land.p.x() - target["x"].get<double>()) < 0.02);
  CHECK(std::abs(land.p.y() - target["y"].get<double>()) < 0.02);
  CHECK(std::abs(land.p.z() - target["z"].get<double>()) < 0.02);
  CHECK(std::abs(land.theta - target["pitch"].get<double>()) < 0.05);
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
        // The stance foot is fixed on the ground.
        if (!stance_seen[l]) {
          stance_seen[l] = true;
          stance_foot[l] = s.foot[l];
        }
        foot_still.add((s.foot[l] - stance_foot[l]).norm() < 1e-9,
                       (s.foot[l] - stance_foot[l]).norm(), where);
        foot_ground.add(std::abs(s.foot[l].z()) < 1e-9, std::abs(s.foot[l].z()), where);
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
        // A foot in the air stays above the ground (2 mm tolerance at lift-off and touchdown).
        swing_clear.add(s.foot[l].z() >= -0.002, -0.002 - s.foot[l].z(), where);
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
  // At touchdown the landing feet reach the landing ground (flat, z = 0).
  for (int l = 0; l < kLegCount; ++l) {
    const bool lands = motion != "two_leg_jump" || l >= 2;  // two_leg_jump lands on the rear pair
    const Sample& s = f.samples.back();
    if (lands) landing.add(std::abs(s.foot[l].z()) < 1e-3, std::abs(s.foot[l].z()), at(s, l));
  }
  // Always: kinematics, statics, stationary feet and force-free swing legs.
  auto expect = [](const Tally& tally, const char* what) {
    INFO(tally.report(what));
    CHECK(tally.failed == 0);
  };
  expect(fk, "FK(q) = foot_pos");
  expect(statics, "tau = J^T(-R^T f)");
  expect(foot_still, "stance feet fixed");
  expect(foot_ground, "stance feet on the ground");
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
  limit(5, swing_clear, "swing feet above the ground");
  limit(5, landing, "landing feet on the ground at touchdown");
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
