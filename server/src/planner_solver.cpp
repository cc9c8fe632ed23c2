#include "dlc_server/planner_solver.hpp"

#include <memory>

#include "dlc/premotion_library.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "dlc_server/request_mapping.hpp"

namespace dlc::server {
namespace {

dlc::v1::PlanResponse bad_request(const std::string& error) {
  dlc::v1::PlanResponse response;
  response.set_status(dlc::v1::STATUS_BAD_REQUEST);
  response.set_error(error);
  return response;
}

}  // namespace

PrepareFn make_request_preparer(const dlc::PlannerContext& ctx) {
  return [&ctx](const dlc::v1::PlanRequest& request) {
    return std::make_shared<const PreparedRequest>(map_request(request, ctx));
  };
}

SolveFn make_planner_solver(const dlc::PlannerContext& ctx, std::size_t planner_threads,
                            const dlc::PremotionLibrary* library) {
  if (planner_threads < 1) planner_threads = 1;
  return [&ctx, planner_threads, library](const dlc::v1::PlanRequest& request,
                                          const PreparedRequest* prepared,
                                          std::chrono::steady_clock::time_point deadline) {
    MappedRequest own;
    if (!prepared) own = map_request(request, ctx);
    const MappedRequest& m = prepared ? *prepared : own;
    if (!m.error.empty()) return bad_request(m.error);
    dlc::PlannerParameters params;
    params.seed = m.seed;
    params.de.deadline = deadline;
    if (m.use_library) params.warm_start.library = library;
    // One fitness pool per solver thread, kept from solve to solve: a solve does not pay for
    // starting and joining its planner threads.
    thread_local std::unique_ptr<dlc::optim::ThreadPool> pool;
    if (!pool || pool->size() != planner_threads)
      pool = std::make_unique<dlc::optim::ThreadPool>(planner_threads);
    dlc::Plan plan;
    try {
      plan = dlc::plan_prepared(ctx, m.motion, m.request, m.setup, params, pool.get());
    } catch (const dlc::BadRequest& e) {
      return bad_request(e.what());
    }
    dlc::v1::PlanResponse response;
    encode_plan(ctx.model, plan, 1.0 / ctx.model.control_rate_hz, &response,
                request.trajectory_encoding());
    response.mutable_summary()->set_stop_reason(plan.stats.stop_reason);
    if (plan.feasible) {
      response.set_status(dlc::v1::STATUS_OK);
    } else if (plan.stats.stop_reason == "deadline") {
      response.set_status(dlc::v1::STATUS_DEADLINE_EXCEEDED);
      response.set_error("deadline reached before a feasible plan; best effort attached (" +
                         response.summary().violated_group() + " violated)");
    } else {
      response.set_status(dlc::v1::STATUS_INFEASIBLE_BEST_EFFORT);
      response.set_error("no feasible plan found; best effort attached (" +
                         response.summary().violated_group() + " violated)");
    }
    return response;
  };
}

}  // namespace dlc::server
