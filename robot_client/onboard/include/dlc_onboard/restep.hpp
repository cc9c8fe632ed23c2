#pragma once
// Stepping the feet back to the stand footprint between jumps. A plan starts the feet where the
// stand pose has them under the trunk; after a landing they stand where they touched down (a
// back-flip lands with the front and hind feet 2 cm each closer together), and a jump pushed from
// the wrong footprint misses: the flips session's rear jump after a back-flip landed 0.12–0.3 m
// off with 2.3 cm of footprint error, and 0.015 m from the stand footprint.
//
// One foot at a time, quasi-statically: the trunk first shifts away from the foot, so that the
// three others hold it with a margin (shift · cos 30° from the support triangle's edge on the
// Mini Cheetah's footprint), then the foot lifts, moves to its stand position and sets down; at
// the end the trunk moves back over the middle of the new footprint and into the stand pose.
// Joint targets come from the legs' inverse kinematics of the feet relative to the trunk, body
// frame, with the trunk level (it stands).
#include <array>
#include <vector>

#include "dlc_robot/leg_geometry.hpp"
#include "dlc_robot/robot_io.hpp"

namespace dlc::onboard {

using robot::Joints;

struct RestepParameters {
  // A foot farther than this (horizontal, relative to the trunk) from its stand position is
  // stepped. Smaller steps more often; each foot costs shift_time + swing_time.
  double tolerance = 0.01;   // m
  double shift = 0.035;      // m the trunk moves away from the stepping foot
  double shift_time = 0.35;  // s per shift (slower is more static)
  double swing_time = 0.35;  // s a foot is in the air
  double lift = 0.04;        // m the foot rises above the line from its start to its goal
};

// The largest horizontal distance of a foot, relative to the trunk, between joint angles q and
// the stand pose (m).
double footprint_error(const robot::LegGeometry& geometry, const Joints& q, const Joints& stand);

class Restep {
 public:
  Restep() = default;
  // Steps from the feet of joint angles q (standing, trunk level) to the footprint of stand,
  // starting at time t0. Every foot farther than tolerance is stepped, the farthest first.
  Restep(const robot::LegGeometry& geometry, const Joints& q, const Joints& stand,
         const RestepParameters& params, double t0);

  struct Target {
    Joints q{}, qd{};
    std::array<bool, robot::kLegs> stance{};  // the feet that carry the weight
    bool reachable = true;                    // false: a leg's IK failed (q is the last good)
  };
  // The targets at time t with the joints measured at q: the stepping foot is placed relative to
  // where the stance feet measure, not where they were commanded.
  Target at(double t, const Joints& measured) const;
  int steps() const { return static_cast<int>(order_.size()); }
  double duration() const { return duration_; }
  bool done(double t) const { return t >= t0_ + duration_; }

 private:
  struct Key {  // feet relative to the trunk's start position, and the trunk's shift
    std::array<robot::Vec3, robot::kLegs> feet{};
    robot::Vec3 shift{};
    int swing_leg = -1;  // the foot that moves into this key (-1: the trunk moves)
    double duration = 0;
  };
  // The key segment keys_[k - 1] → keys_[k] that time t falls in (the last one after the end),
  // and its start time.
  std::size_t segment_at(double t, double* begin) const;
  Joints joints_at(double t, const Joints* measured, bool* reachable) const;
  // How far the stance feet of segment a → b at blend w (trunk shifted by shift) stand, relative
  // to the trunk, from where they are commanded (horizontal, body frame, mean of the stance feet).
  robot::Vec3 stance_offset(const Key& a, const Key& b, double w, const robot::Vec3& shift,
                            const Joints& measured) const;

  robot::LegGeometry geometry_;
  RestepParameters p_;
  Joints start_q_{};
  std::vector<Key> keys_;  // keys_[0] is the start
  std::vector<int> order_;
  double t0_ = 0, duration_ = 0;
};

}  // namespace dlc::onboard
