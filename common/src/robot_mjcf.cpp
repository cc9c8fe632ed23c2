#include "dlc/robot_mjcf.hpp"

#include <cstdio>
#include <sstream>

#include "dlc/kinematics.hpp"
#include "dlc_types/legs.hpp"

namespace dlc {
namespace {

// Shortest text that reads back as the same double (so the generated file is stable).
std::string num(double v) {
  char buf[40];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof buf, "%.*g", precision, v);
    if (std::stod(buf) == v) break;
  }
  std::string s = buf;
  if (s == "-0") s = "0";
  return s;
}

std::string vec(double x, double y, double z) {
  return num(x) + " " + num(y) + " " + num(z);
}

std::string inertial(const LinkInertia& l) {
  const Eigen::Matrix3d& I = l.inertia;
  return "<inertial pos=\"" + vec(l.com.x(), l.com.y(), l.com.z()) + "\" mass=\"" + num(l.mass) +
         "\" fullinertia=\"" + num(I(0, 0)) + " " + num(I(1, 1)) + " " + num(I(2, 2)) + " " +
         num(I(0, 1)) + " " + num(I(0, 2)) + " " + num(I(1, 2)) + "\"/>";
}

}  // namespace

std::string robot_mjcf(const RobotModel& m) {
  const double stand_height = -(m.hip_location(FR) + foot_position(m, FR, m.stand_joints)).z();
  std::ostringstream x;
  x << "<!-- " << m.name << " for the DLC simulator. GENERATED from library_data/robots/" << m.name
    << ".yaml by `dlc_model mjcf`: edit that file, not this one (a test fails when they differ).\n"
       "     Body x forward, y left, z up; legs FR, FL, HR, HL; joints abad (about x), hip and "
       "knee\n"
       "     (about -y); q = 0 hangs the leg straight down. The trunk body's origin is the robot\n"
       "     file's trunk origin; the feet are spheres centred on the kinematic foot point, so\n"
       "     scenes put the floor one foot radius below z = 0. Inertials are the published links\n"
       "     with the rotors they carry ("
    << num(m.mass)
    << " kg in all); the rotors' spin is the joints' armature\n"
       "     (spin inertia x gear ratio^2). Joint ranges are the planning ranges, unlimited. -->\n";
  x << "<mujoco model=\"" << m.name << "\">\n";
  x << "  <compiler angle=\"radian\" autolimits=\"true\"/>\n";
  x << "  <default>\n";
  x << "    <joint damping=\"0.01\" frictionloss=\"0.0\"/>\n";
  x << "    <geom contype=\"1\" conaffinity=\"0\" condim=\"3\" friction=\"0.8 0.02 0.01\" "
       "rgba=\"0.25 0.27 0.32 1\"/>\n";
  x << "    <motor ctrllimited=\"true\"/>\n";
  x << "  </default>\n";
  x << "  <worldbody>\n";
  const Eigen::Vector3d half = 0.5 * m.body_box;
  x << "    <body name=\"trunk\" pos=\"0 0 " << num(stand_height) << "\">\n";
  x << "      <freejoint name=\"root\"/>\n";
  x << "      " << inertial(m.link(LinkKind::trunk, 0)) << "\n";
  x << "      <geom name=\"trunk\" type=\"box\" size=\"" << vec(half.x(), half.y(), half.z())
    << "\" rgba=\"0.75 0.1 0.1 1\"/>\n";
  x << "      <site name=\"imu\" pos=\"0 0 0\"/>\n";
  for (int leg = 0; leg < kLegs; ++leg) {
    const std::string name = types::leg_name(leg);
    const double s = side_sign(leg);
    const Eigen::Vector3d hip = m.hip_location(leg);
    auto joint = [&](int j, const char* axis) {
      return "<joint name=\"" + name + "_" + types::joint_type_name(j) + "\" axis=\"" + axis +
             "\" range=\"" + num(m.joint_min[j]) + " " + num(m.joint_max[j]) +
             "\" limited=\"false\" armature=\"" + num(m.armature(j)) + "\"/>";
    };
    x << "      <body name=\"" << name << "_abad\" pos=\"" << vec(hip.x(), hip.y(), hip.z())
      << "\">\n";
    x << "        " << joint(0, "1 0 0") << "\n";
    x << "        " << inertial(m.link(LinkKind::abad, leg)) << "\n";
    x << "        <geom type=\"cylinder\" fromto=\"-0.03 " << num(s * 0.036) << " 0 0.03 "
      << num(s * 0.036) << " 0\" size=\"0.035\" rgba=\"0.2 0.2 0.2 1\"/>\n";
    x << "        <body name=\"" << name << "_hip\" pos=\"" << vec(0, s * m.l1, 0) << "\">\n";
    x << "          " << joint(1, "0 -1 0") << "\n";
    x << "          " << inertial(m.link(LinkKind::thigh, leg)) << "\n";
    x << "          <geom type=\"capsule\" fromto=\"0 0 0 0 0 " << num(-m.l2) << "\" size=\""
      << num(m.thigh_radius) << "\"/>\n";
    x << "          <body name=\"" << name << "_knee\" pos=\"" << vec(0, s * m.l4, -m.l2)
      << "\">\n";
    x << "            " << joint(2, "0 -1 0") << "\n";
    x << "            " << inertial(m.link(LinkKind::shank, leg)) << "\n";
    x << "            <geom type=\"capsule\" fromto=\"0 0 0 0 0 " << num(-(m.l3 - m.foot_radius))
      << "\" size=\"" << num(m.shank_radius) << "\" rgba=\"0.6 0.6 0.6 1\"/>\n";
    x << "            <geom name=\"" << name << "_foot\" type=\"sphere\" pos=\"0 0 " << num(-m.l3)
      << "\" size=\"" << num(m.foot_radius) << "\" rgba=\"0.1 0.1 0.1 1\"/>\n";
    x << "          </body>\n        </body>\n      </body>\n";
  }
  x << "    </body>\n  </worldbody>\n  <actuator>\n";
  for (int leg = 0; leg < kLegs; ++leg)
    for (int j = 0; j < 3; ++j) {
      const std::string n = std::string(types::leg_name(leg)) + "_" + types::joint_type_name(j);
      x << "    <motor name=\"" << n << "\" joint=\"" << n << "\" ctrlrange=\""
        << num(-m.torque_limit[j]) << " " << num(m.torque_limit[j]) << "\"/>\n";
    }
  x << "  </actuator>\n  <sensor>\n";
  x << "    <framequat name=\"imu_quat\" objtype=\"site\" objname=\"imu\"/>\n";
  x << "    <gyro name=\"imu_gyro\" site=\"imu\"/>\n";
  // The IMU's accelerometer: the specific force in the site frame (+g up at rest).
  x << "    <accelerometer name=\"imu_acc\" site=\"imu\"/>\n";
  x << "  </sensor>\n</mujoco>\n";
  return x.str();
}

}  // namespace dlc
