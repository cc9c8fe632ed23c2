#include "dlc/robot_model.hpp"

#include <yaml-cpp/yaml.h>

#include <Eigen/Eigenvalues>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>

#include "dlc/file_io.hpp"
#include "dlc/motion.hpp"
#include "dlc_cli/data_dir.hpp"
#include "dlc_types/legs.hpp"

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

const char* to_string(LinkKind k) {
  switch (k) {
    case LinkKind::trunk:
      return "trunk";
    case LinkKind::abad:
      return "abad";
    case LinkKind::thigh:
      return "thigh";
    case LinkKind::shank:
      return "shank";
  }
  return "?";
}

LinkInertia mirror_y(const LinkInertia& link) {
  LinkInertia out = link;
  out.com.y() = -link.com.y();
  const Eigen::Matrix3d M = Eigen::Vector3d(1.0, -1.0, 1.0).asDiagonal();
  out.inertia = M * link.inertia * M;
  return out;
}

LinkInertia combine(const LinkInertia& a, const LinkInertia& b) {
  LinkInertia out;
  out.mass = a.mass + b.mass;
  out.com = (a.mass * a.com + b.mass * b.com) / out.mass;
  // Parallel axis: I_c = I + m (|d|² 1 − d dᵀ) for each body's offset d from the new CoM.
  auto shifted = [&](const LinkInertia& l) {
    const Eigen::Vector3d d = l.com - out.com;
    return Eigen::Matrix3d(
        l.inertia + l.mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose()));
  };
  out.inertia = shifted(a) + shifted(b);
  return out;
}

Eigen::Vector3d RobotModel::hip_location(int leg) const {
  return {is_front(leg) ? hip_offset.x() : -hip_offset.x(), side_sign(leg) * hip_offset.y(),
          hip_offset.z()};
}

const LinkInertia& RobotModel::link(LinkKind kind, int leg) const {
  const int k = static_cast<int>(kind);
  if (kind == LinkKind::trunk || side_sign(leg) > 0) return links[k];
  return links_right[k];
}

