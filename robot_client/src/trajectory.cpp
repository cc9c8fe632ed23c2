// JointTrajectory: time-indexed lookup, validation against the plan's own limits, and the
// dlc.plan/1 and dlc.plan/2 reader.
#include "dlc_robot/trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <utility>

#include "joint_names.hpp"

namespace dlc::robot {

namespace {

constexpr double kRelTol = 1e-6;  // limits are checked with this relative slack
constexpr double kAbsTol = 1e-6;  // joint ranges (rad) and the dt grid (fraction of dt)

std::string num(double v) {
  std::ostringstream s;
  s.precision(9);
  s << v;
  return s.str();
}

std::string where(std::size_t i, double t) {
  return "sample " + std::to_string(i) + " (t = " + num(t) + " s)";
}

}  // namespace

TrajectorySample JointTrajectory::at(double t) const {
  if (samples.empty()) return TrajectorySample{};
  const std::size_t n = samples.size();
  if (!(t > 0.0)) t = 0.0;  // also NaN
  if (t > samples.back().t) t = samples.back().t;
  if (n == 1) {
    TrajectorySample s = samples.front();
    s.t = t;
    return s;
  }
  // Samples sit on the uniform dt grid, except the last, which may be closer to its predecessor:
  // a direct index, then a bounded correction for rounding and the short last interval.
  std::size_t i = 0;
  if (dt > 0.0 && std::isfinite(dt)) {
    const double k = std::floor(t / dt);
    i = k <= 0.0 ? 0 : std::min(static_cast<std::size_t>(k), n - 2);
  }
  while (i > 0 && samples[i].t > t) --i;
  while (i + 2 < n && samples[i + 1].t <= t) ++i;

  const TrajectorySample& a = samples[i];
  const TrajectorySample& b = samples[i + 1];
  const double span = b.t - a.t;
  double w = span > 0.0 ? (t - a.t) / span : 1.0;
  w = std::clamp(w, 0.0, 1.0);

  TrajectorySample s;
  s.t = t;
  for (int j = 0; j < kJoints; ++j) {
    s.q[j] = a.q[j] + w * (b.q[j] - a.q[j]);
    s.qd[j] = a.qd[j] + w * (b.qd[j] - a.qd[j]);
    s.tau[j] = a.tau[j] + w * (b.tau[j] - a.tau[j]);
  }
  auto lerp = [w](const Vec3& x, const Vec3& y) {
    return Vec3{x[0] + w * (y[0] - x[0]), x[1] + w * (y[1] - x[1]), x[2] + w * (y[2] - x[2])};
  };
  s.rpy = lerp(a.rpy, b.rpy);
  s.omega = lerp(a.omega, b.omega);
  s.com = lerp(a.com, b.com);
  s.com_vel = lerp(a.com_vel, b.com_vel);
  for (int leg = 0; leg < kLegs; ++leg) s.feet[leg] = lerp(a.feet[leg], b.feet[leg]);
  s.contact = (t >= b.t) ? b.contact : a.contact;
  return s;
}

std::string JointTrajectory::validate() const {
  if (samples.empty()) return "the trajectory has no samples";
  if (!std::isfinite(dt) || dt <= 0.0) return "dt = " + num(dt) + " must be a number > 0";
  for (int j = 0; j < kJoints; ++j) {
    const std::string jn = "joint " + std::to_string(j) + " (" + joint_name(j) + ")";
    if (!std::isfinite(torque_limit[j]) || torque_limit[j] <= 0.0)
      return "torque limit of " + jn + " = " + num(torque_limit[j]) + " must be a number > 0";
    if (!std::isfinite(joint_min[j]) || !std::isfinite(joint_max[j]) || joint_min[j] > joint_max[j])
      return "joint range of " + jn + " [" + num(joint_min[j]) + ", " + num(joint_max[j]) +
             "] is not a finite interval";
  }
  if (!std::isfinite(velocity_limit) || velocity_limit <= 0.0)
    return "velocity limit = " + num(velocity_limit) + " must be a number > 0";
  if (samples.front().t != 0.0)
    return "sample 0: t = " + num(samples.front().t) + " s, the first sample must be at t = 0";

  const std::size_t n = samples.size();
  for (std::size_t i = 0; i < n; ++i) {
    const TrajectorySample& s = samples[i];
    if (!std::isfinite(s.t)) return where(i, s.t) + ": t is not a finite number";
    if (i > 0 && !(s.t > samples[i - 1].t))
      return where(i, s.t) +
             ": time does not increase (previous sample at t = " + num(samples[i - 1].t) + " s)";
    // The uniform grid that at() indexes: t_i = i·dt, the last sample at most dt after the
    // previous one.
    const double grid = static_cast<double>(i) * dt;
    if (i + 1 < n || n == 1) {
      if (std::abs(s.t - grid) > kAbsTol * dt)
        return where(i, s.t) + ": t is not on the dt grid (expected " + num(grid) + " s)";
    } else if (s.t > grid + kAbsTol * dt) {
      return where(i, s.t) + ": the last sample is more than dt = " + num(dt) +
             " s after the previous one";
    }
    if (has_body_state) {
      bool finite = true;
      for (const Vec3* v :
           {&s.rpy, &s.omega, &s.com, &s.com_vel, &s.feet[0], &s.feet[1], &s.feet[2], &s.feet[3]})
        for (double x : *v) finite = finite && std::isfinite(x);
      if (!finite)
        return where(i, s.t) + ": the body state (com_*, foot_pos) is not all finite numbers";
    }
    for (int j = 0; j < kJoints; ++j) {
      // Built only for a failure: the checks of a whole plan then allocate nothing.
      auto jn = [&] { return ", joint " + std::to_string(j) + " (" + joint_name(j) + ")"; };
      if (!std::isfinite(s.q[j])) return where(i, s.t) + jn() + ": q is not a finite number";
      if (!std::isfinite(s.qd[j])) return where(i, s.t) + jn() + ": qd is not a finite number";
      if (!std::isfinite(s.tau[j])) return where(i, s.t) + jn() + ": tau is not a finite number";
      if (std::abs(s.tau[j]) > torque_limit[j] * (1.0 + kRelTol))
        return where(i, s.t) + jn() + ": tau = " + num(s.tau[j]) +
               " N·m exceeds the torque limit " + num(torque_limit[j]);
      if (std::abs(s.qd[j]) > velocity_limit * (1.0 + kRelTol))
        return where(i, s.t) + jn() + ": qd = " + num(s.qd[j]) +
               " rad/s exceeds the velocity limit " + num(velocity_limit);
      if (s.q[j] < joint_min[j] - kAbsTol || s.q[j] > joint_max[j] + kAbsTol)
        return where(i, s.t) + jn() + ": q = " + num(s.q[j]) + " rad is outside the joint range [" +
               num(joint_min[j]) + ", " + num(joint_max[j]) + "]";
    }
    for (int leg = 0; leg < kLegs; ++leg)
      if (s.contact[leg] > 1)
        return where(i, s.t) + ", leg " + std::to_string(leg) +
               ": contact = " + std::to_string(s.contact[leg]) + " is neither 0 nor 1";
  }
  return "";
}

// ---- dlc.plan/1 reader ---------------------------------------------------------------------

namespace {

using nlohmann::json;

// Thrown only inside load_plan_file, never out of it.
struct PlanError {
  std::string message;
};

[[noreturn]] void fail(const std::string& key, const std::string& what) {
  throw PlanError{"key '" + key + "': " + what};
}

const json& member(const json& obj, const std::string& key, const std::string& path) {
  if (!obj.is_object()) fail(path.empty() ? key : path, "the enclosing value is not an object");
  const auto it = obj.find(key);
  if (it == obj.end()) fail(path.empty() ? key : path + "." + key, "missing");
  return *it;
}

std::string join(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

double number(const json& obj, const std::string& key, const std::string& path) {
  const json& v = member(obj, key, path);
  if (!v.is_number()) fail(join(path, key), "expected a number, got " + v.dump());
  return v.get<double>();
}

template <std::size_t N>
std::array<double, N> numbers(const json& obj, const std::string& key, const std::string& path) {
  const json& v = member(obj, key, path);
  const std::string name = join(path, key);
  if (!v.is_array() || v.size() != N)
    fail(name, "expected an array of " + std::to_string(N) + " numbers" +
                   (v.is_array() ? ", got " + std::to_string(v.size()) : ""));
  std::array<double, N> out{};
  for (std::size_t k = 0; k < N; ++k) {
    if (!v[k].is_number())
      fail(name + "[" + std::to_string(k) + "]", "expected a number, got " + v[k].dump());
    out[k] = v[k].get<double>();
  }
  return out;
}

JointTrajectory parse_plan(const json& j) {
  JointTrajectory tr;
  const json& schema = member(j, "schema", "");
  if (!schema.is_string()) fail("schema", "expected a string, got " + schema.dump());
  // plan/2 names the trunk frame base_* (its com_* are the whole robot's CoM); plan/1's com_* were
  // the trunk, which the planner then took for the CoM.
  const bool v2 = schema.get<std::string>() == "dlc.plan/2";
  if (!v2 && schema.get<std::string>() != "dlc.plan/1")
    fail("schema", "'" + schema.get<std::string>() +
                       "' is not a supported plan schema (\"dlc.plan/1\", \"dlc.plan/2\")");
  const char* k_rpy = v2 ? "base_rpy" : "com_rpy";
  const char* k_omega = v2 ? "base_omega" : "com_omega";
  const char* k_pos = v2 ? "base_pos" : "com_pos";
  const char* k_vel = v2 ? "base_vel" : "com_vel";

  const json& motion = member(j, "motion", "");
  if (!motion.is_string()) fail("motion", "expected a string, got " + motion.dump());
  tr.motion = motion.get<std::string>();

  const json& feasible = member(j, "feasible", "");
  if (!feasible.is_boolean()) fail("feasible", "expected true or false, got " + feasible.dump());
  tr.feasible = feasible.get<bool>();

  tr.dt = number(j, "dt", "");
  if (const auto controller = j.find("controller"); controller != j.end()) {
    if (!controller->is_object()) fail("controller", "expected an object");
    if (controller->contains("liftoff_lead_s")) {
      tr.liftoff_lead_s = number(*controller, "liftoff_lead_s", "controller");
      if (!(tr.liftoff_lead_s >= 0 && tr.liftoff_lead_s <= kMaxLiftoffLead))
        fail("controller.liftoff_lead_s",
             "must be in [0, " + num(kMaxLiftoffLead) + "] s, got " + num(tr.liftoff_lead_s));
    }
    if (const auto mode = controller->find("landing_mode"); mode != controller->end()) {
      const std::string name = mode->is_string() ? mode->get<std::string>() : mode->dump();
      if (const auto parsed = types::landing_mode_from_string(name))
        tr.landing_mode = *parsed;
      else
        fail("controller.landing_mode", "expected \"four_feet\" or \"rear_pair\", got " + name);
    }
  }

  const json& robot = member(j, "robot", "");
  if (!robot.is_object()) fail("robot", "expected an object");
  const auto torque = numbers<3>(robot, "torque_limits", "robot");
  const auto jmin = numbers<3>(robot, "joint_min", "robot");
  const auto jmax = numbers<3>(robot, "joint_max", "robot");
  tr.velocity_limit = number(robot, "velocity_limit", "robot");
  for (int leg = 0; leg < kLegs; ++leg)
    for (int k = 0; k < 3; ++k) {
      tr.torque_limit[3 * leg + k] = torque[k];
      tr.joint_min[3 * leg + k] = jmin[k];
      tr.joint_max[3 * leg + k] = jmax[k];
    }
  if (robot.contains("stand_joints")) {
    tr.stand_joints = numbers<3>(robot, "stand_joints", "robot");
    tr.has_stand_joints = true;
    for (int k = 0; k < 3; ++k)
      if (!(tr.stand_joints[k] >= jmin[k] && tr.stand_joints[k] <= jmax[k]))
        fail("robot.stand_joints", "joint " + std::to_string(k) + " = " + num(tr.stand_joints[k]) +
                                       " is outside the joint range [" + num(jmin[k]) + ", " +
                                       num(jmax[k]) + "]");
  }

  if (const auto links = robot.find("links"); links != robot.end()) {
    const std::string path = "robot.links";
    tr.geometry.hip_offset = numbers<3>(*links, "hip_offset", path);
    tr.geometry.abad_link = number(*links, "abad_link", path);
    tr.geometry.knee_offset_y = number(*links, "knee_offset_y", path);
    tr.geometry.thigh = number(*links, "thigh", path);
    tr.geometry.shank = number(*links, "shank", path);
    if (links->contains("foot_radius"))  // plan/2; plan/1 files take the feet as points
      tr.geometry.foot_radius = number(*links, "foot_radius", path);
    if (!tr.geometry.valid()) fail(path, "the leg lengths must be positive numbers");
    tr.mass = number(robot, "mass", "robot");  // with the legs: the stance feedback's mass
    if (!(tr.mass > 0)) fail("robot.mass", "must be positive, got " + num(tr.mass));
  }

  const json& samples = member(j, "samples", "");
  if (!samples.is_array()) fail("samples", "expected an array");
  tr.samples.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::string path = "samples[" + std::to_string(i) + "]";
    const json& js = samples[i];
    if (!js.is_object()) fail(path, "expected an object");
    TrajectorySample s;
    s.t = number(js, "t", path);
    s.q = numbers<kJoints>(js, "q", path);
    s.qd = numbers<kJoints>(js, "qd", path);
    s.tau = numbers<kJoints>(js, "tau", path);
    // The body state is all or nothing: the first sample decides, every other must then have it.
    if (i == 0)
      tr.has_body_state = js.contains(k_rpy) && js.contains(k_omega) && js.contains(k_pos) &&
                          js.contains(k_vel) && js.contains("foot_pos");
    if (tr.has_body_state) {
      s.rpy = numbers<3>(js, k_rpy, path);
      s.omega = numbers<3>(js, k_omega, path);
      s.com = numbers<3>(js, k_pos, path);
      s.com_vel = numbers<3>(js, k_vel, path);
      const json& feet = member(js, "foot_pos", path);
      if (!feet.is_array() || feet.size() != kLegs)
        fail(path + ".foot_pos", "expected an array of 4 positions");
      for (int leg = 0; leg < kLegs; ++leg) {
        const json& f = feet[leg];
        const std::string name = path + ".foot_pos[" + std::to_string(leg) + "]";
        if (!f.is_array() || f.size() != 3 || !f[0].is_number() || !f[1].is_number() ||
            !f[2].is_number())
          fail(name, "expected 3 numbers");
        s.feet[leg] = {f[0].get<double>(), f[1].get<double>(), f[2].get<double>()};
      }
    }
    const json& c = member(js, "contact", path);
    if (!c.is_array() || c.size() != kLegs)
      fail(path + ".contact", "expected an array of 4 integers 0 or 1");
    for (int leg = 0; leg < kLegs; ++leg) {
      const json& v = c[leg];
      if (v.is_boolean()) {
        s.contact[leg] = v.get<bool>() ? 1 : 0;
      } else if (v.is_number_integer() && (v.get<long long>() == 0 || v.get<long long>() == 1)) {
        s.contact[leg] = static_cast<std::uint8_t>(v.get<long long>());
      } else {
        fail(path + ".contact[" + std::to_string(leg) + "]", "expected 0 or 1, got " + v.dump());
      }
    }
    tr.samples.push_back(s);
  }
  return tr;
}

}  // namespace

std::string load_plan_file(const std::string& path, JointTrajectory* out) {
  const std::string prefix = "plan file " + path + ": ";
  if (out == nullptr) return prefix + "no output trajectory given";
  try {
    std::ifstream f(path, std::ios::binary);
    if (!f) return prefix + "cannot be opened for reading";
    std::ostringstream text;
    text << f.rdbuf();
    if (f.bad()) return prefix + "read error";
    json j;
    try {
      j = json::parse(text.str());
    } catch (const json::parse_error& e) {
      return prefix + "malformed JSON (" + e.what() + ")";
    }
    JointTrajectory tr = parse_plan(j);
    *out = std::move(tr);
    return "";
  } catch (const PlanError& e) {
    return prefix + e.message;
  } catch (const std::exception& e) {
    return prefix + e.what();
  } catch (...) {
    return prefix + "unknown error";
  }
}

}  // namespace dlc::robot
