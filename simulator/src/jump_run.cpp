#include "dlc_sim/jump_run.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_cli/data_dir.hpp"
#include "dlc_robot/plan_file.hpp"
#include "dlc_sim/filmstrip.hpp"
#include "dlc_sim/mujoco_robot.hpp"
#include "dlc_sim/obstacle_clearance.hpp"
#include "dlc_types/constants.hpp"
#include "dlc_types/legs.hpp"
#include "dlc_types/robot_name.hpp"

namespace dlc::sim {
namespace {

using types::kPi;
using types::wrap_angle;

struct PlanInfo {
  std::string motion;
  std::string robot = kDefaultRobot;  // robot.name; older files: the Mini Cheetah
  std::array<double, 3> target{};
  double target_pitch = 0;
  double takeoff_time = 0;
  std::array<double, 3> start_pos{}, start_rpy{};
  std::optional<Terrain> terrain;
  // plan/2: the whole robot's planned CoM, CoM velocity and angular momentum at lift-off.
  bool has_centroidal = false;
  robot::WholeBodyState liftoff;
};

// The start feet of a plan on a terrain must stand on ground_start: the samples are world frame,
// so a plan from raised ground carries the ground height in its z values.
void check_start_feet(const robot::PlanFile& file, const Terrain& t, const std::string& what) {
  if (!file.start->feet)
    throw BadPlanFile(what +
                      ": terrain: the first sample's foot_pos (4 positions of 3 numbers) is "
                      "missing");
  for (int leg = 0; leg < robot::kLegs; ++leg) {
    if (!file.trajectory.samples.front().contact[leg]) continue;
    const robot::Vec3& foot = (*file.start->feet)[leg];
    const double x = foot[0], y = foot[1], z = foot[2];
    const double u = t.u_of(x, y);
    std::string problem;
    if (t.ground_height(u) != t.ground_start)
      problem = "stands on the landing side of the edge (u = " + std::to_string(u) + ", edge " +
                std::to_string(*t.edge) + ")";
    else if (std::abs(z - t.ground_start) > 0.02)
      problem = "is at z = " + std::to_string(z) +
                ", not on ground_start = " + std::to_string(t.ground_start) +
                " (samples are world frame)";
    if (!problem.empty())
      throw BadPlanFile(what + ": terrain: the " + types::leg_name(leg) +
                        " foot of the first sample " + problem);
  }
}

// What the simulator needs of the plan file beyond the trajectory: the target, the robot, the
// take-off time, the trunk's start, the whole robot at lift-off and the terrain. A file without
// them (the robot side reads plans that lack them) is bad input.
PlanInfo plan_info(const robot::PlanFile& file, const std::string& what) {
  const std::string prefix = what + ": ";
  const robot::JointTrajectory& tr = file.trajectory;
  PlanInfo p;
  p.motion = tr.motion;
  if (!file.target) throw BadPlanFile(prefix + "key 'target': missing");
  p.target = {file.target->x, file.target->y, file.target->z};
  p.target_pitch = file.target->pitch;
  if (file.robot_name) {
    p.robot = *file.robot_name;
    if (!types::is_robot_name(p.robot))
      throw BadPlanFile(prefix + "robot.name '" + p.robot + "' is not a robot name (" +
                        types::kRobotNameRule + ")");
  }
  if (!file.phases) throw BadPlanFile(prefix + "key 'phases': missing");
  p.takeoff_time = file.takeoff_time();
  if (!file.start) throw BadPlanFile(prefix + "key 'samples': the plan has no samples");
  p.start_pos = file.start->pos;
  p.start_rpy = file.start->rpy;
  if (file.plan2) {
    // The first sample at or after lift-off (samples are on a fixed grid).
    for (std::size_t i = 0; i < tr.samples.size(); ++i)
      if (tr.samples[i].t >= p.takeoff_time - 1e-9) {
        if (!file.has_whole_body[i])
          throw BadPlanFile(prefix + "samples[" + std::to_string(i) +
                            "], at lift-off: the whole robot (com_pos, com_vel, h_ang, 3 numbers "
                            "each) is missing");
        p.has_centroidal = true;
        const types::PlanSample& at = tr.samples[i];
        p.liftoff = {at.com_pos, at.com_vel, at.h_ang};
        break;
      }
  }
  p.terrain = file.terrain;
  if (p.terrain) check_start_feet(file, *p.terrain, what);
  return p;
}

// Body axes from the MuJoCo quaternion: the verdict uses tilt angles, which have no singularity
// at a hind-leg stance (pitch −π/2), unlike roll-pitch-yaw.
struct Tilt {
  double roll = 0, pitch = 0;  // valid near level
  double nose_up_angle = 0;    // angle between the body x axis and world up
};
Tilt tilt_of(const mjData* d) {
  double R[9];
  mju_quat2Mat(R, d->qpos + 3);  // row-major, columns are the body axes in the world
  Tilt t;
  t.pitch = std::atan2(-R[6], std::hypot(R[7], R[8]));
  t.roll = std::atan2(R[7], R[8]);
  t.nose_up_angle = std::acos(std::clamp(R[6], -1.0, 1.0));
  return t;
}

// The camera frames the jump plane and keeps the edge and the obstacles in the picture (an
// obstacle's parts far above the jump are left out: a tall wall would shrink the robot).
FilmstripView filmstrip_view(const Terrain& t) {
  FilmstripView v;
  v.heading = t.heading;
  v.ground = t.ground_min();
  const double e[2] = {t.direction[0], t.direction[1]};
  auto at = [&](double u, double z) { return std::array<double, 3>{u * e[0], u * e[1], z}; };
  const double zmax = std::max(t.ground_start, t.ground_land) + 1.0;
  if (t.edge && t.ground_start != t.ground_land) {
    v.keep_in_view.push_back(at(*t.edge - 0.3, std::max(t.ground_start, t.ground_land)));
    v.keep_in_view.push_back(at(*t.edge + 0.3, std::max(t.ground_start, t.ground_land)));
  }
  for (const Obstacle& o : t.obstacles) {
    v.keep_in_view.push_back(at(o.u_min, std::clamp(o.z_min, v.ground, zmax)));
    v.keep_in_view.push_back(at(o.u_max, std::clamp(o.z_max, v.ground, zmax)));
  }
  return v;
}

// The scene the plan runs in: --scene, else generated from the plan's terrain (or for a robot
// other than the default's), else the shipped floor. scene_used names it for the result.
std::unique_ptr<MujocoRobot> load_scene(const PlanInfo& info, const RunOptions& opt,
                                        const std::string& what, std::string* scene_used_out) {
  const Terrain terrain = info.terrain.value_or(Terrain{});
  std::unique_ptr<MujocoRobot> robot;
  std::string scene_used = opt.scene;
  // The plan's robot: its model file under sim/ (the shipped floor scene includes the default
  // robot's; another robot's floor is generated like a terrain).
  const std::string robot_model = robot_model_path(info.robot);
  if (opt.scene.empty() && !std::filesystem::is_regular_file(robot_model))
    throw BadPlanFile(what + ": robot '" + info.robot + "' has no simulator model " + robot_model);
  if (!opt.scene.empty()) {
    robot = std::make_unique<MujocoRobot>(opt.scene);
  } else if (info.terrain || info.robot != kDefaultRobot) {
    if (!opt.scene_out.empty()) {
      const auto dir = std::filesystem::absolute(opt.scene_out).parent_path();
      const std::string include = std::filesystem::relative(robot_model, dir).string();
      cli::write_file_atomically(opt.scene_out, terrain_scene_xml(terrain, include));
      scene_used = opt.scene_out;
    } else {
      scene_used = "generated from the plan's terrain";
    }
    robot = std::make_unique<MujocoRobot>(
        load_scene_from_string(terrain_scene_xml(terrain, robot_model)));
  } else {
    scene_used = default_scene_path();
    robot = std::make_unique<MujocoRobot>(scene_used);
  }
  *scene_used_out = scene_used;
  return robot;
}

// The robot controller's parameters for this plan: its stand pose to settle into, and the
// options' overrides.
robot::ControllerParameters controller_parameters(const robot::JointTrajectory& plan,
                                                  const RunOptions& opt) {
  robot::ControllerParameters params;
  // Landing settles into the robot's stand pose on all four feet (a two-leg jump first lands on
  // the hind legs and then comes down onto the front feet). Older plan files lack the pose: the
  // Mini Cheetah's.
  const std::array<double, 3> stand =
      plan.robot.has_stand_joints ? plan.robot.stand_joints : std::array<double, 3>{0.0, -0.8, 1.6};
  for (int i = 0; i < robot::kJoints; ++i) params.landing_pose[i] = stand[i % 3];
  auto override_gain = [](std::array<double, 3>& gains, double v) {
    if (v >= 0) gains = {v, v, v};
  };
  override_gain(params.kp_track, opt.kp_track);
  override_gain(params.kd_track, opt.kd_track);
  override_gain(params.kp_land, opt.kp_land);
  override_gain(params.kd_land, opt.kd_land);
  if (opt.landing_hold >= 0) params.landing_hold_s = opt.landing_hold;
  if (opt.landing_q_cutoff >= 0) params.landing_q_cutoff_hz = opt.landing_q_cutoff;
  if (opt.landing_tau_cutoff >= 0) params.landing_tau_cutoff_hz = opt.landing_tau_cutoff;
  for (robot::StanceFeedbackGains* g : {&params.side_pair_feedback, &params.end_pair_feedback}) {
    if (opt.attitude_kp >= 0) g->kp = opt.attitude_kp;
    if (opt.attitude_kd >= 0) g->kd = opt.attitude_kd;
  }
  if (opt.com_kp >= 0) params.side_pair_feedback.kp_com = opt.com_kp;
  if (opt.com_kd >= 0) params.side_pair_feedback.kd_com = opt.com_kd;
  if (opt.stance_com_kd >= 0)
    params.four_feet_feedback.kd_com = params.end_pair_feedback.kd_com = opt.stance_com_kd;
  params.rolling_feet = opt.rolling_feet;
  if (opt.liftoff_lead >= 0) params.liftoff_lead_s = opt.liftoff_lead;
  return params;
}

// How long a condition has held without a break (s); negative while it does not hold.
struct HeldFor {
  double since = -1;
  double update(double t, bool holds) {
    if (!holds) {
      since = -1;
      return -1;
    }
    if (since < 0) since = t;
    return t - since;
  }
};

// A flight is 30 ms or more without a foot on the ground: a foot grazing the ground at lift-off,
// or one lifted briefly after touchdown, is not.
constexpr double kMinFlight = 0.03;

// After touchdown, flights of kMinFlight or more: the landing bounced
// (SimResult::hops_after_landing).
struct HopCounter {
  HeldFor off_ground;
  bool counted = false;  // this flight is counted already
  void update(double t, bool off, SimResult* r) {
    const double held = off_ground.update(t, off);
    if (held < kMinFlight) {
      counted = counted && held >= 0;
      return;
    }
    if (!counted) ++r->hops_after_landing;
    counted = true;
    r->longest_hop = std::max(r->longest_hop, held);
  }
};

// The verdict one second after touchdown, from ground truth: landed, or why not.
void judge_landing(const MujocoRobot& sim, const Terrain& terrain, const RunOptions& opt,
                   bool hind_leg_landing, const robot::JumpController& controller, SimResult* out) {
  SimResult& r = *out;
  const Tilt tilt = tilt_of(sim.data());
  const bool level = std::abs(wrap_angle(tilt.roll)) <= opt.upright_tolerance &&
                     std::abs(wrap_angle(tilt.pitch)) <= opt.upright_tolerance;
  const bool on_hind_legs = hind_leg_landing && tilt.nose_up_angle <= opt.upright_tolerance;
  // Standing on the landing ground: a foot on a top face at ground_land (the desk top when the
  // robot jumps up, the floor below a platform), the base clear of that ground.
  r.feet_on_landing_ground = sim.feet_on_surface(terrain.ground_land);
  const bool standing =
      r.feet_on_landing_ground > 0 && sim.base().pos[2] > terrain.ground_land + 0.1;
  const std::string landing_ground = terrain.ground_land > terrain.ground_start ? "the desk top"
                                     : terrain.ground_land < terrain.ground_start
                                         ? "the ground below the platform"
                                         : "the ground";
  char when[32];
  std::snprintf(when, sizeof when, "%.3f s", r.obstacle_hit_time);
  if (r.obstacle_contact) {
    r.verdict = "the " + r.obstacle_hit_part + " hit obstacle " + r.obstacle_hit + " at " + when;
  } else if (r.touchdown_time < 0) {
    r.verdict = "no touchdown detected";
  } else if (r.body_touched_ground) {
    r.verdict = "the body hit the ground";
  } else if (!(level || on_hind_legs)) {
    r.verdict = "not upright one second after touchdown (roll " + std::to_string(tilt.roll) +
                ", pitch " + std::to_string(tilt.pitch) + ")";
  } else if (!standing) {
    r.verdict = "not standing on " + landing_ground +
                " (z = " + std::to_string(terrain.ground_land) + ") one second after touchdown";
  } else if (controller.mode() == robot::ControllerMode::safe_damping) {
    r.verdict = "controller fault: " + controller.fault();
  } else {
    r.landed = true;
    r.verdict = on_hind_legs ? "landed, standing on the hind legs" : "landed upright";
  }
}

}  // namespace

std::string default_scene_path() {
  return cli::default_data_dir() + "/sim/scene_floor.xml";
}

SimResult run_plan_file(const std::string& plan_path, const RunOptions& opt) {
  // The plan file reader checks schema, keys and shapes; the simulator what it needs beyond the
  // trajectory.
  robot::PlanFile file;
  if (const std::string err = robot::load_plan_file(plan_path, &file); !err.empty())
    throw BadPlanFile(err);
  return run_plan(std::move(file), "plan file " + plan_path, opt);
}

SimResult run_plan(robot::PlanFile file, const std::string& what, const RunOptions& opt) {
  const PlanInfo info = plan_info(file, what);
  const auto plan = std::make_shared<robot::JointTrajectory>(std::move(file.trajectory));

  const Terrain terrain = info.terrain.value_or(Terrain{});
  std::string scene_used;
  const std::unique_ptr<MujocoRobot> robot = load_scene(info, opt, what, &scene_used);
  MujocoRobot& sim = *robot;
  sim.set_state(info.start_pos, info.start_rpy, plan->samples.front().q);

  // The plan says which feet it lands on; a plan file that predates controller.landing_mode lands
  // on the hind legs when its target stands the trunk up (pitch −π/2, the two-leg jump).
  const bool hind_leg_landing = plan->landing_mode == robot::LandingMode::unspecified
                                    ? std::abs(wrap_angle(info.target_pitch) + kPi / 2) < 0.1
                                    : plan->landing_mode == robot::LandingMode::rear_pair;
  const robot::ControllerParameters params = controller_parameters(*plan, opt);
  robot::JumpController controller(params);
  controller.publish(plan);

  SimResult r;
  r.motion = info.motion;
  r.landing_mode = hind_leg_landing ? "rear_pair" : "four_feet";
  r.target = info.target;
  r.terrain = terrain;
  r.terrain_from_plan = info.terrain.has_value();
  r.scene = scene_used;
  r.planned_touchdown_time = plan->duration();
  const int steps_per_control =
      std::max(1, static_cast<int>(std::lround(1.0 / (opt.control_rate_hz * sim.timestep()))));
  const double log_period = 1.0 / opt.trajectory_rate_hz;
  const double hard_end = plan->duration() + opt.settle_time + 2.0;
  double next_log = 0, next_frame = 0, sq_err = 0;
  HeldFor no_feet;        // after the plan's take-off
  bool airborne = false;  // once it has flown (it stays so)
  HopCounter hops;
  long err_count = 0;
  std::vector<Snapshot> frames;
  const double frame_period =
      opt.filmstrip_frames > 1 ? (plan->duration() + opt.settle_time) / (opt.filmstrip_frames - 1)
                               : 1e9;

  if (!controller.start(sim.sense())) {
    r.verdict = "controller refused the plan: " + controller.fault();
    r.fault = controller.fault();
    r.final_mode = robot::to_string(controller.mode());
    return r;
  }
  robot::JointCommand cmd;
  ObstacleClearance nearest;  // named after the run
  for (long step = 0;; ++step) {
    const double t = sim.time();
    if (step % steps_per_control == 0) {
      const robot::SensorData s = sim.sense();
      cmd = controller.update(s);
      sim.apply(cmd.tau);
      r.torque_saturated |= cmd.saturated;
      for (int i = 0; i < robot::kJoints; ++i)
        r.peak_tau[i] = std::max(r.peak_tau[i], std::abs(cmd.tau[i]));
      if (cmd.mode == robot::ControllerMode::tracking) {
        const robot::PlanSample ref = plan->at(t);
        for (int i = 0; i < robot::kJoints; ++i) {
          const double e = ref.q[i] - s.q[i];
          sq_err += e * e;
          r.tracking_max = std::max(r.tracking_max, std::abs(e));
        }
        err_count += robot::kJoints;
      }
    }
    if (info.has_centroidal && !r.has_liftoff && t >= info.takeoff_time - 1e-9) {
      const CentroidalState c = sim.centroidal();
      r.has_liftoff = true;
      for (int k = 0; k < 3; ++k) {
        r.liftoff_com_error[k] = c.com[k] - info.liftoff.com[k];
        r.liftoff_vel_error[k] = c.com_vel[k] - info.liftoff.com_vel[k];
        r.liftoff_h_error[k] = c.h_ang[k] - info.liftoff.h_ang[k];
      }
      const double flight = plan->duration() - info.takeoff_time;
      r.liftoff_predicted_miss =
          std::hypot(r.liftoff_com_error[0] + flight * r.liftoff_vel_error[0],
                     r.liftoff_com_error[1] + flight * r.liftoff_vel_error[1]);
    }
    const ContactState contacts = sim.contacts();
    const bool body_contact = contacts.body_on_terrain;
    r.body_touched_ground |= body_contact;
    if (contacts.obstacle_contact() && !r.obstacle_contact) {
      r.obstacle_hit = contacts.obstacle;
      r.obstacle_hit_part = contacts.part;
      r.obstacle_hit_time = t;
    }
    r.obstacle_contact |= contacts.obstacle_contact();
    if (const ObstacleClearance c = obstacle_clearance(sim.model(), sim.data(), terrain);
        c.distance < nearest.distance) {
      nearest = c;
      r.obstacle_clearance_time = t;
    }
    r.obstacle_body_contact |= contacts.obstacle_body;
    r.obstacle_leg_contact |= contacts.obstacle_leg;
    // Touchdown: the first foot contact after the robot has really been airborne (no foot on the
    // ground) once the plan's flight phase has begun — a foot that leaves late is not a landing.
    const int feet_down = contacts.feet_on_ground;
    airborne =
        airborne || no_feet.update(t, t >= info.takeoff_time && feet_down == 0) >= kMinFlight;
    if (r.touchdown_time >= 0) hops.update(t, feet_down == 0 && !body_contact, &r);
    if (r.touchdown_time < 0 && airborne && feet_down > 0) {
      r.touchdown_time = t;
      const BaseState b = sim.base();
      r.landing_error = std::hypot(b.pos[0] - info.target[0], b.pos[1] - info.target[1]);
      r.landing_error_z = b.pos[2] - info.target[2];
    }
    if (t + 1e-9 >= next_log) {
      const BaseState b = sim.base();
      r.trajectory.push_back({t, b.pos, b.rpy, sim.sense().gyro, body_contact,
                              contacts.obstacle_contact(), feet_down});
      next_log += log_period;
    }
    if (opt.filmstrip_frames > 0 && t + 1e-9 >= next_frame) {
      frames.push_back(
          {t, std::vector<double>(sim.data()->qpos, sim.data()->qpos + sim.model()->nq)});
      next_frame += frame_period;
    }
    const double end = r.touchdown_time >= 0 ? r.touchdown_time + opt.settle_time : hard_end;
    if (t >= end || t >= hard_end) break;
    sim.step();
  }
  r.tracking_rms = err_count ? std::sqrt(sq_err / err_count) : 0.0;
  if (nearest.geom >= 0) {
    r.obstacle_clearance = nearest.distance;
    r.obstacle_clearance_part = sim.part_of_geom(nearest.geom);
    r.obstacle_clearance_obstacle = kObstaclePrefix + std::to_string(nearest.obstacle);
  }
  r.final_mode = robot::to_string(controller.mode());
  r.fault = controller.fault();

  judge_landing(sim, terrain, opt, hind_leg_landing, controller, &r);
  if (opt.filmstrip_frames > 0 && !opt.filmstrip_path.empty()) {
    // A picture is a bonus: a machine without a working offscreen GL still gets its verdict.
    try {
      FilmstripView view = filmstrip_view(terrain);
      view.target = info.target;
      view.target_ground = terrain.ground_land;
      view.keep_in_view.push_back(info.target);
      write_filmstrip(sim.model(), frames, opt.filmstrip_path, 480, 360, view);
    } catch (const std::exception& e) {
      r.filmstrip_error = e.what();
    }
  }
  return r;
}

nlohmann::ordered_json to_json(const SimResult& r) {
  nlohmann::ordered_json j;
  j["schema"] = "dlc.sim_result/1";
  j["motion"] = r.motion;
  j["landed"] = r.landed;
  j["verdict"] = r.verdict;
  j["landing_mode"] = r.landing_mode;
  j["target"] = r.target;
  j["landing_error"] = r.landing_error;
  j["landing_error_z"] = r.landing_error_z;
  j["touchdown_time"] = r.touchdown_time;
  j["planned_touchdown_time"] = r.planned_touchdown_time;
  j["hops_after_landing"] = r.hops_after_landing;
  j["longest_hop"] = r.longest_hop;
  if (r.has_liftoff)
    j["liftoff"] = {{"com_error", r.liftoff_com_error},
                    {"com_vel_error", r.liftoff_vel_error},
                    {"h_ang_error", r.liftoff_h_error},
                    {"predicted_miss", r.liftoff_predicted_miss}};
  else
    j["liftoff"] = nullptr;
  j["peak_tau"] = r.peak_tau;
  j["tracking_rms"] = r.tracking_rms;
  j["tracking_max"] = r.tracking_max;
  j["torque_saturated"] = r.torque_saturated;
  j["body_touched_ground"] = r.body_touched_ground;
  j["obstacle_contact"] = r.obstacle_contact;
  j["obstacle_body_contact"] = r.obstacle_body_contact;
  j["obstacle_leg_contact"] = r.obstacle_leg_contact;
  if (std::isfinite(r.obstacle_clearance))
    j["obstacle_clearance"] = {{"m", r.obstacle_clearance},
                               {"part", r.obstacle_clearance_part},
                               {"obstacle", r.obstacle_clearance_obstacle},
                               {"t", r.obstacle_clearance_time}};
  else
    j["obstacle_clearance"] = nullptr;
  if (r.obstacle_contact)
    j["obstacle_hit"] = {
        {"t", r.obstacle_hit_time}, {"obstacle", r.obstacle_hit}, {"part", r.obstacle_hit_part}};
  else
    j["obstacle_hit"] = nullptr;
  j["feet_on_landing_ground"] = r.feet_on_landing_ground;
  j["terrain"] = to_json(r.terrain);
  j["terrain_from_plan"] = r.terrain_from_plan;
  j["scene"] = r.scene;
  j["final_mode"] = r.final_mode;
  j["fault"] = r.fault;
  if (!r.filmstrip_error.empty()) j["filmstrip_error"] = r.filmstrip_error;
  auto traj = nlohmann::ordered_json::array();
  for (const TrajectoryPoint& p : r.trajectory)
    traj.push_back({{"t", p.t},
                    {"base_pos", p.base_pos},
                    {"base_rpy", p.base_rpy},
                    {"base_omega", p.base_omega},
                    {"body_ground_contact", p.body_ground_contact},
                    {"obstacle_contact", p.obstacle_contact},
                    {"feet_on_ground", p.feet_on_ground}});
  j["trajectory"] = traj;
  return j;
}

}  // namespace dlc::sim
