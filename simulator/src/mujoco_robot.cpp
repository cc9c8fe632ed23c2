#include "dlc_sim/mujoco_robot.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "dlc_sim/terrain_scene.hpp"
#include "dlc_types/legs.hpp"

namespace dlc::sim {
namespace {

int require_id(const mjModel* m, int type, const std::string& name) {
  const int id = mj_name2id(m, type, name.c_str());
  if (id < 0) throw std::runtime_error("simulator model has no '" + name + "'");
  return id;
}

std::array<double, 3> quat_to_rpy(const double* q) {  // MuJoCo quaternion (w, x, y, z)
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  const double roll = std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y));
  const double s = std::clamp(2 * (w * y - z * x), -1.0, 1.0);
  const double pitch = std::asin(s);
  const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
  return {roll, pitch, yaw};
}

}  // namespace

std::mutex& model_loader_mutex() {
  static std::mutex m;
  return m;
}

MujocoRobot::MujocoRobot(const std::string& scene_xml) {
  char error[1000] = "";
  {
    const std::lock_guard<std::mutex> lock(model_loader_mutex());
    m_ = mj_loadXML(scene_xml.c_str(), nullptr, error, sizeof error);
  }
  if (!m_) throw std::runtime_error("cannot load simulator scene " + scene_xml + ": " + error);
  init();
}

MujocoRobot::MujocoRobot(mjModel* model) : m_(model) {
  if (!m_) throw std::runtime_error("no simulator model");
  init();
}

void MujocoRobot::init() {
  try {
    d_ = mj_makeData(m_);
    require_id(m_, mjOBJ_GEOM, "floor");
    trunk_geom_ = require_id(m_, mjOBJ_GEOM, "trunk");
    trunk_body_ = m_->geom_bodyid[trunk_geom_];
    for (int leg = 0; leg < 4; ++leg) {
      foot_geom_[leg] = require_id(m_, mjOBJ_GEOM, std::string(types::leg_name(leg)) + "_foot");
      for (int j = 0; j < 3; ++j) {
        const std::string name =
            std::string(types::leg_name(leg)) + "_" + types::joint_type_name(j);
        const int jid = require_id(m_, mjOBJ_JOINT, name);
        qpos_adr_[3 * leg + j] = m_->jnt_qposadr[jid];
        qvel_adr_[3 * leg + j] = m_->jnt_dofadr[jid];
        const int aid = require_id(m_, mjOBJ_ACTUATOR, name);
        if (aid != 3 * leg + j)
          throw std::runtime_error("actuator order must be FR FL HR HL × abad hip knee");
      }
    }
    quat_sensor_adr_ = m_->sensor_adr[require_id(m_, mjOBJ_SENSOR, "imu_quat")];
    gyro_sensor_adr_ = m_->sensor_adr[require_id(m_, mjOBJ_SENSOR, "imu_gyro")];
    if (const int acc = mj_name2id(m_, mjOBJ_SENSOR, "imu_acc"); acc >= 0)
      accel_sensor_adr_ = m_->sensor_adr[acc];
  } catch (...) {
    if (d_) mj_deleteData(d_);
    mj_deleteModel(m_);
    d_ = nullptr;
    m_ = nullptr;
    throw;
  }
  // Every geom of the world body is terrain; the robot's geoms belong to its leg by body name.
  terrain_geom_.assign(m_->ngeom, 0);
  obstacle_geom_.assign(m_->ngeom, 0);
  geom_leg_.assign(m_->ngeom, -1);
  const std::string obstacle_prefix = "obstacle";
  for (int g = 0; g < m_->ngeom; ++g) {
    const int body = m_->geom_bodyid[g];
    if (body == 0) {
      terrain_geom_[g] = 1;
      const char* name = mj_id2name(m_, mjOBJ_GEOM, g);
      obstacle_geom_[g] = name && std::string(name).rfind(obstacle_prefix, 0) == 0;
      continue;
    }
    const char* body_name = mj_id2name(m_, mjOBJ_BODY, body);
    for (int leg = 0; leg < 4 && body_name; ++leg)
      if (std::string(body_name).rfind(std::string(types::leg_name(leg)) + "_", 0) == 0)
        geom_leg_[g] = leg;
  }
}

MujocoRobot::~MujocoRobot() {
  if (d_) mj_deleteData(d_);
  if (m_) mj_deleteModel(m_);
}

void MujocoRobot::set_state(const std::array<double, 3>& p, const std::array<double, 3>& rpy,
                            const robot::Joints& q) {
  mj_resetData(m_, d_);
  d_->qpos[0] = p[0];
  d_->qpos[1] = p[1];
  d_->qpos[2] = p[2];
  // quaternion from Z-Y-X roll-pitch-yaw
  const double cr = std::cos(rpy[0] / 2), sr = std::sin(rpy[0] / 2);
  const double cp = std::cos(rpy[1] / 2), sp = std::sin(rpy[1] / 2);
  const double cy = std::cos(rpy[2] / 2), sy = std::sin(rpy[2] / 2);
  d_->qpos[3] = cr * cp * cy + sr * sp * sy;
  d_->qpos[4] = sr * cp * cy - cr * sp * sy;
  d_->qpos[5] = cr * sp * cy + sr * cp * sy;
  d_->qpos[6] = cr * cp * sy - sr * sp * cy;
  for (int i = 0; i < robot::kJoints; ++i) d_->qpos[qpos_adr_[i]] = q[i];
  mj_forward(m_, d_);
}

