#pragma once
// Where the session's plans come from: the planning server over the dlc.v2 protocol
// (ServerPlanSource), on a thread of its own so that the control loop never waits on the
// network, or a test's own source. One request at a time; an answer names the request it
// belongs to, and the session drops any that is not the one it waits for.
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include "dlc_client/plan_client.hpp"
#include "dlc_onboard/jump_script.hpp"
#include "dlc_robot/robot_description.hpp"
#include "dlc_robot/trajectory.hpp"

namespace dlc::onboard {

// One plan to ask for: the target is relative to the robot's pose when it is asked (x forward,
// y left, yaw from its heading).
struct PlanAsk {
  std::uint64_t id = 0;
  std::string motion;
  JumpTarget target;
  std::optional<double> heading;
  std::uint64_t seed = 1;
  std::uint32_t deadline_ms = 0;  // 0: the server's default
};

struct PlanAnswer {
  std::uint64_t id = 0;
  std::shared_ptr<const robot::JointTrajectory> plan;  // null: nothing to jump on
  std::string status;         // the server's status name, or "none" without an answer
  std::string error;          // why there is no plan
  bool out_of_range = false;  // the server refused the target (outside the motion's range)
  double latency_ms = 0;      // request sent → answer complete
};

class PlanSource {
 public:
  virtual ~PlanSource() = default;
  virtual void submit(const PlanAsk& ask) = 0;
  // The answer to the newest submit, once (nothing while it is pending).
  virtual std::optional<PlanAnswer> poll() = 0;
};

// Plans from a dlc_server. A plan is handed on only when it is feasible and passes
// dlc::client::verify_response (limits, time grid, finite numbers): the robot never jumps on an
// infeasible, partial or corrupt answer.
class ServerPlanSource : public PlanSource {
 public:
  explicit ServerPlanSource(const client::ClientOptions& options);  // throws on a bad address
  ~ServerPlanSource() override;
  // The robot the server plans for (its status answer, waited for at least 3 s). False with *error
  // when the server does not answer or sends no complete description.
  bool fetch_robot(robot::RobotDescription* out, std::string* error);
  void submit(const PlanAsk& ask) override;
  std::optional<PlanAnswer> poll() override;

 private:
  static constexpr long kStatusTimeoutMs = 3000;
  void run();
  client::ClientOptions options_;
  client::PlanClient client_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::optional<PlanAsk> job_;
  std::optional<PlanAnswer> answer_;
  bool stop_ = false;
  std::thread worker_;
};

}  // namespace dlc::onboard
