#include "dlc/motion.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <stdexcept>

#include "dlc/file_io.hpp"
#include "dlc/motion_kind.hpp"
#include "dlc/robot_model.hpp"
#include "dlc_types/robot_name.hpp"

namespace dlc {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("motion catalogue " + path + ": " + what);
}

Interval interval(const YAML::Node& n, const std::string& path, const std::string& key) {
  if (!n || !n.IsSequence() || n.size() != 2) fail(path, "'" + key + "' must be [min, max]");
  Interval i{n[0].as<double>(), n[1].as<double>()};
  if (!std::isfinite(i.min) || !std::isfinite(i.max) || i.min > i.max)
    fail(path, "'" + key + "' must be finite with min <= max");
  return i;
}

double number(const YAML::Node& n, const std::string& path, const std::string& key) {
  if (!n) fail(path, "missing key '" + key + "'");
  double v = 0;
  try {
    v = n.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, "'" + key + "' must be a number (line " + std::to_string(n.Mark().line + 1) + ")");
  }
  if (!std::isfinite(v)) fail(path, "'" + key + "' is not finite");
  return v;
}

}  // namespace

const char* to_string(ContactMode mode) {
  switch (mode) {
    case ContactMode::four_feet:
      return "four_feet";
    case ContactMode::rear_pair:
      return "rear_pair";
    case ContactMode::front_pair:
      return "front_pair";
  }
  return "?";
}

ContactMode contact_mode_from_string(const std::string& s) {
  if (s == "four_feet") return ContactMode::four_feet;
  if (s == "rear_pair") return ContactMode::rear_pair;
  if (s == "front_pair") return ContactMode::front_pair;
  throw std::runtime_error("unknown contact mode '" + s + "'");
}

