#pragma once
// The planner's result -> the PlanResponse fields that carry it, without going through the plan
// file's JSON: the samples and phases come from dlc::plan_samples / dlc::plan_phases, the same
// numbers dlc_plan writes to its plan file, rounded to float32 where the schema says so.
#include "dlc.pb.h"
#include "dlc/planner.hpp"

namespace dlc::server {

// Fills motion, target, summary (all but stop_reason, queue_ms and server_ms), terrain, phases,
// robot and trajectory (samples every dt from 0 to touchdown) of out. With
// TRAJECTORY_ENCODING_COMPACT_V1 the samples go as Trajectory.compact (dlc::compact::encode, from
// the doubles), unless a value cannot be encoded (not finite, out of range): then as samples.
void encode_plan(const dlc::RobotModel& model, const dlc::Plan& plan, double dt,
                 dlc::v1::PlanResponse* out,
                 dlc::v1::TrajectoryEncoding encoding = dlc::v1::TRAJECTORY_ENCODING_SAMPLES);

// The robot block of a response (limits, leg geometry, links, stand pose): every plan's, and the
// status answer's.
void encode_robot(const dlc::RobotModel& model, dlc::v1::RobotLimits* out);

}  // namespace dlc::server
