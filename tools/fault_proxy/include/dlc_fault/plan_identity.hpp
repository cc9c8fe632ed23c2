#pragma once
// What makes two plan responses "the same plan": every byte of the response except the request
// id and the server's timings (solve, queue and server time), which differ from one solve of the
// same request to the next. Two responses with equal identities carry byte-equal trajectories.
#include <string>

#include "dlc.pb.h"

namespace dlc::fault {

// The response's protobuf bytes with request_id and the summary's solve_ms, queue_ms and
// server_ms cleared (deterministic serialization).
std::string plan_identity(const dlc::v1::PlanResponse& response);

}  // namespace dlc::fault
