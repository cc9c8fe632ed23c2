#pragma once
// Shared by the RobotIO tests: one stand-up routine for any backend (the loopback double and the
// simulator over UDP run the same code) and the robot description's stand pose.
#include <algorithm>
#include <string>

#include "dlc/robot_model.hpp"
#include "dlc_robot/robot_io.hpp"

namespace dlc_test {

// The stand pose of the robot description (library_data/robots/mini_cheetah.yaml), every leg.
inline dlc::robot::Joints stand_pose(const dlc::RobotModel& model) {
  dlc::robot::Joints q{};
  for (int i = 0; i < dlc::robot::kJoints; ++i) q[i] = model.stand_joints[i % 3];
  return q;
}

struct StandUpResult {
  std::string error;  // empty: every period read and written
  int periods = 0;    // read() + write() cycles
  dlc::robot::SensorData first, last;
};

// A control loop at the robot's pace (read() blocks for each sample): joint-space PD from the
// measured pose to `stand` along a smoothstep over `duration` s of robot time, then holding it
// for `hold` s.
inline StandUpResult stand_up(dlc::robot::RobotIO& io, const dlc::robot::Joints& stand,
                              double duration, double hold, double kp, double kd) {
  using namespace dlc::robot;
  StandUpResult r;
  SensorData s;
  if (io.read(&s, 5.0) != ReadStatus::ok) {
    r.error = "no first sample from " + io.describe();
    return r;
  }
  r.first = s;
  const Joints q0 = s.q;
  const double t0 = s.time;
  for (;;) {
    const double a = std::clamp((s.time - t0) / duration, 0.0, 1.0);
    const double blend = a * a * (3 - 2 * a);
    MotorCommand c;
    for (int i = 0; i < kJoints; ++i) {
      c.q_des[i] = q0[i] + blend * (stand[i] - q0[i]);
      c.kp[i] = kp;
      c.kd[i] = kd;
    }
    if (!io.write(c)) {
      r.error = "write failed at t = " + std::to_string(s.time);
      return r;
    }
    ++r.periods;
    const ReadStatus rs = io.read(&s, 2.0);
    if (rs != ReadStatus::ok) {
      r.error = std::string("read ") + to_string(rs) + " at t = " + std::to_string(s.time);
      return r;
    }
    r.last = s;
    if (s.time - t0 >= duration + hold - 1e-9) return r;
  }
}

}  // namespace dlc_test
