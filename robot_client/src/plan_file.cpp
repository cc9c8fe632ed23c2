// The plan file reader: dlc.plan/1 and dlc.plan/2 -> PlanFile (the JointTrajectory and the rest of
// the file the robot side and the simulator use).
#include "dlc_robot/plan_file.hpp"

#include <cmath>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "dlc_types/constants.hpp"
#include "joint_names.hpp"

namespace dlc::robot {
namespace {

using nlohmann::json;
std::string num(double v) {
  return message_number(v);
}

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

std::string text(const json& obj, const std::string& key, const std::string& path) {
  const json& v = member(obj, key, path);
  if (!v.is_string()) fail(join(path, key), "expected a string, got " + v.dump());
  return v.get<std::string>();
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

// An array of 4 contact flags: 0 or 1 (or true and false).
std::array<bool, kLegs> contacts(const json& obj, const std::string& path) {
  const json& c = member(obj, "contact", path);
  if (!c.is_array() || c.size() != kLegs)
    fail(path + ".contact", "expected an array of 4 integers 0 or 1");
  std::array<bool, kLegs> out{};
  for (int leg = 0; leg < kLegs; ++leg) {
    const json& v = c[leg];
    if (v.is_boolean()) {
      out[leg] = v.get<bool>();
    } else if (v.is_number_integer() && (v.get<long long>() == 0 || v.get<long long>() == 1)) {
      out[leg] = v.get<long long>() == 1;
    } else {
      fail(path + ".contact[" + std::to_string(leg) + "]", "expected 0 or 1, got " + v.dump());
    }
  }
  return out;
}

// ---- terrain --------------------------------------------------------------------------------

[[noreturn]] void bad_terrain(const std::string& field, const std::string& what) {
  throw std::invalid_argument(field + ": " + what);
}

double finite_number(const json& v, const std::string& field) {
  if (!v.is_number()) bad_terrain(field, "expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) bad_terrain(field, "is not a finite number");
  return x;
}

std::array<double, 2> number_pair(const json& v, const std::string& field) {
  if (!v.is_array() || v.size() != 2)
    bad_terrain(field, "expected an array of 2 numbers, got " + v.dump());
  return {finite_number(v[0], field + "[0]"), finite_number(v[1], field + "[1]")};
}

std::array<double, 2> interval(const json& v, const std::string& field) {
  const std::array<double, 2> a = number_pair(v, field);
  if (!(a[0] < a[1]))
    bad_terrain(field, "the interval must be ordered, lower < upper (got " + v.dump() + ")");
  return a;
}

void reject_unknown_keys(const json& obj, const std::set<std::string>& allowed,
                         const std::string& field) {
  for (const auto& item : obj.items())
    if (!allowed.count(item.key())) {
      std::string list;
      for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
      bad_terrain(field, "unknown key '" + item.key() + "' (allowed: " + list + ")");
    }
}

// terrain.direction and terrain.heading: either or both (then they must agree).
void read_heading(const json& j, types::PlanTerrain* t) {
  const bool has_direction = j.contains("direction"), has_heading = j.contains("heading");
  if (has_direction) {
    const std::array<double, 2> d = number_pair(j["direction"], "terrain.direction");
    const double norm = std::hypot(d[0], d[1]);
    if (std::abs(norm - 1) > 1e-3)
      bad_terrain("terrain.direction",
                  "must be a unit vector (its length is " + std::to_string(norm) + ")");
    t->direction = {d[0] / norm, d[1] / norm};
    t->heading = std::atan2(t->direction[1], t->direction[0]);
  }
  if (has_heading) {
    const double h = finite_number(j["heading"], "terrain.heading");
    if (has_direction) {
      if (std::abs(std::remainder(h - t->heading, 2 * types::kPi)) > 1e-3)
        bad_terrain("terrain.heading", std::to_string(h) +
                                           " does not match the direction (atan2 = " +
                                           std::to_string(t->heading) + ")");
    } else {
      t->direction = {std::cos(h), std::sin(h)};
    }
    t->heading = h;
  }
}

std::vector<types::Rectangle> read_obstacles(const json& obs) {
  if (!obs.is_array()) bad_terrain("terrain.obstacles", "expected an array, got " + obs.dump());
  std::vector<types::Rectangle> out;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    const std::string field = "terrain.obstacles[" + std::to_string(i) + "]";
    const json& o = obs[i];
    if (!o.is_object()) bad_terrain(field, "expected an object {\"u\": [u0, u1], \"z\": [z0, z1]}");
    reject_unknown_keys(o, {"u", "z"}, field);
    if (!o.contains("u")) bad_terrain(field + ".u", "is missing");
    if (!o.contains("z")) bad_terrain(field + ".z", "is missing");
    const auto u = interval(o["u"], field + ".u");
    const auto z = interval(o["z"], field + ".z");
    out.push_back({u[0], u[1], z[0], z[1]});
  }
  return out;
}

// ---- the plan -------------------------------------------------------------------------------

// schema, motion, feasible, dt and the controller block. Returns whether the schema is plan/2.
bool read_header(const json& j, JointTrajectory* tr) {
  const json& schema = member(j, "schema", "");
  if (!schema.is_string()) fail("schema", "expected a string, got " + schema.dump());
  const bool v2 = schema.get<std::string>() == "dlc.plan/2";
  if (!v2 && schema.get<std::string>() != "dlc.plan/1")
    fail("schema", "'" + schema.get<std::string>() +
                       "' is not a supported plan schema (\"dlc.plan/1\", \"dlc.plan/2\")");
  const json& motion = member(j, "motion", "");
  if (!motion.is_string()) fail("motion", "expected a string, got " + motion.dump());
  tr->motion = motion.get<std::string>();

  const json& feasible = member(j, "feasible", "");
  if (!feasible.is_boolean()) fail("feasible", "expected true or false, got " + feasible.dump());
  tr->feasible = feasible.get<bool>();

  tr->dt = number(j, "dt", "");
  if (const auto controller = j.find("controller"); controller != j.end()) {
    if (!controller->is_object()) fail("controller", "expected an object");
    if (controller->contains("liftoff_lead_s")) {
      tr->liftoff_lead_s = number(*controller, "liftoff_lead_s", "controller");
      if (!(tr->liftoff_lead_s >= 0 && tr->liftoff_lead_s <= kMaxLiftoffLead))
        fail("controller.liftoff_lead_s",
             "must be in [0, " + num(kMaxLiftoffLead) + "] s, got " + num(tr->liftoff_lead_s));
    }
    if (const auto mode = controller->find("landing_mode"); mode != controller->end()) {
      const std::string name = mode->is_string() ? mode->get<std::string>() : mode->dump();
      if (const auto parsed = types::landing_mode_from_string(name))
        tr->landing_mode = *parsed;
      else
        fail("controller.landing_mode", "expected \"four_feet\" or \"rear_pair\", got " + name);
    }
  }
  return v2;
}

// The robot block: limits, stand pose, leg geometry and mass.
void read_robot(const json& j, JointTrajectory* tr) {
  const json& robot = member(j, "robot", "");
  if (!robot.is_object()) fail("robot", "expected an object");
  const auto torque = numbers<3>(robot, "torque_limits", "robot");
  const auto jmin = numbers<3>(robot, "joint_min", "robot");
  const auto jmax = numbers<3>(robot, "joint_max", "robot");
  tr->robot.velocity_limit = number(robot, "velocity_limit", "robot");
  for (int leg = 0; leg < kLegs; ++leg)
    for (int k = 0; k < 3; ++k) {
      tr->robot.torque_limit[3 * leg + k] = torque[k];
      tr->robot.joint_min[3 * leg + k] = jmin[k];
      tr->robot.joint_max[3 * leg + k] = jmax[k];
    }
  if (robot.contains("stand_joints")) {
    tr->robot.stand_joints = numbers<3>(robot, "stand_joints", "robot");
    tr->robot.has_stand_joints = true;
    for (int k = 0; k < 3; ++k)
      if (!(tr->robot.stand_joints[k] >= jmin[k] && tr->robot.stand_joints[k] <= jmax[k]))
        fail("robot.stand_joints",
             "joint " + std::to_string(k) + " = " + num(tr->robot.stand_joints[k]) +
                 " is outside the joint range [" + num(jmin[k]) + ", " + num(jmax[k]) + "]");
  }
  if (const auto links = robot.find("links"); links != robot.end()) {
    const std::string path = "robot.links";
    LegGeometry& g = tr->robot.geometry;
    g.hip_offset = numbers<3>(*links, "hip_offset", path);
    g.abad_link = number(*links, "abad_link", path);
    g.knee_offset_y = number(*links, "knee_offset_y", path);
    g.thigh = number(*links, "thigh", path);
    g.shank = number(*links, "shank", path);
    if (links->contains("foot_radius"))  // plan/2; plan/1 files take the feet as points
      g.foot_radius = number(*links, "foot_radius", path);
    if (!g.valid()) fail(path, "the leg lengths must be positive numbers");
    tr->robot.mass = number(robot, "mass", "robot");  // with the legs: the stance feedback's mass
    if (!(tr->robot.mass > 0)) fail("robot.mass", "must be positive, got " + num(tr->robot.mass));
  }
}

// The trunk state and the feet of one sample (keys k: plan/2 base_*, plan/1 com_*).
void read_body_state(const json& js, const std::string& path, const char* const k[4],
                     PlanSample* s) {
  s->base_rpy = numbers<3>(js, k[0], path);
  s->base_omega = numbers<3>(js, k[1], path);
  s->base_pos = numbers<3>(js, k[2], path);
  s->base_vel = numbers<3>(js, k[3], path);
  const json& feet = member(js, "foot_pos", path);
  if (!feet.is_array() || feet.size() != kLegs)
    fail(path + ".foot_pos", "expected an array of 4 positions");
  for (int leg = 0; leg < kLegs; ++leg) {
    const json& f = feet[leg];
    const std::string name = path + ".foot_pos[" + std::to_string(leg) + "]";
    if (!f.is_array() || f.size() != 3 || !f[0].is_number() || !f[1].is_number() ||
        !f[2].is_number())
      fail(name, "expected 3 numbers");
    s->foot_pos[leg] = {f[0].get<double>(), f[1].get<double>(), f[2].get<double>()};
  }
}

// The trunk state keys of a schema: plan/2 names the trunk frame base_* (its com_* are the whole
// robot's CoM); plan/1's com_* were the trunk, which the planner then took for the CoM.
const char* const* trunk_keys(bool v2) {
  static const char* const kBase[4] = {"base_rpy", "base_omega", "base_pos", "base_vel"};
  static const char* const kPlan1[4] = {"com_rpy", "com_omega", "com_pos", "com_vel"};
  return v2 ? kBase : kPlan1;
}

void read_samples(const json& j, bool v2, JointTrajectory* tr) {
  const char* const* k = trunk_keys(v2);
  const json& samples = member(j, "samples", "");
  if (!samples.is_array()) fail("samples", "expected an array");
  tr->samples.reserve(samples.size());
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const std::string path = "samples[" + std::to_string(i) + "]";
    const json& js = samples[i];
    if (!js.is_object()) fail(path, "expected an object");
    PlanSample s;
    s.t = number(js, "t", path);
    s.q = numbers<kJoints>(js, "q", path);
    s.qd = numbers<kJoints>(js, "qd", path);
    s.tau = numbers<kJoints>(js, "tau", path);
    // The body state is all or nothing: the first sample decides, every other must then have it.
    if (i == 0)
      tr->has_body_state = js.contains(k[0]) && js.contains(k[1]) && js.contains(k[2]) &&
                           js.contains(k[3]) && js.contains("foot_pos");
    if (tr->has_body_state) read_body_state(js, path, k, &s);
    s.contact = contacts(js, path);
    tr->samples.push_back(s);
  }
}

// obj[key] when it is an array of 3 numbers.
std::optional<Vec3> three_numbers(const json& obj, const char* key) {
  const auto it = obj.find(key);
  if (it == obj.end() || !it->is_array() || it->size() != 3) return std::nullopt;
  for (const json& v : *it)
    if (!v.is_number()) return std::nullopt;
  return Vec3{(*it)[0].get<double>(), (*it)[1].get<double>(), (*it)[2].get<double>()};
}

// obj.foot_pos when it is 4 arrays of 3 numbers.
std::optional<std::array<Vec3, kLegs>> four_positions(const json& obj) {
  const auto it = obj.find("foot_pos");
  if (it == obj.end() || !it->is_array() || it->size() != kLegs) return std::nullopt;
  std::array<Vec3, kLegs> out{};
  for (int leg = 0; leg < kLegs; ++leg) {
    const json& f = (*it)[leg];
    if (!f.is_array() || f.size() != 3) return std::nullopt;
    for (int k = 0; k < 3; ++k) {
      if (!f[k].is_number()) return std::nullopt;
      out[leg][k] = f[k].get<double>();
    }
  }
  return out;
}

// Per sample, the whole robot where the sample has it, into the trajectory's samples (read_samples
// checked the samples); whether each has it.
std::vector<bool> read_whole_body(const json& samples, JointTrajectory* tr) {
  std::vector<bool> has(samples.size(), false);
  for (std::size_t i = 0; i < samples.size(); ++i) {
    const json& js = samples[i];
    const auto com = three_numbers(js, "com_pos"), vel = three_numbers(js, "com_vel");
    const auto h = three_numbers(js, "h_ang");
    if (!(com && vel && h)) continue;
    PlanSample& s = tr->samples[i];
    s.com_pos = *com;
    s.com_vel = *vel;
    s.h_ang = *h;
    has[i] = true;
  }
  return has;
}

std::optional<types::PlanTarget> read_target(const json& j) {
  const auto it = j.find("target");
  if (it == j.end()) return std::nullopt;
  types::PlanTarget t;
  t.x = number(*it, "x", "target");
  t.y = number(*it, "y", "target");
  t.z = number(*it, "z", "target");
  t.pitch = number(*it, "pitch", "target");
  if (it->contains("roll")) t.roll = number(*it, "roll", "target");
  if (it->contains("yaw")) t.yaw = number(*it, "yaw", "target");
  if (const auto apex = it->find("apex"); apex != it->end() && !apex->is_null())
    t.apex = number(*it, "apex", "target");
  return t;
}

std::optional<std::vector<types::PlanPhase>> read_phases(const json& j) {
  const auto it = j.find("phases");
  if (it == j.end()) return std::nullopt;
  if (!it->is_array()) fail("phases", "expected an array");
  std::vector<types::PlanPhase> out;
  for (std::size_t i = 0; i < it->size(); ++i) {
    const std::string path = "phases[" + std::to_string(i) + "]";
    const json& p = (*it)[i];
    types::PlanPhase ph;
    ph.name = text(p, "name", path);
    // A flight phase has to say when it starts (the take-off).
    if (p.contains("start") || ph.name == "flight") ph.start = number(p, "start", path);
    if (p.contains("end")) ph.end = number(p, "end", path);
    if (p.contains("contact")) ph.contact = contacts(p, path);
    out.push_back(ph);
  }
  return out;
}

JointTrajectory parse_trajectory(const json& j, bool* v2) {
  JointTrajectory tr;
  *v2 = read_header(j, &tr);
  read_robot(j, &tr);
  read_samples(j, *v2, &tr);
  return tr;
}

// What the file has beyond the trajectory (parse_trajectory has checked its samples).
void parse_rest(const json& j, PlanFile* p) {
  p->target = read_target(j);
  if (const json& robot = j.at("robot"); robot.contains("name"))
    p->robot_name = text(robot, "name", "robot");
  p->phases = read_phases(j);
  const json& samples = j.at("samples");
  if (!samples.empty()) {
    const char* const* k = trunk_keys(p->plan2);
    p->start = PlanStart{numbers<3>(samples[0], k[2], "samples[0]"),
                         numbers<3>(samples[0], k[0], "samples[0]"), four_positions(samples[0])};
  }
  if (p->plan2) p->has_whole_body = read_whole_body(samples, &p->trajectory);
  if (const auto t = j.find("terrain"); t != j.end() && !t->is_null()) {
    try {
      p->terrain = parse_plan_terrain(*t);
    } catch (const std::invalid_argument& e) {
      throw PlanError{e.what()};  // "terrain.<field>: ..."
    }
  }
}

// parse(j), with any problem as a message starting with prefix; empty on success.
template <typename Parse>
std::string guarded(const std::string& prefix, const json& j, Parse&& parse) {
  try {
    parse(j);
    return "";
  } catch (const PlanError& e) {
    return prefix + e.message;
  } catch (const std::exception& e) {
    return prefix + e.what();
  } catch (...) {
    return prefix + "unknown error";
  }
}

// The document of the file at path, handed to parse; a message naming the file on any problem.
template <typename Parse>
std::string read_plan(const std::string& path, Parse&& parse) {
  const std::string prefix = "plan file " + path + ": ";
  json j;
  try {
    std::ifstream f(path, std::ios::binary);
    if (!f) return prefix + "cannot be opened for reading";
    std::ostringstream text;
    text << f.rdbuf();
    if (f.bad()) return prefix + "read error";
    j = json::parse(text.str());
  } catch (const json::parse_error& e) {
    return prefix + "malformed JSON (" + e.what() + ")";
  } catch (const std::exception& e) {
    return prefix + e.what();
  }
  return guarded(prefix, j, std::forward<Parse>(parse));
}

void parse_plan_file(const json& j, PlanFile* out) {
  PlanFile p;
  p.trajectory = parse_trajectory(j, &p.plan2);
  parse_rest(j, &p);
  *out = std::move(p);
}

}  // namespace

types::PlanTerrain parse_plan_terrain(const json& j) {
  if (!j.is_object()) bad_terrain("terrain", "expected an object, got " + j.dump());
  reject_unknown_keys(j,
                      {"plane", "direction", "heading", "ground_start", "ground_land", "edge",
                       "land_side", "obstacles"},
                      "terrain");
  types::PlanTerrain t;
  if (j.contains("plane")) {
    const json& p = j["plane"];
    if (!p.is_string() || (p != "sagittal" && p != "coronal" && p != "3d"))
      bad_terrain("terrain.plane", "expected \"sagittal\", \"coronal\" or \"3d\", got " + p.dump());
    t.plane = p.get<std::string>();
  }
  read_heading(j, &t);
  if (j.contains("ground_start"))
    t.ground_start = finite_number(j["ground_start"], "terrain.ground_start");
  if (j.contains("ground_land"))
    t.ground_land = finite_number(j["ground_land"], "terrain.ground_land");
  if (j.contains("edge") && !j["edge"].is_null()) t.edge = finite_number(j["edge"], "terrain.edge");
  if (j.contains("land_side")) {
    const json& side = j["land_side"];
    if (!side.is_number_integer() || (side.get<int>() != 1 && side.get<int>() != -1))
      bad_terrain("terrain.land_side", "must be 1 or -1, got " + side.dump());
    t.land_side = side.get<int>();
  }
  if (!t.edge && t.ground_land != t.ground_start)
    bad_terrain("terrain.edge", "is required (a number) when ground_start (" +
                                    std::to_string(t.ground_start) + ") and ground_land (" +
                                    std::to_string(t.ground_land) + ") differ");
  if (j.contains("obstacles")) t.obstacles = read_obstacles(j["obstacles"]);
  return t;
}

double PlanFile::takeoff_time() const {
  double t = 0;
  if (phases)
    for (const types::PlanPhase& ph : *phases)
      if (ph.name == "flight") t = ph.start;
  return t;
}

std::string load_plan_file(const std::string& path, PlanFile* out) {
  if (out == nullptr) return "plan file " + path + ": no output plan given";
  return read_plan(path, [out](const json& j) { parse_plan_file(j, out); });
}

std::string read_plan_document(const nlohmann::json& j, const std::string& what, PlanFile* out) {
  if (out == nullptr) return what + ": no output plan given";
  return guarded(what + ": ", j, [out](const json& doc) { parse_plan_file(doc, out); });
}

std::string load_plan_file(const std::string& path, JointTrajectory* out) {
  if (out == nullptr) return "plan file " + path + ": no output trajectory given";
  return read_plan(path, [out](const json& j) {
    bool v2 = false;
    *out = parse_trajectory(j, &v2);
  });
}

}  // namespace dlc::robot
