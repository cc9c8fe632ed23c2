// Fuzz target: the robot client's decode path of a reassembled plan response. The bytes are parsed
// as a dlc.v1.PlanResponse and verified (dlc::client::verify_response) as dlc_client does before
// it writes the plan file. Invariants: verification never throws; a response it accepts converts
// to a dlc.plan/1 document (response_to_plan_json) that serialises, that the robot's plan loader
// (dlc::robot::load_plan_file) reads back without error, and that gives the same trajectory as
// the verified one (times, limits and contacts exactly, q, qd and tau to float precision) and
// passes the loader's own validation.
#include <unistd.h>

#include <cmath>
#include <exception>
#include <filesystem>
#include <fstream>

#include "dlc.pb.h"
#include "dlc_client/plan_conversion.hpp"
#include "dlc_robot/trajectory.hpp"
#include "fuzz_input.hpp"

namespace {

// The plan file written and read back for each verified response; removed at exit.
struct PlanFile {
  PlanFile()
      : path((std::filesystem::temp_directory_path() /
              ("dlc_fuzz_response_" + std::to_string(::getpid()) + ".json"))
                 .string()) {}
  ~PlanFile() {
    std::error_code ec;
    std::filesystem::remove(path, ec);
  }
  std::string path;
};

const std::string& plan_path() {
  static const PlanFile file;
  return file.path;
}

bool same_float(double a, double b) {
  return static_cast<float>(a) == static_cast<float>(b);
}

void compare(const dlc::robot::JointTrajectory& verified,
             const dlc::robot::JointTrajectory& loaded) {
  DLC_FUZZ_CHECK(loaded.samples.size() == verified.samples.size(),
                 "the plan file has another number of samples");
  DLC_FUZZ_CHECK(loaded.dt == verified.dt &&
                     loaded.robot.velocity_limit == verified.robot.velocity_limit &&
                     loaded.robot.torque_limit == verified.robot.torque_limit &&
                     loaded.robot.joint_min == verified.robot.joint_min &&
                     loaded.robot.joint_max == verified.robot.joint_max,
                 "the plan file has other limits or another dt");
  DLC_FUZZ_CHECK(loaded.feasible == verified.feasible && loaded.motion == verified.motion,
                 "the plan file has another motion or feasibility");
  for (std::size_t i = 0; i < loaded.samples.size(); ++i) {
    const auto& a = verified.samples[i];
    const auto& b = loaded.samples[i];
    DLC_FUZZ_CHECK(a.t == b.t && a.contact == b.contact,
                   "sample " + std::to_string(i) + ": another time or contact in the plan file");
    for (int j = 0; j < dlc::robot::kJoints; ++j)
      DLC_FUZZ_CHECK(same_float(a.q[j], b.q[j]) && same_float(a.qd[j], b.qd[j]) &&
                         same_float(a.tau[j], b.tau[j]),
                     "sample " + std::to_string(i) + ", joint " + std::to_string(j) +
                         ": another q, qd or tau in the plan file");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  dlc::v1::PlanResponse response;
  if (!response.ParseFromArray(data, static_cast<int>(size))) return 0;  // "does not parse"
  dlc::robot::JointTrajectory verified;
  std::string error;
  try {
    error = dlc::client::verify_response(response, &verified);
  } catch (const std::exception& e) {
    DLC_FUZZ_CHECK(false, std::string("verify_response threw: ") + e.what());
  }
  if (!error.empty()) return 0;  // refused with the reason
  std::string text;
  try {
    text = dlc::client::response_to_plan_json(response).dump(1) + "\n";
  } catch (const std::exception& e) {
    DLC_FUZZ_CHECK(false,
                   std::string("a verified response does not convert to a plan file: ") + e.what());
  }
  {
    std::ofstream f(plan_path(), std::ios::binary | std::ios::trunc);
    f << text;
  }
  dlc::robot::JointTrajectory loaded;
  const std::string load_error = dlc::robot::load_plan_file(plan_path(), &loaded);
  DLC_FUZZ_CHECK(load_error.empty(),
                 "the plan file of a verified response does not load: " + load_error);
  const std::string invalid = loaded.validate();
  DLC_FUZZ_CHECK(invalid.empty(),
                 "the plan file of a verified response does not validate: " + invalid);
  compare(verified, loaded);
  return 0;
}
