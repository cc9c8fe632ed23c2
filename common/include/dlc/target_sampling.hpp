#pragma once
// Random requests over a motion's documented range: what the benchmark, the simulator campaign
// and the library use, so a new motion in the catalogue is covered by all of them.
#include "dlc/jump_profile.hpp"
#include "dlc/optim/random.hpp"

namespace dlc {

// Uniform over the motion's range in its base plane (mirrored half of the time when the motion
// allows it), on its own terrain with the landing height drawn from its range. Throws
// std::logic_error if the catalogue's range does not fit its own motion.
JumpRequest draw_request(const MotionSpec& spec, optim::Rng& rng);

}  // namespace dlc
