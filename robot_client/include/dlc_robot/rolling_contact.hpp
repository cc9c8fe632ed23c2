#pragma once
// A stance foot is a sphere that rolls: as the shank turns, its centre moves by r × (the turn)
// while its lowest point, where the ground pushes, stays put. A plan holds the feet's centres
// fixed (its forces act at the lowest points, which do stay put), so a robot that plays the plan's
// joint angles carries its trunk along with the rolling: 1–1.5 cm over a push, about 0.1 m/s of
// trunk velocity at lift-off on a vertical jump. with_rolling_feet moves each stance foot's
// planned centre by its rolling displacement and re-solves the leg's joints for it, so the trunk
// keeps the plan's path; the forces and feed-forward torques stay as planned.
#include "dlc_robot/trajectory.hpp"

namespace dlc::robot {

// The plan with rolling stance feet (needs has_stance_model() and a foot radius; otherwise the
// plan as it is). Per stance of each leg, from its first sample: the centre's displacement
// d = ∫ ω_shank × (r ẑ) dt (rolling without slipping, ω_shank the shank's world angular velocity
// from the plan's trunk rate and joint rates), the joints solved for the foot centre moved by d
// (Newton steps on the leg's kinematics), their rates from the change along the samples, and the
// sample's feet moved by d. After a lift-off the joints' correction fades out over 0.1 s of the
// swing, so the swing starts from where the leg is.
JointTrajectory with_rolling_feet(const JointTrajectory& plan);

}  // namespace dlc::robot
