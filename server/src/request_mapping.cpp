// The request -> planner mapping. The planner plans on flat ground at z = 0 from the stand pose at
// the origin; terrain, heading, obstacles and start states are refused until it supports them.
#include "dlc_server/request_mapping.hpp"

#include <cmath>

namespace dlc::server {
namespace {

std::string terrain_error(const dlc::v1::PlanRequest& r) {
  if (!r.has_terrain()) return "";
  const dlc::v1::Terrain& t = r.terrain();
  auto unsupported = [](const std::string& what) {
    return "terrain." + what + " is not supported yet (this server plans on flat ground at z = 0)";
  };
  if (t.ground_start() != 0.0) return unsupported("ground_start");
  if (t.ground_land() != 0.0) return unsupported("ground_land");
  if (t.has_edge()) return unsupported("edge");
  if (t.heading() != 0.0) return unsupported("heading");
  if (t.obstacles_size() > 0) return unsupported("obstacles");
  return "";
}

}  // namespace

MappedRequest map_request(const dlc::v1::PlanRequest& r, const dlc::MotionCatalogue& catalogue) {
  MappedRequest m;
  m.motion = r.motion();
  if (m.motion.empty()) {
    m.error = "motion is empty";
    return m;
  }
  if (!catalogue.contains(m.motion)) {
    try {
      catalogue.get(m.motion);  // its message lists the known motions
      m.error = "unknown motion '" + m.motion + "'";
    } catch (const std::exception& e) {
      m.error = e.what();
    }
    return m;
  }
  if (m.error = terrain_error(r); !m.error.empty()) return m;
  if (r.has_start()) {
    m.error = "start is not supported yet (the robot starts standing at the origin)";
    return m;
  }
  const dlc::MotionSpec& spec = catalogue.get(m.motion);
  m.target = spec.default_target;
  const dlc::v1::Target& t = r.target();
  if (t.has_x()) m.target.x = t.x();
  if (t.has_y()) m.target.y = t.y();
  if (t.has_z()) m.target.z = t.z();
  if (t.has_roll()) m.target.roll = t.roll();
  if (t.has_pitch()) m.target.pitch = t.pitch();
  if (t.has_yaw()) m.target.yaw = t.yaw();
  if (t.has_apex()) m.target.apex = t.apex();
  if (const std::string err = spec.validate(m.target); !err.empty()) {
    m.error = "invalid target for " + m.motion + ": " + err;
    return m;
  }
  m.seed = r.has_seed() ? r.seed() : 1;
  return m;
}

}  // namespace dlc::server