robot::SensorData MujocoRobot::sense() const {
  robot::SensorData s;
  s.time = d_->time;
  for (int i = 0; i < robot::kJoints; ++i) {
    s.q[i] = d_->qpos[qpos_adr_[i]];
    s.qd[i] = d_->qvel[qvel_adr_[i]];
  }
  s.rpy = quat_to_rpy(d_->sensordata + quat_sensor_adr_);
  for (int k = 0; k < 4; ++k) s.quat[k] = d_->sensordata[quat_sensor_adr_ + k];
  for (int k = 0; k < 3; ++k) s.gyro[k] = d_->sensordata[gyro_sensor_adr_ + k];
  if (accel_sensor_adr_ >= 0)
    for (int k = 0; k < 3; ++k) s.accel[k] = d_->sensordata[accel_sensor_adr_ + k];
  for (int i = 0; i < robot::kJoints; ++i) s.tau_est[i] = d_->actuator_force[i];
  return s;
}

void MujocoRobot::forward() {
  mj_forward(m_, d_);
}

robot::Joints MujocoRobot::torque_limit() const {
  robot::Joints limit{};
  for (int i = 0; i < robot::kJoints; ++i)
    limit[i] = std::min(std::abs(m_->actuator_ctrlrange[2 * i]),
                        std::abs(m_->actuator_ctrlrange[2 * i + 1]));
  return limit;
}

void MujocoRobot::apply(const robot::Joints& torque) {
  for (int i = 0; i < robot::kJoints; ++i) d_->ctrl[i] = torque[i];
}

void MujocoRobot::step() {
  mj_step(m_, d_);
}
double MujocoRobot::time() const {
  return d_->time;
}
double MujocoRobot::timestep() const {
  return m_->opt.timestep;
}

BaseState MujocoRobot::base() const {
  BaseState b;
  for (int k = 0; k < 3; ++k) {
    b.pos[k] = d_->qpos[k];
    b.vel[k] = d_->qvel[k];
  }
  b.rpy = quat_to_rpy(d_->qpos + 3);
  return b;
}

CentroidalState MujocoRobot::centroidal() const {
  mj_subtreeVel(m_, d_);  // fills subtree_linvel and subtree_angmom from the current state
  CentroidalState c;
  for (int k = 0; k < 3; ++k) {
    c.com[k] = d_->subtree_com[3 * trunk_body_ + k];
    c.com_vel[k] = d_->subtree_linvel[3 * trunk_body_ + k];
    c.h_ang[k] = d_->subtree_angmom[3 * trunk_body_ + k];
  }
  return c;
}

std::string MujocoRobot::part_of_geom(int geom) const {
  return geom_leg_[geom] < 0 ? "body" : std::string(types::leg_name(geom_leg_[geom])) + " leg";
}

ContactState MujocoRobot::contacts() const {
  ContactState s;
  std::array<bool, 4> foot_down{};
  for (int i = 0; i < d_->ncon; ++i) {
    const mjContact& c = d_->contact[i];
    int world = c.geom1, robot = c.geom2;
    if (!terrain_geom_[world]) std::swap(world, robot);
    if (!terrain_geom_[world] || terrain_geom_[robot]) continue;  // not robot against terrain
    s.robot_on_terrain = true;
    if (robot == trunk_geom_) s.body_on_terrain = true;
    for (int leg = 0; leg < 4; ++leg)
      if (robot == foot_geom_[leg]) foot_down[leg] = true;
    if (obstacle_geom_[world]) {
      const bool body = geom_leg_[robot] < 0;
      if (!s.obstacle_contact()) {
        const char* name = mj_id2name(m_, mjOBJ_GEOM, world);
        s.obstacle = name ? name : "obstacle";
        s.part = part_of_geom(robot);
      }
      (body ? s.obstacle_body : s.obstacle_leg) = true;
    }
  }
  for (const bool down : foot_down) s.feet_on_ground += down;
  return s;
}

int MujocoRobot::feet_on_surface(double ground, double tolerance) const {
  const double surface = ground - kFootRadius;
  int n = 0;
  for (int leg = 0; leg < 4; ++leg)
    for (int i = 0; i < d_->ncon; ++i) {
      const mjContact& c = d_->contact[i];
      const int other = c.geom1 == foot_geom_[leg]   ? c.geom2
                        : c.geom2 == foot_geom_[leg] ? c.geom1
                                                     : -1;
      if (other < 0 || !terrain_geom_[other] || obstacle_geom_[other]) continue;
      // frame[0..2] is the contact normal; the contact point lies midway in the penetration.
      if (std::abs(c.frame[2]) >= std::sqrt(0.5) && std::abs(c.pos[2] - surface) <= tolerance) {
        ++n;
        break;
      }
    }
  return n;
}

}  // namespace dlc::sim
