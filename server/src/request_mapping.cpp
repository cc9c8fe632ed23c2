// The request -> planner mapping: the request's fields into dlc::RequestFields, the defaults of
// dlc::resolve_request (as dlc_plan), then the planner's own checks (make_jump_setup) so that a bad
// request is answered from the I/O thread without taking a queue slot.
#include "dlc_server/request_mapping.hpp"

#include <cmath>
#include <cstdio>

#include "dlc/request_fields.hpp"

namespace dlc::server {
namespace {

// A client's string as it may be quoted in an error message: control bytes (NUL included, which
// would cut the message short) written as \xNN, and at most 64 bytes of it.
std::string quoted_for_error(const std::string& s) {
  constexpr std::size_t kMax = 64;
  std::string out;
  for (std::size_t i = 0; i < s.size() && i < kMax; ++i) {
    const auto c = static_cast<unsigned char>(s[i]);
    if (c < 0x20 || c == 0x7f) {
      static const char* digits = "0123456789abcdef";
      out += "\\x";
      out += digits[c >> 4];
      out += digits[c & 15];
    } else {
      out += static_cast<char>(c);
    }
  }
  if (s.size() > kMax) out += "... (" + std::to_string(s.size()) + " bytes)";
  return "'" + out + "'";
}

std::string not_finite(const std::string& field) {
  return field + " is not a finite number";
}

// Copies the request's numbers into fields; returns the first field that is not finite.
std::string read_fields(const dlc::v1::PlanRequest& r, dlc::RequestFields* f) {
  const dlc::v1::Target& t = r.target();
  const std::pair<const char*, std::pair<bool, double>> target[] = {
      {"x", {t.has_x(), t.x()}},
      {"y", {t.has_y(), t.y()}},
      {"z", {t.has_z(), t.z()}},
      {"roll", {t.has_roll(), t.roll()}},
      {"pitch", {t.has_pitch(), t.pitch()}},
      {"yaw", {t.has_yaw(), t.yaw()}},
      {"apex", {t.has_apex(), t.apex()}}};
  std::optional<double>* slots[] = {&f->target.x,    &f->target.y,     &f->target.z,
                                    &f->target.roll, &f->target.pitch, &f->target.yaw,
                                    &f->target.apex};
  for (std::size_t i = 0; i < std::size(target); ++i) {
    const auto& [name, v] = target[i];
    if (!v.first) continue;
    if (!std::isfinite(v.second)) return not_finite(std::string("target.") + name);
    *slots[i] = v.second;
  }
  if (!r.has_terrain()) return "";
  const dlc::v1::Terrain& g = r.terrain();
  if (!std::isfinite(g.ground_start())) return not_finite("terrain.ground_start");
  f->ground_start = g.ground_start();
  if (g.has_ground_land()) {
    if (!std::isfinite(g.ground_land())) return not_finite("terrain.ground_land");
    f->ground_land = g.ground_land();
  }
  if (g.has_edge()) {
    if (!std::isfinite(g.edge())) return not_finite("terrain.edge");
    f->edge = g.edge();
  }
  if (g.has_heading()) {
    if (!std::isfinite(g.heading())) return not_finite("terrain.heading");
    f->heading = g.heading();
  }
  if (g.obstacles_size() > static_cast<int>(kMaxObstacles))
    return "terrain.obstacles has " + std::to_string(g.obstacles_size()) + " rectangles; at most " +
           std::to_string(kMaxObstacles) + " are planned around";
  for (int i = 0; i < g.obstacles_size(); ++i) {
    const dlc::v1::Rectangle& o = g.obstacles(i);
    const std::string at = "terrain.obstacles[" + std::to_string(i) + "]";
    for (const double v : {o.u_min(), o.u_max(), o.z_min(), o.z_max()})
      if (!std::isfinite(v)) return not_finite(at);
    f->obstacles.push_back({o.u_min(), o.u_max(), o.z_min(), o.z_max()});
  }
  return "";
}

std::string number(double v, int decimals) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

const char* joint_label(int j) {
  static const char* kLabels[12] = {"FR abad", "FR hip", "FR knee", "FL abad", "FL hip", "FL knee",
                                    "HR abad", "HR hip", "HR knee", "HL abad", "HL hip", "HL knee"};
  return kLabels[j];
}

// The planner plans from its standing start only (dlc::stand_setup: at rest in the stand pose,
// CoM at x = y = 0 above the start ground, level, yaw 0). A start state is accepted when it is
// that standing start within the tolerances; otherwise the reason names the first field that
// differs.
std::string check_standing_start(const dlc::v1::StartState& start, const dlc::JumpSetup& setup,
                                 const dlc::RobotModel& model) {
  const double ground = setup.terrain.ground_start;
  const double stand_z = setup.start.z;
  const std::pair<const char*, double> values[] = {{"x", start.x()},         {"y", start.y()},
                                                   {"z", start.z()},         {"roll", start.roll()},
                                                   {"pitch", start.pitch()}, {"yaw", start.yaw()}};
  for (const auto& [name, v] : values)
    if (!std::isfinite(v)) return not_finite(std::string("start.") + name);
  for (int i = 0; i < start.q_size(); ++i)
    if (!std::isfinite(start.q(i))) return not_finite("start.q[" + std::to_string(i) + "]");
  const std::string only =
      ": the planner plans from a standing start only (at rest in the stand pose, CoM at x = y = "
      "0, level, yaw 0; leave start out for it)";
  for (const auto& [name, v] : {std::pair<const char*, double>{"x", start.x()}, {"y", start.y()}})
    if (std::abs(v) > kStartPositionTolerance)
      return std::string("start.") + name + " = " + number(v, 3) + " m is not 0 (tolerance " +
             number(kStartPositionTolerance, 3) +
             " m; target and terrain are relative to the start CoM above the origin)" + only;
  if (std::abs(start.z() - stand_z) > kStartPositionTolerance)
    return "start.z = " + number(start.z(), 3) + " m is not the standing CoM height " +
           number(stand_z, 3) + " m (terrain.ground_start " + number(ground, 3) + " + " +
           number(stand_z - ground, 3) + ", tolerance " + number(kStartPositionTolerance, 3) +
           " m)" + only;
  for (const auto& [name, v] : {std::pair<const char*, double>{"roll", start.roll()},
                                {"pitch", start.pitch()},
                                {"yaw", start.yaw()}})
    if (std::abs(v) > kStartAngleTolerance)
      return std::string("start.") + name + " = " + number(v, 3) + " rad is not 0 (tolerance " +
             number(kStartAngleTolerance, 3) + " rad)" + only;
  if (start.q_size() == 0) return "";
  if (start.q_size() != 3 * dlc::kLegs)
    return "start.q has " + std::to_string(start.q_size()) +
           " values, expected 12 (FR, FL, HR, HL x abad, hip, knee) or none (the stand pose)";
  for (int j = 0; j < start.q_size(); ++j) {
    const double stand = model.stand_joints[j % 3];
    if (std::abs(start.q(j) - stand) > kStartAngleTolerance)
      return "start.q[" + std::to_string(j) + "] (" + joint_label(j) +
             ") = " + number(start.q(j), 3) + " rad is not the stand pose's " + number(stand, 3) +
             " rad (tolerance " + number(kStartAngleTolerance, 3) + " rad)" + only;
  }
  return "";
}

}  // namespace

MappedRequest map_request(const dlc::v1::PlanRequest& r, const dlc::PlannerContext& ctx) {
  MappedRequest m;
  m.motion = r.motion();
  if (m.motion.empty()) {
    m.error = "motion is empty";
    return m;
  }
  if (!ctx.catalogue.contains(m.motion)) {
    std::string known;
    for (const std::string& name : ctx.catalogue.names())
      known += (known.empty() ? "" : ", ") + name;
    m.error = "unknown motion " + quoted_for_error(m.motion) + " (known: " + known + ")";
    return m;
  }
  dlc::RequestFields fields;
  if (m.error = read_fields(r, &fields); !m.error.empty()) return m;
  fields.beyond_range = r.beyond_range();
  const dlc::MotionSpec& spec = ctx.catalogue.get(m.motion);
  m.request = dlc::resolve_request(spec, fields);
  dlc::JumpSetup& probe = m.setup;
  if (const std::string err = dlc::make_jump_setup(ctx.model, spec, m.request, &probe);
      !err.empty()) {
    m.error = "invalid request for " + m.motion + ": " + err;
    return m;
  }
  if (r.has_start()) {
    if (const std::string err = check_standing_start(r.start(), probe, ctx.model); !err.empty()) {
      m.error = "invalid request for " + m.motion + ": " + err;
      return m;
    }
  }
  m.seed = r.has_seed() ? r.seed() : 1;
  m.use_library = r.use_library();
  return m;
}

}  // namespace dlc::server
