#include "dlc/robot_model.hpp"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "dlc/file_io.hpp"

namespace dlc {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("robot model " + path + ": " + what);
}

YAML::Node child(const YAML::Node& node, const std::string& key, const std::string& path,
                 const std::string& where) {
  if (!node.IsMap() || !node[key]) fail(path, "missing key '" + where + key + "'");
  return node[key];
}

double number(const YAML::Node& node, const std::string& key, const std::string& path,
              const std::string& where) {
  YAML::Node v = child(node, key, path, where);
  double out = 0;
  try {
    out = v.as<double>();
  } catch (const YAML::Exception&) {
    fail(path, "key '" + where + key + "' is not a number");
  }
  if (!std::isfinite(out)) fail(path, "key '" + where + key + "' is not finite");
  return out;
}

Eigen::Vector3d vec3(const YAML::Node& node, const std::string& key, const std::string& path,
                     const std::string& where) {
  YAML::Node v = child(node, key, path, where);
  if (!v.IsSequence() || v.size() != 3) fail(path, "key '" + where + key + "' must be a list of 3");
  Eigen::Vector3d out;
  for (int i = 0; i < 3; ++i) {
    try {
      out[i] = v[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "key '" + where + key + "' has a non-numeric element");
    }
    if (!std::isfinite(out[i])) fail(path, "key '" + where + key + "' has a non-finite element");
  }
  return out;
}

void require_positive(double v, const std::string& path, const std::string& key) {
  if (!(v > 0)) fail(path, "key '" + key + "' must be > 0");
}

}  // namespace

Eigen::Vector3d RobotModel::hip_location(int leg) const {
  return {is_front(leg) ? hip_offset.x() : -hip_offset.x(), side_sign(leg) * hip_offset.y(),
          hip_offset.z()};
}

std::string RobotModel::hash() const {
  std::ostringstream s;
  s.precision(9);
  auto put = [&](double v) { s << v << ';'; };
  auto put3 = [&](const Eigen::Vector3d& v) {
    for (int i = 0; i < 3; ++i) put(v[i]);
  };
  s << name << ';';
  put(mass);
  put3(inertia);
  put(gravity);
  put(mu);
  put(min_joint_height);
  put3(hip_offset);
  put(l1);
  put(l2);
  put(l3);
  put(l4);
  put3(body_box);
  put(mass_body);
  put(mass_abad);
  put(mass_hip);
  put(mass_knee);
  put(body_iyy);
  put(abad_iyy);
  put(hip_iyy);
  put(knee_iyy);
  put(body_ixx);
  put(abad_ixx);
  put(hip_ixx);
  put(knee_ixx);
  put(body_izz);
  put(abad_izz);
  put(hip_izz);
  put(knee_izz);
  put(hip_com.x());
  put(hip_com.y());
  put(knee_com.x());
  put(knee_com.y());
  put3(torque_limit);
  put(joint_speed_limit);
  put3(joint_min);
  put3(joint_max);
  put3(stand_joints);
  put3(tuck_joints);
  put(landing_foot_lead);
  put(control_rate_hz);
  const std::string text = s.str();
  return fnv1a64_hex(text.data(), text.size());
}

