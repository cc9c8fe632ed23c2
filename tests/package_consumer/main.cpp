// Plans one jump through the installed planner library, writes its plan file, and loads that file
// through the installed robot library: prints what it got and exits 0 only when the plan is
// feasible and the robot side reads it back with the same number of samples.
//   plan_and_load OUT_PLAN_FILE
#include <cstdio>
#include <string>

#include "dlc/plan_file.hpp"
#include "dlc/planner.hpp"
#include "dlc_robot/trajectory.hpp"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: plan_and_load OUT_PLAN_FILE\n");
    return 2;
  }
  try {
    const dlc::PlannerContext ctx = dlc::PlannerContext::load(INSTALLED_DATA_DIR);
    dlc::PlannerParameters params;
    params.seed = 1;
    const dlc::MotionSpec& spec = ctx.catalogue.get("front_jump");
    const dlc::Plan plan = dlc::plan_jump(ctx, "front_jump", spec.default_target, params, nullptr);
    const double dt = 1.0 / ctx.model.control_rate_hz;
    dlc::write_json_file(argv[1], dlc::plan_to_json(ctx.model, plan, dt));
    dlc::robot::JointTrajectory trajectory;
    if (const std::string e = dlc::robot::load_plan_file(argv[1], &trajectory); !e.empty()) {
      std::fprintf(stderr, "plan_and_load: the robot library refused the plan: %s\n", e.c_str());
      return 1;
    }
    const std::size_t planned = dlc::plan_samples(ctx.model, plan, dt).size();
    std::printf("front_jump: feasible %s, %zu samples planned, %zu loaded, dt %.4f s\n",
                plan.feasible ? "yes" : "no", planned, trajectory.samples.size(), trajectory.dt);
    return plan.feasible && trajectory.feasible && trajectory.samples.size() == planned ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "plan_and_load: %s\n", e.what());
    return 1;
  }
}
