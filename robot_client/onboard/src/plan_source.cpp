#include "dlc_onboard/plan_source.hpp"

#include <algorithm>

#include "dlc_client/plan_conversion.hpp"
#include "dlc_protocol/framing.hpp"

namespace dlc::onboard {
namespace {

dlc::v1::PlanRequest request_of(const PlanAsk& ask) {
  dlc::v1::PlanRequest r;
  // The wire's id is random, not the session's count: a server remembers ids (its response
  // cache) across robot programs, and a reused one is somebody else's request.
  r.set_request_id(dlc::protocol::random_request_id());
  r.set_motion(ask.motion);
  client::target_to_proto(ask.target, r.mutable_target());
  if (ask.heading) r.mutable_terrain()->set_heading(*ask.heading);
  r.set_seed(ask.seed);
  r.set_deadline_ms(ask.deadline_ms);
  r.set_use_library(true);
  r.set_trajectory_encoding(dlc::v1::TRAJECTORY_ENCODING_COMPACT_V1);
  return r;
}

PlanAnswer answer_of(const PlanAsk& ask, const client::PlanExchange& ex) {
  PlanAnswer a;
  a.id = ask.id;
  a.latency_ms = ex.latency_ms;
  if (!ex.complete) {
    a.status = "none";
    a.error = "no answer from the server: " + ex.error;
    return a;
  }
  const auto& r = ex.response;
  a.status = client::status_name(r.status());
  if (r.status() == dlc::v1::STATUS_BAD_REQUEST) {
    a.out_of_range = true;
    a.error = "the server refused the request: " + r.error();
    return a;
  }
  if (r.status() != dlc::v1::STATUS_OK) {
    a.error = "no feasible plan (" + a.status + (r.error().empty() ? "" : ": " + r.error()) + ")";
    return a;
  }
  auto plan = std::make_shared<robot::JointTrajectory>();
  if (std::string e = client::verify_response(r, plan.get()); !e.empty()) {
    a.error = "the plan failed verification: " + e;
    return a;
  }
  if (!plan->feasible) {
    a.error = "the plan is not feasible";
    return a;
  }
  a.plan = std::move(plan);
  return a;
}

}  // namespace

// The worker starts here, before the control thread may raise its own priority: it keeps normal
// scheduling (a thread inherits its creator's).
ServerPlanSource::ServerPlanSource(const client::ClientOptions& options)
    : options_(options), client_(options), worker_([this] { run(); }) {}

ServerPlanSource::~ServerPlanSource() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  wake_.notify_all();
  if (worker_.joinable()) worker_.join();
}

bool ServerPlanSource::fetch_robot(robot::RobotDescription* out, std::string* error) {
  // A client of its own: the status may take longer than a plan is allowed to.
  client::ClientOptions o = options_;
  o.timeout = std::max(o.timeout, std::chrono::milliseconds(kStatusTimeoutMs));
  client::PlanClient status_client(o);
  const client::StatusExchange st = status_client.status();
  if (!st.complete) {
    *error = "the server did not answer the status request: " + st.error;
    return false;
  }
  if (!st.response.has_robot()) {
    *error = "the server's status carries no robot description (a server older than this program)";
    return false;
  }
  robot::RobotDescription d;
  if (std::string e = client::read_robot(st.response.robot(), &d); !e.empty()) {
    *error = "the server's robot description: " + e;
    return false;
  }
  if (!d.complete()) {
    *error = "the server's robot description lacks legs, mass or stand pose";
    return false;
  }
  *out = d;
  return true;
}

void ServerPlanSource::submit(const PlanAsk& ask) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    job_ = ask;
    answer_.reset();
  }
  wake_.notify_all();
}

std::optional<PlanAnswer> ServerPlanSource::poll() {
  std::lock_guard<std::mutex> lock(mutex_);
  std::optional<PlanAnswer> a = std::move(answer_);
  answer_.reset();
  return a;
}

void ServerPlanSource::run() {
  for (;;) {
    PlanAsk ask;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stop_ || job_.has_value(); });
      if (stop_) return;
      ask = *job_;
      job_.reset();
    }
    const client::PlanExchange ex = client_.plan(request_of(ask));
    PlanAnswer a = answer_of(ask, ex);
    std::lock_guard<std::mutex> lock(mutex_);
    if (!job_) answer_ = std::move(a);  // a newer request supersedes this answer
  }
}

}  // namespace dlc::onboard
