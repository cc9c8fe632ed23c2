// The request -> planner mapping: the request's fields into dlc::RequestFields, the defaults of
// dlc::resolve_request (as dlc_plan), then the planner's own checks (make_jump_setup) so that a bad
// request is answered from the I/O thread without taking a queue slot.
#include "dlc_server/request_mapping.hpp"

#include <cmath>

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
  std::optional<double>* slots[] = {&f->x, &f->y, &f->z, &f->roll, &f->pitch, &f->yaw, &f->apex};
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
  for (int i = 0; i < g.obstacles_size(); ++i) {
    const dlc::v1::Rectangle& o = g.obstacles(i);
    const std::string at = "terrain.obstacles[" + std::to_string(i) + "]";
    for (const double v : {o.u_min(), o.u_max(), o.z_min(), o.z_max()})
      if (!std::isfinite(v)) return not_finite(at);
    f->obstacles.push_back({{o.u_min(), o.u_max()}, {o.z_min(), o.z_max()}});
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
  if (r.has_start()) {
    m.error = "start is not supported yet (the robot starts standing at the origin)";
    return m;
  }
  dlc::RequestFields fields;
  if (m.error = read_fields(r, &fields); !m.error.empty()) return m;
  const dlc::MotionSpec& spec = ctx.catalogue.get(m.motion);
  m.request = dlc::resolve_request(spec, fields);
  dlc::JumpSetup probe;
  if (const std::string err = dlc::make_jump_setup(ctx.model, spec, m.request, &probe);
      !err.empty()) {
    m.error = "invalid request for " + m.motion + ": " + err;
    return m;
  }
  m.seed = r.has_seed() ? r.seed() : 1;
  m.use_library = r.use_library();
  return m;
}

}  // namespace dlc::server
