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
    for (const auto& o : spec.default_obstacles)
      r.terrain.obstacles.push_back({o[0].min, o[0].max, o[1].min, o[1].max});
  // The default target is on the landing ground; an explicit z is a world height.
  Target& t = r.target;
  t = spec.default_target;
  t.z += r.terrain.ground_land;
  if (t.apex) *t.apex += r.terrain.ground_land;
  if (f.target.x) t.x = *f.target.x;
  if (f.target.y) t.y = *f.target.y;
  if (f.target.z) t.z = *f.target.z;
  if (f.target.roll) t.roll = *f.target.roll;
  if (f.target.pitch) t.pitch = *f.target.pitch;
  if (f.target.yaw) t.yaw = *f.target.yaw;
  if (f.target.apex) t.apex = *f.target.apex;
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
    if (!f.target.x) f.target.x = t.x;
    if (!f.target.y) f.target.y = t.y;
    if (!f.target.z) f.target.z = t.z;
    if (!f.target.roll) f.target.roll = t.roll;
    if (!f.target.pitch) f.target.pitch = t.pitch;
    if (!f.target.apex && t.apex) f.target.apex = t.apex;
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
