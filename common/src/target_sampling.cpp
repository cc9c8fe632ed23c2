#include "dlc/target_sampling.hpp"

#include <stdexcept>

namespace dlc {

// Uniform over the documented range, in the motion's base plane (mirrored half of the time when
// the motion allows it), on the motion's own terrain (its landing height drawn from its range);
// a range with min == max pins the field (Rng::uniform returns lo).
JumpRequest draw_request(const MotionSpec& spec, optim::Rng& rng) {
  const double u = rng.uniform(spec.range_u.min, spec.range_u.max);
  const double z = rng.uniform(spec.range_z.min, spec.range_z.max);
  const double theta = rng.uniform(spec.range_theta.min, spec.range_theta.max);
  std::optional<double> apex;
  if (spec.range_apex) apex = rng.uniform(spec.range_apex->min, spec.range_apex->max);
  const bool mirrored = spec.mirror && rng.uniform(0.0, 1.0) < 0.5;
  JumpRequest request = default_request(spec);
  if (spec.range_ground_land)
    request.terrain.ground_land =
        rng.uniform(spec.range_ground_land->min, spec.range_ground_land->max);
  const double ground = request.terrain.ground_land;
  const JumpPlane plane = base_plane(spec.plane, mirrored);
  request.target = world_target(spec, plane, mirrored, u, z + ground, theta,
                                apex ? std::optional<double>(*apex + ground) : std::nullopt);
  PlaneResolution resolved;
  if (const std::string err =
          resolve_jump_plane(spec, request.target, std::nullopt, ground, &resolved);
      !err.empty())
    throw std::logic_error("drawn target invalid for " + spec.name + ": " + err);
  return request;
}

}  // namespace dlc