double RobotModel::armature(int joint) const {
  return rotor_spin_inertia * rotors[joint].gear_ratio * rotors[joint].gear_ratio;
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
  put(gravity);
  put(mu);
  put(min_joint_height);
  put3(hip_offset);
  put(l1);
  put(l2);
  put(l3);
  put(l4);
  put3(body_box);
  put(foot_radius);
  put(thigh_radius);
  put(shank_radius);
  for (const LinkInertia& l : published) {
    put(l.mass);
    put3(l.com);
    for (int i = 0; i < 9; ++i) put(l.inertia(i));
  }
  put(rotor_mass);
  put(rotor_spin_inertia);
  put(rotor_transverse_inertia);
  for (const RotorSpec& r : rotors) {
    put(static_cast<int>(r.carrier));
    put3(r.location);
    put(r.axis);
    put(r.gear_ratio);
  }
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

namespace {

LinkInertia load_link(const YAML::Node& links, const std::string& key, const std::string& path) {
  const std::string where = "links." + key + ".";
  YAML::Node node = child(links, key, path, "links.");
  LinkInertia l;
  l.mass = number(node, "mass", path, where);
  require_positive(l.mass, path, where + "mass");
  l.com = vec3(node, "com", path, where);
  YAML::Node in = child(node, "inertia", path, where);
  if (!in.IsSequence() || in.size() != 6)
    fail(path, "key '" + where + "inertia' must be [Ixx, Iyy, Izz, Ixy, Ixz, Iyz]");
  double v[6];
  for (int i = 0; i < 6; ++i) {
    try {
      v[i] = in[i].as<double>();
    } catch (const YAML::Exception&) {
      fail(path, "key '" + where + "inertia' has a non-numeric element");
    }
    if (!std::isfinite(v[i])) fail(path, "key '" + where + "inertia' has a non-finite element");
  }
  l.inertia << v[0], v[3], v[4], v[3], v[1], v[5], v[4], v[5], v[2];
  // A rigid body's tensor is positive definite and its principal moments obey the triangle
  // inequality (each at most the sum of the other two).
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(l.inertia).eigenvalues();
  if (!(p.minCoeff() > 0)) fail(path, "key '" + where + "inertia' is not positive definite");
  if (p[2] > p[0] + p[1] + 1e-12)
    fail(path, "key '" + where + "inertia' breaks the triangle inequality of principal moments");
  return l;
}

LinkKind link_kind(const std::string& name, const std::string& path, const std::string& key) {
  for (int k = 0; k < kLinkKinds; ++k)
    if (name == to_string(static_cast<LinkKind>(k))) return static_cast<LinkKind>(k);
  fail(path, "key '" + key + "' names no link: '" + name + "' (trunk, abad, thigh, shank)");
}

}  // namespace

RobotModel load_robot_model(const std::string& path) {
  const YAML::Node root = load_yaml_file(path, "robot model");
  RobotModel m;
  YAML::Node name = child(root, "name", path, "");
  m.name = name.as<std::string>();
  YAML::Node planning = child(root, "planning", path, "");
  if (planning["mass"] || planning["inertia"])
    fail(path,
         "keys 'planning.mass' and 'planning.inertia' are no longer read: the mass is the "
         "sum of 'links' and 'rotors', the inertia the standing robot's composite");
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
  m.foot_radius = number(geo, "foot_radius", path, "geometry.");
  m.thigh_radius = number(geo, "thigh_radius", path, "geometry.");
  m.shank_radius = number(geo, "shank_radius", path, "geometry.");
  YAML::Node links = child(root, "links", path, "");
  for (int k = 0; k < kLinkKinds; ++k)
    m.published[k] = load_link(links, to_string(static_cast<LinkKind>(k)), path);
  YAML::Node rotors = child(root, "rotors", path, "");
  m.rotor_mass = number(rotors, "mass", path, "rotors.");
  m.rotor_spin_inertia = number(rotors, "spin_inertia", path, "rotors.");
  m.rotor_transverse_inertia = number(rotors, "transverse_inertia", path, "rotors.");
  require_positive(m.rotor_mass, path, "rotors.mass");
  require_positive(m.rotor_spin_inertia, path, "rotors.spin_inertia");
  require_positive(m.rotor_transverse_inertia, path, "rotors.transverse_inertia");
  for (int j = 0; j < 3; ++j) {
    const std::string where = std::string("rotors.") + types::joint_type_name(j) + ".";
    YAML::Node r = child(rotors, types::joint_type_name(j), path, "rotors.");
    RotorSpec& spec = m.rotors[j];
    spec.carrier =
        link_kind(child(r, "carrier", path, where).as<std::string>(), path, where + "carrier");
    spec.location = vec3(r, "location", path, where);
    const std::string axis = child(r, "axis", path, where).as<std::string>();
    if (axis != "x" && axis != "y" && axis != "z")
      fail(path, "key '" + where + "axis' must be x, y or z");
    spec.axis = axis[0] - 'x';
    spec.gear_ratio = number(r, "gear_ratio", path, where);
    require_positive(spec.gear_ratio, path, where + "gear_ratio");
  }
  // The dynamic links: each published link with the rotors it carries. The trunk carries the
  // four abad rotors (x mirrored for the hind legs, y for the right legs), so it stays centred.
  m.links = m.published;
  for (const RotorSpec& r : m.rotors) {
    LinkInertia rotor;
    rotor.mass = m.rotor_mass;
    rotor.inertia = Eigen::Matrix3d::Identity() * m.rotor_transverse_inertia;
    rotor.inertia(r.axis, r.axis) = m.rotor_spin_inertia;
    LinkInertia& carrier = m.links[static_cast<int>(r.carrier)];
    if (r.carrier == LinkKind::trunk) {
      for (double sx : {1.0, -1.0})
        for (double sy : {1.0, -1.0}) {
          rotor.com = Eigen::Vector3d(sx * r.location.x(), sy * r.location.y(), r.location.z());
          carrier = combine(carrier, rotor);
        }
    } else {
      rotor.com = r.location;
      carrier = combine(carrier, rotor);
    }
  }
  m.mass = m.links[0].mass + kLegs * (m.links[1].mass + m.links[2].mass + m.links[3].mass);
  for (int k = 0; k < kLinkKinds; ++k) m.links_right[k] = mirror_y(m.links[k]);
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

  require_positive(m.gravity, path, "planning.gravity");
  require_positive(m.mu, path, "planning.friction_mu");
  require_positive(m.l2, path, "geometry.thigh");
  require_positive(m.l3, path, "geometry.shank");
  require_positive(m.foot_radius, path, "geometry.foot_radius");
  require_positive(m.thigh_radius, path, "geometry.thigh_radius");
  require_positive(m.shank_radius, path, "geometry.shank_radius");
  for (int i = 0; i < 3; ++i) {
    require_positive(m.torque_limit[i], path, "limits.torque");
    if (!(m.joint_min[i] < m.joint_max[i])) fail(path, "limits.joint_min must be < joint_max");
  }
  require_positive(m.joint_speed_limit, path, "limits.joint_speed");
  require_positive(m.control_rate_hz, path, "control.rate_hz");
  return m;
}

std::string default_data_dir() {
  return cli::default_data_dir();
}

std::string robot_description_path(const std::string& data_dir, const std::string& robot) {
  return data_dir + "/robots/" + robot + ".yaml";
}

std::string default_robot_path() {
  const std::string dir = default_data_dir();
  return robot_description_path(dir, MotionCatalogue::load(dir + "/motions.yaml").robot());
}

}  // namespace dlc
