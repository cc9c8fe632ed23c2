// dlc_sim: runs a plan file in the MuJoCo Mini Cheetah with the robot's own controller.
//   dlc_sim run PLAN.json [--out DIR] [--scene FILE] [--frames N]
// Exit codes: 0 landed, 4 did not land, 2 bad input, 1 simulator error.
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_sim/jump_run.hpp"

namespace {

// Far above the controller's gains (tracking 40 N·m/rad, feedback 100), low enough to keep a typo
// from being simulated as a plausible robot.
constexpr double kMaxGain = 10000;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate a dlc.plan/2 (or /1) jump in MuJoCo with the robot controller"};
  dlc::cli::setup(app, "dlc_sim", "4 did not land");
  app.require_subcommand(1);
  CLI::App* run = app.add_subcommand("run", "run one plan file and judge the landing");
  std::string plan_path, out_dir;
  dlc::sim::RunOptions options;
  run->add_option("plan", plan_path, "plan file (dlc.plan/2 or /1 JSON)")->required();
  run->add_option("--out", out_dir, "write result.json (and filmstrip.png) here");
  run->add_option("--scene", options.scene,
                  "MJCF scene (default: generated from the plan's terrain, or "
                  "library_data/sim/scene_floor.xml when the plan has none)");
  // Unset gains keep the controller's defaults; a given one must be a finite, non-negative number.
  struct Gain {
    const char* flag;
    double* value;
    const char* what;
    double max;
  };
  const Gain gains[] = {
      {"--kp-track", &options.kp_track, "tracking stiffness, N·m/rad (all joints; default 40)",
       kMaxGain},
      {"--kd-track", &options.kd_track, "tracking damping, N·m·s/rad (default 1)", kMaxGain},
      {"--kp-land", &options.kp_land, "landing stiffness, N·m/rad (default 25)", kMaxGain},
      {"--kd-land", &options.kd_land, "landing damping, N·m·s/rad (default 3)", kMaxGain},
      {"--landing-hold", &options.landing_hold,
       "s the legs hold the touchdown pose before folding to the stand (default 0)", 10.0},
      {"--attitude-kp", &options.attitude_kp,
       "attitude feedback stiffness while one pair of feet pushes, N·m/rad (default 100; 0 0: "
       "off)",
       kMaxGain},
      {"--attitude-kd", &options.attitude_kd,
       "attitude feedback damping while one pair pushes, N·m·s/rad (default 5)", kMaxGain},
      {"--com-kp", &options.com_kp,
       "CoM feedback stiffness on a side pair of feet, 1/s² (default 100; 0 0: off)", kMaxGain},
      {"--com-kd", &options.com_kd, "CoM feedback damping on a side pair, 1/s (default 15)",
       kMaxGain},
      {"--stance-com-kd", &options.stance_com_kd,
       "CoM velocity feedback on four feet and on a front or rear pair, 1/s (default 45; 0: off)",
       kMaxGain},
      {"--liftoff-lead", &options.liftoff_lead,
       "s a leg plays its swing before its planned lift-off (default: the plan's "
       "controller.liftoff_lead_s)",
       0.02},
  };
  for (const Gain& g : gains)
    run->add_option_function<double>(
           g.flag, [value = g.value](double v) { *value = v; }, g.what)
        ->transform(dlc::cli::real_in(0, g.max));
  bool rolling_feet = false;
  run->add_flag(
      "--rolling-feet", rolling_feet,
      "experimental: the stance legs' joints follow the feet's rolling so the trunk keeps "
      "the plan's path (ControllerParameters::rolling_feet)");
  int frames = 6;
  run->add_option("--frames", frames, "filmstrip snapshots (0: no picture)")
      ->transform(dlc::cli::unsigned_in(0, 64));
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  options.rolling_feet = rolling_feet;
  if (!std::filesystem::exists(plan_path))
    return dlc::cli::bad_input("dlc_sim", "no such plan file: " + plan_path);
  if (!options.scene.empty() && !std::filesystem::is_regular_file(options.scene))
    return dlc::cli::bad_input("dlc_sim", "--scene " + options.scene + ": no such file");
  if (!out_dir.empty())
    if (const std::string err = dlc::cli::prepare_output_dir("--out", out_dir); !err.empty())
      return dlc::cli::bad_input("dlc_sim", err);
  try {
    if (!out_dir.empty()) {
      options.scene_out = out_dir + "/scene.xml";  // written only when generated
      if (frames > 0) {
        options.filmstrip_frames = frames;
        options.filmstrip_path = out_dir + "/filmstrip.png";
      }
    }
    const dlc::sim::SimResult r = dlc::sim::run_plan_file(plan_path, options);
    std::printf("motion           %s\n", r.motion.c_str());
    std::printf("landed           %s (%s)\n", r.landed ? "yes" : "NO", r.verdict.c_str());
    std::printf("touchdown        %.3f s (planned %.3f s)\n", r.touchdown_time,
                r.planned_touchdown_time);
    std::printf("landing error    %.3f m horizontal, %+.3f m height\n", r.landing_error,
                r.landing_error_z);
    if (r.terrain_from_plan) {
      const dlc::sim::Terrain& t = r.terrain;
      std::printf("terrain          %s, heading %.3f rad, ground %.3f -> %.3f m, %zu obstacle(s)\n",
                  t.plane.c_str(), t.heading, t.ground_start, t.ground_land, t.obstacles.size());
      std::printf("scene            %s\n", r.scene.c_str());
      std::printf(
          "obstacle contact %s\n",
          r.obstacle_contact ? (r.obstacle_hit_part + " on " + r.obstacle_hit).c_str() : "none");
    }
    if (r.has_liftoff) {
      const auto& c = r.liftoff_com_error;
      const auto& v = r.liftoff_vel_error;
      const auto& h = r.liftoff_h_error;
      std::printf("lift-off error   CoM (%+.3f %+.3f %+.3f) m, CoM vel (%+.3f %+.3f %+.3f) m/s\n",
                  c[0], c[1], c[2], v[0], v[1], v[2]);
      std::printf("                 h (%+.3f %+.3f %+.3f) kg·m²/s, predicts a %.3f m miss\n", h[0],
                  h[1], h[2], r.liftoff_predicted_miss);
    }
    std::printf("tracking         rms %.3f rad, max %.3f rad\n", r.tracking_rms, r.tracking_max);
    double peak_hip = 0, peak_knee = 0, peak_abad = 0;
    for (int leg = 0; leg < 4; ++leg) {
      peak_abad = std::max(peak_abad, r.peak_tau[3 * leg]);
      peak_hip = std::max(peak_hip, r.peak_tau[3 * leg + 1]);
      peak_knee = std::max(peak_knee, r.peak_tau[3 * leg + 2]);
    }
    std::printf("peak torque      abad %.1f, hip %.1f, knee %.1f N·m%s\n", peak_abad, peak_hip,
                peak_knee, r.torque_saturated ? " (saturated)" : "");
    std::printf("controller       %s%s%s\n", r.final_mode.c_str(), r.fault.empty() ? "" : ": ",
                r.fault.c_str());
    if (!out_dir.empty()) {
      const std::string path = out_dir + "/result.json";
      dlc::cli::write_text_atomically(path, dlc::sim::to_json(r).dump(1) + "\n");
      std::printf("result           %s\n", path.c_str());
      if (frames > 0 && r.filmstrip_error.empty())
        std::printf("filmstrip        %s\n", options.filmstrip_path.c_str());
      if (!r.filmstrip_error.empty())
        std::printf("filmstrip        not rendered: %s\n", r.filmstrip_error.c_str());
    }
    return r.landed ? 0 : 4;
  } catch (const dlc::sim::BadPlanFile& e) {
    std::cerr << "dlc_sim: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "dlc_sim: " << e.what() << "\n";
    return 1;
  }
}