// One catalogue row's keys into m (where: "motions.<name>." for the messages).
static void parse_motion_fields(const YAML::Node& n, const std::string& path,
                                const std::string& where, MotionSpec& m) {
  m.description = n["description"] ? n["description"].as<std::string>() : "";
  if (n["plane"]) {  // absent: the MotionSpec's default, the sagittal plane
    if (const auto plane = plane_kind_named(n["plane"].as<std::string>()))
      m.plane = *plane;
    else
      fail(path, "'" + where + "plane' must be " + plane_kind_names());
  }
  m.mirror = n["mirror"] ? n["mirror"].as<bool>() : false;
  if (const auto schedule =
          schedule_named(n["schedule"] ? n["schedule"].as<std::string>() : std::string()))
    m.schedule = *schedule;
  else
    fail(path, "'" + where + "schedule' must be " + schedule_names());
  const std::string landing = n["landing"] ? n["landing"].as<std::string>() : "";
  if (const auto parsed = types::landing_mode_from_string(landing))
    m.landing = *parsed;
  else
    fail(path, "'" + where + "landing' must be four_feet or rear_pair");
  const YAML::Node modes = n["waypoint_modes"];
  if (!modes || !modes.IsSequence() || modes.size() != 3)
    fail(path, "'" + where + "waypoint_modes' must list 3 contact modes");
  for (int i = 0; i < 3; ++i)
    m.waypoint_modes[i] = contact_mode_from_string(modes[i].as<std::string>());
  const YAML::Node ts = n["t_space"];
  if (!ts) fail(path, "missing key '" + where + "t_space'");
  const char* tnames[3] = {"T1", "T2", "T3"};
  for (int i = 0; i < 3; ++i) {
    m.t_space[i] = interval(ts[tnames[i]], path, where + "t_space." + tnames[i]);
    if (m.t_space[i].min <= 0) fail(path, "'" + where + "t_space' durations must be > 0");
  }
  if (const YAML::Node sw = n["search_window"]) {
    if (!sw.IsSequence() || sw.size() != 3)
      fail(path, "'" + where + "search_window' must list 3 waypoint windows");
    for (int i = 0; i < 3; ++i) {
      const std::string key = where + "search_window[" + std::to_string(i) + "].";
      m.search_window[i] = std::array<Interval, 3>{interval(sw[i]["u"], path, key + "u"),
                                                   interval(sw[i]["z"], path, key + "z"),
                                                   interval(sw[i]["theta"], path, key + "theta")};
    }
  }
  const YAML::Node range = n["range"];
  if (!range) fail(path, "missing key '" + where + "range'");
  m.range_u = interval(range["u"], path, where + "range.u");
  m.range_z = interval(range["z"], path, where + "range.z");
  m.range_theta = interval(range["theta"], path, where + "range.theta");
  if (range["apex"]) m.range_apex = interval(range["apex"], path, where + "range.apex");
  if (range["turn"]) {
    m.range_turn = number(range["turn"], path, where + "range.turn");
    if (!(m.range_turn >= 0 && m.range_turn < 1.0))
      fail(path, "'" + where + "range.turn' must be in [0, 1) rad");
  }
  const YAML::Node def = n["default"];
  if (!def) fail(path, "missing key '" + where + "default'");
  // World-frame default target; fields not given are 0.
  for (auto [key, field] : {std::pair<const char*, double*>{"x", &m.default_target.x},
                            {"y", &m.default_target.y},
                            {"z", &m.default_target.z},
                            {"roll", &m.default_target.roll},
                            {"pitch", &m.default_target.pitch},
                            {"yaw", &m.default_target.yaw}})
    if (def[key]) *field = number(def[key], path, where + "default." + key);
  if (m.uses_apex()) m.default_target.apex = number(def["apex"], path, where + "default.apex");
  if (const YAML::Node terrain = n["terrain"]) {
    m.default_ground_land = number(terrain["ground_land"], path, where + "terrain.ground_land");
    m.default_edge = number(terrain["edge"], path, where + "terrain.edge");
    if (terrain["range_ground_land"])
      m.range_ground_land =
          interval(terrain["range_ground_land"], path, where + "terrain.range_ground_land");
  }
  if (const YAML::Node obstacles = n["obstacles"]) {
    if (!obstacles.IsSequence()) fail(path, "'" + where + "obstacles' must be a list");
    for (std::size_t i = 0; i < obstacles.size(); ++i) {
      const std::string key = where + "obstacles[" + std::to_string(i) + "].";
      m.default_obstacles.push_back({interval(obstacles[i]["u"], path, key + "u"),
                                     interval(obstacles[i]["z"], path, key + "z")});
    }
  }
  MotionSettings& settings = m.settings;
  if (const YAML::Node swing = n["swing"]) {
    settings.swing_tuck = number(swing["tuck"], path, where + "swing.tuck");
    settings.swing_hold = swing["hold"] ? number(swing["hold"], path, where + "swing.hold") : 0.0;
    settings.swing_extend = number(swing["extend"], path, where + "swing.extend");
    if (!(settings.swing_tuck > 0 && settings.swing_hold >= 0 && settings.swing_extend > 0 &&
          settings.swing_tuck + settings.swing_hold + settings.swing_extend <= 1.0 + 1e-9))
      fail(path, "'" + where + "swing' shares must be positive and sum to at most 1");
    if (const YAML::Node pose = swing["pose"]) {
      if (!pose.IsSequence() || pose.size() != 3)
        fail(path, "'" + where + "swing.pose' must be [abad, hip, knee] (3 numbers, rad)");
      std::array<double, 3> q{};
      for (int j = 0; j < 3; ++j)
        q[j] = number(pose[j], path, where + "swing.pose[" + std::to_string(j) + "]");
      settings.swing_pose = q;
    }
  }
  m.energy_ref = number(n["energy_ref"], path, where + "energy_ref");
  if (n["landing_foot_lead"])
    m.landing_foot_lead = number(n["landing_foot_lead"], path, where + "landing_foot_lead");
  if (n["obstacle_clearance"]) {
    settings.obstacle_clearance =
        number(n["obstacle_clearance"], path, where + "obstacle_clearance");
    if (!(settings.obstacle_clearance >= 0 && settings.obstacle_clearance < 0.2))
      fail(path, "'" + where + "obstacle_clearance' must be in [0, 0.2) m");
  }
  if (n["torque_reserve"]) {
    settings.torque_reserve = number(n["torque_reserve"], path, where + "torque_reserve");
    if (!(settings.torque_reserve >= 0 && settings.torque_reserve <= 0.5))
      fail(path, "'" + where + "torque_reserve' must be in [0, 0.5]");
  }
  if (n["liftoff_lead"]) {
    m.liftoff_lead = number(n["liftoff_lead"], path, where + "liftoff_lead");
    if (!(m.liftoff_lead >= 0 && m.liftoff_lead <= 0.02))
      fail(path, "'" + where + "liftoff_lead' must be in [0, 0.02] s");
  }
  if (n["landing_foot_spread"]) {
    m.landing_foot_spread = number(n["landing_foot_spread"], path, where + "landing_foot_spread");
    if (m.landing_foot_spread < 0 || m.landing_foot_spread > 0.2)
      fail(path, "'" + where + "landing_foot_spread' must be in [0, 0.2] m");
  }
  if (n["max_touchdown_pitch_rate"])
    settings.max_touchdown_pitch_rate =
        number(n["max_touchdown_pitch_rate"], path, where + "max_touchdown_pitch_rate");
  if (n["restart_generations"]) {
    const double g = number(n["restart_generations"], path, where + "restart_generations");
    if (!(g >= 10 && g <= 1000 && g == std::floor(g)))
      fail(path, "'" + where + "restart_generations' must be an integer from 10 to 1000");
    m.restart_generations = static_cast<std::size_t>(g);
  }
  if (n["min_population"]) {
    const double np = number(n["min_population"], path, where + "min_population");
    if (!(np >= 4 && np <= 1024 && np == std::floor(np)))
      fail(path, "'" + where + "min_population' must be an integer from 4 to 1024");
    m.min_population = static_cast<std::size_t>(np);
  }
}

