#include "dlc/request_defaults.hpp"

namespace dlc {

JumpRequest resolve_request(const MotionSpec& motion, const RequestFields& f) {
  JumpRequest r;
  r.heading = f.heading;
  r.enforce_ranges = f.enforce_ranges;
  r.terrain.ground_start = f.ground_start;
  std::optional<double> ground_land = f.ground_land, edge = f.edge;
  // A platform motion brings its own terrain unless the request gives one.
  if (!ground_land && !edge && motion.default_ground_land) {
    ground_land = f.ground_start + *motion.default_ground_land;
    edge = motion.default_edge;
  }
  r.terrain.ground_land = ground_land.value_or(f.ground_start);
  r.terrain.edge = edge;
  r.terrain.obstacles = f.obstacles;
  // The default target is on the landing ground.
  Target& t = r.target;
  t = motion.default_target;
  t.z += r.terrain.ground_land;
  if (t.apex) *t.apex += r.terrain.ground_land;
  if (f.x) t.x = *f.x;
  if (f.y) t.y = *f.y;
  if (f.z) t.z = *f.z;
  if (f.roll) t.roll = *f.roll;
  if (f.pitch) t.pitch = *f.pitch;
  if (f.yaw) t.yaw = *f.yaw;
  if (f.apex) t.apex = *f.apex;
  return r;
}

}  // namespace dlc
