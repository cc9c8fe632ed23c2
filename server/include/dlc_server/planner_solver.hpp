#pragma once
// The solve function the server runs on its solver threads: request -> response, via the planner.
#include <chrono>
#include <cstddef>
#include <functional>

#include "dlc.pb.h"
#include "dlc/planner.hpp"

namespace dlc::server {

// Called on a solver thread with the request and the absolute deadline of its planning.
using SolveFn = std::function<dlc::v1::PlanResponse(const dlc::v1::PlanRequest&,
                                                    std::chrono::steady_clock::time_point)>;

// ctx must outlive the function. planner_threads: fitness threads per solve (>= 1).
SolveFn make_planner_solver(const dlc::PlannerContext& ctx, std::size_t planner_threads);

}  // namespace dlc::server
