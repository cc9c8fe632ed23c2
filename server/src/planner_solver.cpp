#include "dlc_server/planner_solver.hpp"

#include "dlc/plan_file.hpp"
#include "dlc_server/plan_encoding.hpp"
#include "dlc_server/request_mapping.hpp"

namespace dlc::server {

CheckFn make_planner_checker(const dlc::PlannerContext& ctx) {
  return [&ctx](const dlc::v1::PlanRequest& request) {
    return map_request(request, ctx.catalogue).error;
  };
}

SolveFn make_planner_solver(const dlc::PlannerContext& ctx, std::size_t planner_threads) {
  if (planner_threads < 1) planner_threads = 1;
  return [&ctx, planner_threads](const dlc::v1::PlanRequest& request,
                                 std::chrono::steady_clock::time_point deadline) {
    dlc::v1::PlanResponse response;
    const MappedRequest m = map_request(request, ctx.catalogue);
    if (!m.error.empty()) {
      response.set_status(dlc::v1::STATUS_BAD_REQUEST);
      response.set_error(m.error);
      return response;
    }
    dlc::PlannerParameters params;
    params.seed = m.seed;
    params.de.deadline = deadline;
    dlc::optim::ThreadPool pool(planner_threads);
    const dlc::Plan plan = dlc::plan_jump(ctx, m.motion, m.target, params, &pool);
    const auto doc = dlc::plan_to_json(ctx.model, plan, 1.0 / ctx.model.control_rate_hz);
    plan_json_to_response(doc, &response);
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
