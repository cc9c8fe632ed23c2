#pragma once
// The solve function the server runs on its solver threads: request -> response, via the planner.
#include <chrono>
#include <cstddef>
#include <functional>
#include <memory>
#include <string>

#include "dlc.pb.h"
#include "dlc/planner.hpp"
#include "dlc_server/request_mapping.hpp"

namespace dlc::server {

// A request parsed, mapped and validated once, on the I/O thread (request_mapping.hpp): the job
// carries it to the solver thread, which plans it as it is.
using PreparedRequest = MappedRequest;

// Called on the I/O thread before a request is queued: the prepared request; a non-empty error is
// the STATUS_BAD_REQUEST reason (answered at once, without taking a queue slot).
using PrepareFn =
    std::function<std::shared_ptr<const PreparedRequest>(const dlc::v1::PlanRequest&)>;

// Called on a solver thread with the request, what the preparer made of it (nullptr for a server
// without one) and the absolute deadline of its planning.
using SolveFn = std::function<dlc::v1::PlanResponse(
    const dlc::v1::PlanRequest&, const PreparedRequest*, std::chrono::steady_clock::time_point)>;

// ctx (and library) must outlive the functions.
PrepareFn make_request_preparer(const dlc::PlannerContext& ctx);
// planner_threads: fitness threads per solve (>= 1). library: the pre-motion library for requests
// that set use_library (nullptr: every plan is cold). The summary names the entry used. Without a
// prepared request it prepares the request itself.
SolveFn make_planner_solver(const dlc::PlannerContext& ctx, std::size_t planner_threads,
                            const dlc::PremotionLibrary* library = nullptr);

}  // namespace dlc::server