MotionCatalogue MotionCatalogue::load(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "motion catalogue");
  if (!root["motions"] || !root["motions"].IsMap()) fail(path, "missing map 'motions'");
  MotionCatalogue cat;
  if (root["robot"]) {
    cat.robot_ = root["robot"].IsScalar() ? root["robot"].as<std::string>() : "";
    if (!types::is_robot_name(cat.robot_))
      fail(path, std::string("'robot' must be a robot name (") + types::kRobotNameRule +
                     "), got '" + cat.robot_ + "'");
  }
  for (const auto& kv : root["motions"]) {
    MotionSpec m;
    m.name = kv.first.as<std::string>();
    const YAML::Node n = kv.second;
    const std::string where = "motions." + m.name + ".";
    try {
      parse_motion_fields(n, path, where, m);
    } catch (const YAML::Exception& e) {
      fail(path, "'" + where + "': " + e.what());
    }
    if (std::string e = m.validate(m.default_target); !e.empty())
      fail(path, "'" + where + "default': " + e);
    cat.motions_[m.name] = m;
  }
  if (cat.motions_.empty()) fail(path, "no motions defined");
  return cat;
}

std::string MotionCatalogue::default_path() {
  return default_data_dir() + "/motions.yaml";
}

const MotionSpec& MotionCatalogue::get(const std::string& name) const {
  auto it = motions_.find(name);
  if (it == motions_.end()) {
    std::string known;
    for (const auto& kv : motions_) known += (known.empty() ? "" : ", ") + kv.first;
    throw std::runtime_error("unknown motion '" + name + "' (known: " + known + ")");
  }
  return it->second;
}

std::vector<std::string> MotionCatalogue::names() const {
  std::vector<std::string> out;
  for (const auto& kv : motions_) out.push_back(kv.first);
  return out;
}

}  // namespace dlc
