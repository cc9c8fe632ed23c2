#pragma once
// session.json: the session as the robot saw it (docs/onboard.md lists every key).
#include <nlohmann/json.hpp>
#include <string>

#include "dlc_onboard/session.hpp"

namespace dlc::onboard {

struct SessionOutcome {
  int exit_code = 0;
  std::string end_reason;           // "commands done", a fault, "stopped by SIGINT", ...
  double robot_time = 0;            // s of robot time the session ran
  nlohmann::ordered_json loop;      // LoopTiming::to_json
  nlohmann::ordered_json robot_io;  // the backend's counters
};

nlohmann::ordered_json jump_json(const JumpRecord& r);
nlohmann::ordered_json session_json(const Session& session, const SessionOutcome& outcome);

}  // namespace dlc::onboard
