#pragma once
// The solve function the server runs on its solver threads: request -> response, via the planner.
#include <chrono>
#include <cstddef>
#include <functional>
#include <string>

#include "dlc.pb.h"
#include "dlc/planner.hpp"

namespace dlc::server {

// Called on a solver thread with the request and the absolute deadline of its planning.
using SolveFn = std::function<dlc::v1::PlanResponse(const dlc::v1::PlanRequest&,
                                                    std::chrono::steady_clock::time_point)>;

// Checked on the I/O thread before a request is queued: empty when the request can be planned,
// otherwise the STATUS_BAD_REQUEST reason (answered at once, without taking a queue slot).
using CheckFn = std::function<std::string(const dlc::v1::PlanRequest&)>;

// ctx (and library) must outlive the functions.
CheckFn make_planner_checker(const dlc::PlannerContext& ctx);
// planner_threads: fitness threads per solve (>= 1). library: the pre-motion library for requests
// that set use_library (nullptr: every plan is cold). The summary names the entry used.
SolveFn make_planner_solver(const dlc::PlannerContext& ctx, std::size_t planner_threads,
                            const dlc::PremotionLibrary* library = nullptr);

}  // namespace dlc::server
