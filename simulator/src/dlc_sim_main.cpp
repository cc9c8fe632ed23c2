// dlc_sim: runs a plan file in the MuJoCo Mini Cheetah with the robot's own controller, or serves
// the simulated robot to a robot program over the low-level protocol.
//   dlc_sim run PLAN.json [--out DIR] [--scene FILE] [--frames N]
//   dlc_sim serve --port P --out DIR [--lockstep] [--seed S] [--scene FILE] [--exit-after-idle S]
//                 [--sensor-latency-ms L] [--imu-noise G,A,ACC] [--encoder-noise Q,QD]
// Exit codes: 0 landed (run) or stopped (serve), 4 did not land, 2 bad input, 1 simulator error.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <vector>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/options.hpp"
#include "dlc_cli/output_paths.hpp"
#include "dlc_sim/jump_run.hpp"
#include "dlc_sim/serve.hpp"

namespace {

// Far above the controller's gains (tracking 40 N·m/rad, feedback 100), low enough to keep a typo
// from being simulated as a plausible robot.
constexpr double kMaxGain = 10000;

struct ServeArgs {
  dlc::sim::ServeOptions options;
  std::vector<double> imu_noise, encoder_noise;
  double latency_ms = 0;
};

CLI::App* add_serve(CLI::App& app, ServeArgs* a) {
  CLI::App* serve = app.add_subcommand(
      "serve",
      "serve the simulated robot over the low-level protocol (loopback UDP, "
      "docs/lowlevel-protocol.md) until SIGTERM or SIGINT, then write DIR/truth.json");
  dlc::sim::ServeOptions& o = a->options;
  serve->add_option("--port", o.port, "UDP port on 127.0.0.1 (0: any free port, printed)")
      ->required()
      ->transform(dlc::cli::unsigned_in(0, 65535));
  serve->add_option("--out", o.out_dir, "write truth.json here")->required();
  serve->add_flag("--lockstep", o.lockstep,
                  "advance one control period (2 ms) per command received, then send the "
                  "sensors (deterministic; else real time)");
  serve->add_option("--seed", o.seed, "seed of the sensor noise")->transform(dlc::cli::seed());
  serve->add_option("--scene", o.scene,
                    "MJCF scene with a 'floor' geom (default library_data/sim/scene_floor.xml)");
  serve
      ->add_option("--exit-after-idle", o.exit_after_idle,
                   "stop after this many s of wall clock without a command (0: never)")
      ->transform(dlc::cli::real_in(0, 86400));
  serve
      ->add_option("--sensor-latency-ms", a->latency_ms,
                   "deliver the sensors this late (ms, rounded up to whole 1 ms physics steps)")
      ->transform(dlc::cli::real_in(0, 100));
  serve
      ->add_option("--imu-noise", a->imu_noise,
                   "IMU noise σ: GYRO,ATTITUDE,ACCEL (rad/s, rad, m/s²; default off)")
      ->delimiter(',')
      ->expected(3)
      ->transform(dlc::cli::real_in(0, 10));
  serve
      ->add_option("--encoder-noise", a->encoder_noise,
                   "encoder noise σ: Q,QD (rad, rad/s; default off)")
      ->delimiter(',')
      ->expected(2)
      ->transform(dlc::cli::real_in(0, 10));
  return serve;
}

int run_serve(ServeArgs& a) {
  dlc::sim::ServeOptions& o = a.options;
  if (!o.scene.empty() && !std::filesystem::is_regular_file(o.scene))
    return dlc::cli::bad_input("dlc_sim", "--scene " + o.scene + ": no such file");
  if (const std::string err = dlc::cli::prepare_output_dir("--out", o.out_dir); !err.empty())
    return dlc::cli::bad_input("dlc_sim", err);
  o.sensor_latency = a.latency_ms / 1000;
  if (a.imu_noise.size() == 3) {
    o.noise.gyro = a.imu_noise[0];
    o.noise.attitude = a.imu_noise[1];
    o.noise.accel = a.imu_noise[2];
  }
  if (a.encoder_noise.size() == 2) {
    o.noise.encoder_q = a.encoder_noise[0];
    o.noise.encoder_qd = a.encoder_noise[1];
  }
  try {
    return dlc::sim::serve(o, std::cout, std::cerr);
  } catch (const std::exception& e) {
    std::cerr << "dlc_sim: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulate a dlc.plan/2 (or /1) jump in MuJoCo with the robot controller"};
  dlc::cli::setup(app, "dlc_sim", "4 did not land (run)");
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
      {"--landing-q-cutoff", &options.landing_q_cutoff,
       "Hz, the landing's low-pass on the joint targets towards the stand (default 4)", 1000.0},
      {"--landing-tau-cutoff", &options.landing_tau_cutoff,
       "Hz, how fast the touchdown's torque step into the landing PD fades (default 10; 0: at "
       "once)",
       1000.0},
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
  ServeArgs serve_args;
  CLI::App* serve = add_serve(app, &serve_args);
  if (const auto rc = dlc::cli::parse(app, argc, argv)) return *rc;
  if (serve->parsed()) return run_serve(serve_args);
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
    std::printf("hops             %d after touchdown (longest %.3f s)\n", r.hops_after_landing,
                r.longest_hop);
    if (r.terrain_from_plan) {
      const dlc::sim::Terrain& t = r.terrain;
      std::printf("terrain          %s, heading %.3f rad, ground %.3f -> %.3f m, %zu obstacle(s)\n",
                  t.plane.c_str(), t.heading, t.ground_start, t.ground_land, t.obstacles.size());
      std::printf("scene            %s\n", r.scene.c_str());
      std::printf(
          "obstacle contact %s\n",
          r.obstacle_contact ? (r.obstacle_hit_part + " on " + r.obstacle_hit).c_str() : "none");
      if (std::isfinite(r.obstacle_clearance))  // with obstacles
        std::printf("obstacle clear.  %.3f m (%s to %s at %.3f s)\n", r.obstacle_clearance,
                    r.obstacle_clearance_part.c_str(), r.obstacle_clearance_obstacle.c_str(),
                    r.obstacle_clearance_time);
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
      dlc::cli::write_file_atomically(path, dlc::sim::to_json(r).dump(1) + "\n");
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