RobotModel load_robot_model(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "robot model");
  RobotModel m;
  YAML::Node name = child(root, "name", path, "");
  m.name = name.as<std::string>();
  YAML::Node planning = child(root, "planning", path, "");
  m.mass = number(planning, "mass", path, "planning.");
  m.inertia = vec3(planning, "inertia", path, "planning.");
  m.gravity = number(planning, "gravity", path, "planning.");
  m.mu = number(planning, "friction_mu", path, "planning.");
  m.min_joint_height = number(planning, "min_joint_height", path, "planning.");
  YAML::Node geo = child(root, "geometry", path, "");
  m.hip_offset = vec3(geo, "hip_offset", path, "geometry.");
  m.l1 = number(geo, "abad_link", path, "geometry.");
  m.l4 = number(geo, "knee_offset_y", path, "geometry.");
  m.l2 = number(geo, "thigh", path, "geometry.");
  m.l3 = number(geo, "shank", path, "geometry.");
  m.body_box = vec3(geo, "body_box", path, "geometry.");
  YAML::Node masses = child(root, "masses", path, "");
  m.mass_body = number(masses, "body", path, "masses.");
  m.mass_abad = number(masses, "abad", path, "masses.");
  m.mass_hip = number(masses, "hip", path, "masses.");
  m.mass_knee = number(masses, "knee", path, "masses.");
  YAML::Node links = child(root, "links", path, "");
  m.body_iyy = number(links, "body_iyy", path, "links.");
  m.abad_iyy = number(links, "abad_iyy", path, "links.");
  m.hip_iyy = number(links, "hip_iyy", path, "links.");
  m.knee_iyy = number(links, "knee_iyy", path, "links.");
  m.body_ixx = number(links, "body_ixx", path, "links.");
  m.abad_ixx = number(links, "abad_ixx", path, "links.");
  m.hip_ixx = number(links, "hip_ixx", path, "links.");
  m.knee_ixx = number(links, "knee_ixx", path, "links.");
  m.body_izz = number(links, "body_izz", path, "links.");
  m.abad_izz = number(links, "abad_izz", path, "links.");
  m.hip_izz = number(links, "hip_izz", path, "links.");
  m.knee_izz = number(links, "knee_izz", path, "links.");
  for (auto [key, out] : {std::pair<const char*, Eigen::Vector2d*>{"hip_com", &m.hip_com},
                          {"knee_com", &m.knee_com}}) {
    YAML::Node v = child(links, key, path, "links.");
    if (!v.IsSequence() || v.size() != 2)
      fail(path, std::string("key 'links.") + key + "' must be a list of 2");
    *out = {v[0].as<double>(), v[1].as<double>()};
    if (!out->allFinite()) fail(path, std::string("key 'links.") + key + "' is not finite");
  }
  YAML::Node limits = child(root, "limits", path, "");
  m.torque_limit = vec3(limits, "torque", path, "limits.");
  m.joint_speed_limit = number(limits, "joint_speed", path, "limits.");
  m.joint_min = vec3(limits, "joint_min", path, "limits.");
  m.joint_max = vec3(limits, "joint_max", path, "limits.");
  YAML::Node stance = child(root, "stance", path, "");
  m.stand_joints = vec3(stance, "stand_joints", path, "stance.");
  m.tuck_joints = vec3(stance, "tuck_joints", path, "stance.");
  m.landing_foot_lead = number(stance, "landing_foot_lead", path, "stance.");
  YAML::Node control = child(root, "control", path, "");
  m.control_rate_hz = number(control, "rate_hz", path, "control.");

  require_positive(m.mass, path, "planning.mass");
  for (int i = 0; i < 3; ++i) require_positive(m.inertia[i], path, "planning.inertia");
  require_positive(m.gravity, path, "planning.gravity");
  require_positive(m.mu, path, "planning.friction_mu");
  require_positive(m.l2, path, "geometry.thigh");
  require_positive(m.l3, path, "geometry.shank");
  for (int i = 0; i < 3; ++i) {
    require_positive(m.torque_limit[i], path, "limits.torque");
    if (!(m.joint_min[i] < m.joint_max[i])) fail(path, "limits.joint_min must be < joint_max");
  }
  require_positive(m.joint_speed_limit, path, "limits.joint_speed");
  require_positive(m.control_rate_hz, path, "control.rate_hz");
  return m;
}

std::string default_data_dir() {
  if (const char* env = std::getenv("DLC_DATA_DIR"); env && *env) return env;
  return DLC_DEFAULT_DATA_DIR;
}

std::string default_robot_path() {
  return default_data_dir() + "/robots/mini_cheetah.yaml";
}

}  // namespace dlc
