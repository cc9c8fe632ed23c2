#include "dlc/request_fields.hpp"

#include "dlc/optim/random.hpp"
#include "dlc/target_sampling.hpp"

namespace dlc {

JumpRequest resolve_request(const MotionSpec& spec, const RequestFields& in) {
  RequestFields f = in;
  // A platform motion brings its own terrain unless the request gives one.
  if (!f.ground_land && !f.edge && spec.default_ground_land) {
    f.ground_land = f.ground_start + *spec.default_ground_land;
    f.edge = spec.default_edge;
  }
  JumpRequest r;
  r.heading = f.heading;
  r.enforce_ranges = !f.beyond_range;
  r.terrain.ground_start = f.ground_start;
  r.terrain.ground_land = f.ground_land.value_or(f.ground_start);
  r.terrain.edge = f.edge;
  // A window motion brings its own obstacles unless the request gives some.
  r.terrain.obstacles = f.obstacles;
  if (r.terrain.obstacles.empty())
    for (const auto& o : spec.default_obstacles) r.terrain.obstacles.push_back({o[0], o[1]});
  // The default target is on the landing ground; an explicit z is a world height.
  Target& t = r.target;
  t = spec.default_target;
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

std::string build_request(const RobotModel& model, const MotionSpec& spec, const RequestFields& in,
                          JumpRequest* out) {
  RequestFields f = in;
  if (f.random_target) {
    optim::Rng rng(*f.random_target);
    const JumpRequest drawn = draw_request(spec, rng);
    if (!f.ground_land && !f.edge) {
      f.ground_land = drawn.terrain.ground_land;
      f.edge = drawn.terrain.edge;
    }
    const Target& t = drawn.target;
    if (!f.x) f.x = t.x;
    if (!f.y) f.y = t.y;
    if (!f.z) f.z = t.z;
    if (!f.roll) f.roll = t.roll;
    if (!f.pitch) f.pitch = t.pitch;
    if (!f.apex && t.apex) f.apex = t.apex;
  }
  if (f.ground_land && *f.ground_land != f.ground_start && !f.edge)
    return "a landing ground height needs an edge (where the landing ground begins)";
  const JumpRequest r = resolve_request(spec, f);
  JumpSetup probe;
  if (std::string e = make_jump_setup(model, spec, r, &probe); !e.empty()) return e;
  *out = r;
  return {};
}

}  // namespace dlc
