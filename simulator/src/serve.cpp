#include "dlc_sim/serve.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <random>
#include <stdexcept>

#include "dlc_cli/atomic_file.hpp"
#include "dlc_sim/jump_run.hpp"

namespace dlc::sim {
namespace {

namespace ll = robot::lowlevel;

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void on_stop_signal(int sig) {
  g_stop_signal = sig;
}

void install_stop_signals() {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: poll() returns at once with EINTR
  sigaction(SIGTERM, &sa, nullptr);
  sigaction(SIGINT, &sa, nullptr);
}

double wall_now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Lowest point of the robot's geoms (world z) in the current mjData (after mj_forward).
double robot_lowest_z(const mjModel* m, const mjData* d) {
  double lowest = 1e9;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;    // terrain
    const double* R = d->geom_xmat + 9 * g;  // row-major: R[6..8] is the world z row
    const double* s = m->geom_size + 3 * g;
    const double z = d->geom_xpos[3 * g + 2];
    double reach = 0;
    switch (m->geom_type[g]) {
      case mjGEOM_SPHERE:
        reach = s[0];
        break;
      case mjGEOM_CAPSULE:
      case mjGEOM_CYLINDER:  // conservative: the radius in any direction
        reach = s[0] + s[1] * std::abs(R[8]);
        break;
      case mjGEOM_BOX:
        reach = s[0] * std::abs(R[6]) + s[1] * std::abs(R[7]) + s[2] * std::abs(R[8]);
        break;
      default:
        reach = m->geom_rbound[g];
    }
    lowest = std::min(lowest, z - reach);
  }
  return lowest;
}

// Small rotation by the vector v (rad) applied in the body frame: q ⊗ exp(v/2).
std::array<double, 4> rotate_body(const std::array<double, 4>& q, const std::array<double, 3>& v) {
  const double a = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
  std::array<double, 4> r{1, 0, 0, 0};
  if (a > 0) {
    const double s = std::sin(a / 2) / a;
    r = {std::cos(a / 2), v[0] * s, v[1] * s, v[2] * s};
  }
  return {q[0] * r[0] - q[1] * r[1] - q[2] * r[2] - q[3] * r[3],
          q[0] * r[1] + q[1] * r[0] + q[2] * r[3] - q[3] * r[2],
          q[0] * r[2] - q[1] * r[3] + q[2] * r[0] + q[3] * r[1],
          q[0] * r[3] + q[1] * r[2] - q[2] * r[1] + q[3] * r[0]};
}

std::array<double, 3> quat_rpy(const std::array<double, 4>& q) {
  const double w = q[0], x = q[1], y = q[2], z = q[3];
  return {std::atan2(2 * (w * x + y * z), 1 - 2 * (x * x + y * y)),
          std::asin(std::clamp(2 * (w * y - z * x), -1.0, 1.0)),
          std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z))};
}

}  // namespace

struct ServedRobot::Rng {
  explicit Rng(std::uint64_t seed) : engine(seed) {}
  std::mt19937_64 engine;
  std::normal_distribution<double> normal{0.0, 1.0};
  double operator()(double sigma) { return sigma > 0 ? sigma * normal(engine) : 0.0; }
};

robot::Joints lying_joints() {
  // The legs folded (knees at the planning range's end). Dropped from there with the motors
  // damping, the robot comes to rest on its belly, the abad joints turned by the legs' weight and
  // the knees folded further.
  const std::array<double, 3> leg{0.0, -1.4, 2.7};
  robot::Joints q{};
  for (int i = 0; i < robot::kJoints; ++i) q[i] = leg[i % 3];
  return q;
}

ServedRobot::ServedRobot(const ServeOptions& options)
    : opt_(options),
      sim_(std::make_unique<MujocoRobot>(options.scene.empty() ? default_scene_path()
                                                               : options.scene)),
      motor_(sim_->torque_limit()),
      rng_(std::make_shared<Rng>(options.seed)) {
  const double ts = sim_->timestep();
  steps_per_tick_ = static_cast<int>(std::lround(robot::kControlPeriod / ts));
  if (steps_per_tick_ < 1 || std::abs(steps_per_tick_ * ts - robot::kControlPeriod) > 1e-9)
    throw std::runtime_error("the scene's timestep (" + std::to_string(ts) +
                             " s) must divide the control period (0.002 s)");
  // Lying down: trunk level and its lowest point 2 mm above the floor, then passive (the motors'
  // damping) until it rests; the clock starts at 0 after that.
  const robot::Joints q = lying_joints();
  sim_->set_state({0, 0, 0.5}, {0, 0, 0}, q);
  const int floor = mj_name2id(sim_->model(), mjOBJ_GEOM, "floor");
  const double floor_z = sim_->data()->geom_xpos[3 * floor + 2];
  const double drop = robot_lowest_z(sim_->model(), sim_->data()) - (floor_z + 0.002);
  sim_->set_state({0, 0, 0.5 - drop}, {0, 0, 0}, q);
  for (double t = 0; t < opt_.settle_time; t += ts) {
    const robot::SensorData s = sim_->sense();
    sim_->apply(robot::fallback_torque(s.qd, motor_.torque_limit()));
    sim_->step();
  }
  sim_->data()->time = 0;
  // The sensors are measured at every physics step, so a latency is whole physics steps (1 ms
  // on the shipped scene), not whole control periods.
  latency_steps_ = static_cast<std::size_t>(std::ceil(opt_.sensor_latency / ts - 1e-9));
  history_.assign(latency_steps_ + 1, measure_now());
}

robot::SensorData ServedRobot::measure() {
  sim_->forward();  // the IMU of this instant
  robot::SensorData s = sim_->sense();
  const SensorNoise& n = opt_.noise;
  if (!n.any()) return s;
  Rng& rng = *rng_;
  for (int i = 0; i < robot::kJoints; ++i) {
    s.q[i] += rng(n.encoder_q);
    s.qd[i] += rng(n.encoder_qd);
  }
  for (int k = 0; k < 3; ++k) {
    s.gyro[k] += rng(n.gyro);
    s.accel[k] += rng(n.accel);
  }
  if (n.attitude > 0) {
    s.quat = rotate_body(s.quat, {rng(n.attitude), rng(n.attitude), rng(n.attitude)});
    s.rpy = quat_rpy(s.quat);
  }
  return s;
}

void ServedRobot::command(const robot::MotorCommand& c) {
  motor_.command(c, sim_->time());
  // How the robot stood when its program last drove it: a real-time run goes on after the
  // program stopped, and the motors' damping then lowers the robot to the floor.
  last_command_ = {sim_->time(), truth_.standing(sim_->base(), sim_->contacts()), sim_->base()};
  has_command_ = true;
}

void ServedRobot::advance() {
  for (int k = 0; k < steps_per_tick_; ++k) {
    const double t = sim_->time();
    const bool active = motor_.active(t);
    if (was_active_ && !active) ++timeouts_;
    was_active_ = active;
    const robot::SensorData s = sim_->sense();  // the motor boards' own encoders: no noise
    sim_->apply(motor_.torque(t, s.q, s.qd));
    sim_->step();
    ++steps_;
    truth_.update(sim_->time(), sim_->base(), sim_->contacts());
    // Without latency only the control tick's last step is ever delivered.
    if (latency_steps_ > 0 || k + 1 == steps_per_tick_)
      history_[steps_ % history_.size()] = measure_now();
  }
  ++ticks_;
}

robot::SensorData ServedRobot::sample() const {
  // The ring holds the samples of the last latency_steps + 1 physics steps; the oldest of them
  // is the one due now (before that many steps have passed, the resting start).
  return history_[(steps_ + 1) % history_.size()].data;
}

BaseState ServedRobot::sample_truth() const {
  return history_[(steps_ + 1) % history_.size()].truth;
}

ServedRobot::Measured ServedRobot::measure_now() {
  Measured m;
  m.data = measure();  // runs mj_forward: the base below is of the same instant
  m.truth = sim_->base();
  return m;
}

nlohmann::ordered_json ServedRobot::truth_json() const {
  nlohmann::ordered_json j = truth_.to_json(sim_->time(), sim_->base(), sim_->contacts());
  j["at_last_command"] = has_command_ ? nlohmann::ordered_json{{"t", last_command_.t},
                                                               {"standing", last_command_.standing},
                                                               {"base_pos", last_command_.base.pos},
                                                               {"base_rpy", last_command_.base.rpy}}
                                      : nlohmann::ordered_json(nullptr);
  return j;
}

namespace {

// The UDP socket serve() listens on, or why it could not open it.
struct ServeSocket {
  int fd = -1;
  unsigned port = 0;  // the one bound (the system's choice for port 0)
  int rc = 0;         // exit code when fd < 0 (message on err)
};

// Opens and binds the socket to opt.bind:opt.port.
ServeSocket open_socket(const ServeOptions& opt, std::ostream& err) {
  ServeSocket sock;
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) {
    err << "dlc_sim: cannot open a UDP socket: " << std::strerror(errno) << "\n";
    sock.rc = 1;
    return sock;
  }
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(opt.port);
  if (::inet_pton(AF_INET, opt.bind.c_str(), &addr.sin_addr) != 1) {
    ::close(fd);
    err << "dlc_sim: --bind " << opt.bind << ": not an IPv4 address\n";
    sock.rc = 2;
    return sock;
  }
  if (::bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) != 0) {
    err << "dlc_sim: cannot listen on " << opt.bind << ":" << opt.port << ": "
        << std::strerror(errno) << "\n";
    ::close(fd);
    sock.rc = 1;
    return sock;
  }
  socklen_t len = sizeof addr;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&addr), &len);
  sock.fd = fd;
  sock.port = ntohs(addr.sin_port);
  return sock;
}

// The first lines of the output: where it listens and how the robot lies.
void print_start(std::ostream& out, const ServeOptions& opt, unsigned port,
                 const BaseState& start) {
  char line[256];
  std::snprintf(line, sizeof line, "dlc_sim serve: listening on %s:%u (%s), seed %llu\n",
                opt.bind.c_str(), port, opt.lockstep ? "lock-step" : "real time",
                static_cast<unsigned long long>(opt.seed));
  out << line;
  std::snprintf(line, sizeof line,
                "robot            lying on the floor, trunk at z = %.3f m, motors damping\n",
                start.pos[2]);
  out << line << std::flush;
}

// Counters of the timing summary.
struct ServeCounts {
  ll::Counters counters;
  std::uint64_t sent = 0, send_errors = 0, hellos = 0, commands = 0, late = 0, unexpected = 0;
  std::uint64_t ticks_without_command = 0, overruns = 0;
  double first_command_t = -1, last_command_t = -1, first_command_wall = 0, last_command_wall = 0;
};

// The robot on the socket until a stop: the client's address, the sequence numbers and the
// clock of the real-time ticks.
class ServeSession {
 public:
  ServeSession(const ServeOptions& opt, ServedRobot& robot, int fd, std::ostream& err)
      : opt_(opt), robot_(robot), fd_(fd), err_(err) {}

  // Serves until a signal, exit_after_idle or an error; returns the exit code (0, or 1 on a
  // socket error).
  int run();
  const ServeCounts& counts() const { return c_; }
  const std::string& stop_reason() const { return stop_reason_; }  // empty: an error
  double wall_start() const { return wall_start_; }

 private:
  void send_sample(const sockaddr_in& to);
  bool drain();
  void on_hello(const sockaddr_in& from);
  void on_command(const ll::Message& m, const sockaddr_in& from);
  void tick(double now);
  bool wait_for_datagrams(double now, int* rc);

  const ServeOptions& opt_;
  ServedRobot& robot_;
  int fd_;
  std::ostream& err_;
  ServeCounts c_;
  std::uint32_t tx_seq_ = 0, last_sent_seq_ = 0, last_command_seq_ = 0;
  bool have_client_ = false, have_command_ = false, command_this_tick_ = false;
  sockaddr_in client_{};
  const double wall_start_ = wall_now();
  double last_activity_ = wall_start_;  // the last command (or the start)
  double next_tick_ = wall_start_ + robot::kControlPeriod;
  std::string stop_reason_;
};

void ServeSession::send_sample(const sockaddr_in& to) {
  ll::SensorsMessage m;
  m.ack = last_command_seq_;
  m.flags =
      (robot_.motors_damping() ? ll::kFlagDamping : 0u) | (opt_.lockstep ? ll::kFlagLockstep : 0u);
  m.tick = robot_.ticks();
  m.data = robot_.sample();
  ll::Buffer buf;
  // The ground truth of the sample's instant goes first, so that it is there when the sample is
  // read.
  ll::TruthMessage truth;
  truth.seq = ++tx_seq_;
  truth.tick = m.tick;
  truth.time = m.data.time;
  const BaseState b = robot_.sample_truth();
  truth.pos = b.pos;
  truth.vel = b.vel;
  truth.rpy = b.rpy;
  const std::size_t tn = ll::encode_truth(truth, &buf);
  if (::sendto(fd_, buf.data(), tn, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) !=
      static_cast<ssize_t>(tn))
    ++c_.send_errors;
  m.seq = ++tx_seq_;
  const std::size_t n = ll::encode_sensors(m, &buf);
  if (::sendto(fd_, buf.data(), n, 0, reinterpret_cast<const sockaddr*>(&to), sizeof to) ==
      static_cast<ssize_t>(n)) {
    ++c_.sent;
    last_sent_seq_ = m.seq;
  } else {
    ++c_.send_errors;
  }
}

// Handles every datagram queued; false when receiving fails (message on err).
bool ServeSession::drain() {
  for (;;) {
    std::uint8_t buf[ll::kMaxDatagramSize + 1];
    sockaddr_in from{};
    socklen_t from_len = sizeof from;
    const ssize_t n = ::recvfrom(fd_, buf, sizeof buf, MSG_DONTWAIT,
                                 reinterpret_cast<sockaddr*>(&from), &from_len);
    if (n < 0) {
      if (errno == EINTR) continue;
      if (errno == EAGAIN || errno == EWOULDBLOCK || errno == ECONNREFUSED) return true;
      err_ << "dlc_sim: receive failed: " << std::strerror(errno) << "\n";
      return false;
    }
    ll::Message m;
    if (c_.counters.decode_counted(buf, static_cast<std::size_t>(n), &m) != ll::DecodeError::ok)
      continue;
    if (m.type == ll::MessageType::hello)
      on_hello(from);
    else if (m.type == ll::MessageType::command)
      on_command(m, from);
    else
      ++c_.unexpected;
  }
}

void ServeSession::on_hello(const sockaddr_in& from) {
  ++c_.hellos;
  // A hello makes its sender the client unless another one drives the motors (a command within
  // the watchdog's 50 ms): a restarted program finds the robot again, a second program cannot
  // take over a driven robot.
  if (!have_client_ || robot_.motors_damping()) {
    client_ = from;
    have_client_ = true;
  }
  if (opt_.lockstep) send_sample(from);  // the current instant again, no step
}

// In lock-step a command advances the robot one period.
void ServeSession::on_command(const ll::Message& m, const sockaddr_in& from) {
  client_ = from;
  have_client_ = true;
  ++c_.commands;
  if (have_command_ && m.command.ack != last_sent_seq_) ++c_.late;
  have_command_ = command_this_tick_ = true;
  last_command_seq_ = m.seq;
  last_activity_ = c_.last_command_wall = wall_now();
  if (c_.first_command_t < 0) {
    c_.first_command_t = robot_.time();
    c_.first_command_wall = c_.last_command_wall;
  }
  c_.last_command_t = robot_.time();
  robot_.command(m.command.command);
  if (opt_.lockstep) {
    robot_.advance();
    send_sample(client_);
  }
}

// A control period in real time, its sample to the client.
void ServeSession::tick(double now) {
  // A tick without a command while the client drives the motors (not after it stopped).
  if (have_command_ && !command_this_tick_ && !robot_.motors_damping()) ++c_.ticks_without_command;
  command_this_tick_ = false;
  robot_.advance();
  if (have_client_) send_sample(client_);
  next_tick_ += robot::kControlPeriod;
  if (now - next_tick_ > 0.1) {  // fell behind by 50 ticks: the computer was busy
    ++c_.overruns;
    next_tick_ = now + robot::kControlPeriod;
  }
}

// Waits for a datagram, the next tick (real time) or at most 50 ms (signals, idle) and handles
// what came; false on a socket error (*rc = 1).
bool ServeSession::wait_for_datagrams(double now, int* rc) {
  double wait = opt_.lockstep ? 0.05 : next_tick_ - now;
  if (opt_.exit_after_idle > 0)
    wait = std::min(wait, std::max(0.0, last_activity_ + opt_.exit_after_idle - now));
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(wait);
  ts.tv_nsec = static_cast<long>((wait - static_cast<double>(ts.tv_sec)) * 1e9);
  pollfd p{fd_, POLLIN, 0};
  const int ready = ::ppoll(&p, 1, &ts, nullptr);
  if (ready < 0 && errno != EINTR) {
    err_ << "dlc_sim: poll failed: " << std::strerror(errno) << "\n";
    *rc = 1;
    return false;
  }
  if (ready > 0 && !drain()) {
    *rc = 1;
    return false;
  }
  return true;
}

int ServeSession::run() {
  int rc = 0;
  for (;;) {
    if (g_stop_signal) {
      stop_reason_ = g_stop_signal == SIGINT ? "SIGINT" : "SIGTERM";
      break;
    }
    const double now = wall_now();
    if (opt_.exit_after_idle > 0 && now - last_activity_ >= opt_.exit_after_idle) {
      char why[64];
      std::snprintf(why, sizeof why, "%g s without a command", opt_.exit_after_idle);
      stop_reason_ = why;
      break;
    }
    if (!opt_.lockstep && now >= next_tick_) {
      tick(now);
      continue;
    }
    if (!wait_for_datagrams(now, &rc)) break;
  }
  return rc;
}

// Simulated over wall-clock time while the client sent commands (the whole run without any).
double real_time_factor(const ServedRobot& robot, const ServeCounts& c, double wall) {
  const double driven_wall = c.last_command_wall - c.first_command_wall;
  return c.commands >= 2 && driven_wall > 0 ? (c.last_command_t - c.first_command_t) / driven_wall
         : wall > 0                         ? robot.time() / wall
                                            : 0.0;
}

// truth.json's "timing".
nlohmann::ordered_json timing_json(const ServeOptions& opt, const ServedRobot& robot,
                                   const ServeSession& session, double wall, double rtf) {
  const ServeCounts& c = session.counts();
  nlohmann::ordered_json timing;
  timing["mode"] = opt.lockstep ? "lockstep" : "realtime";
  timing["seed"] = opt.seed;
  timing["stopped_by"] = session.stop_reason().empty() ? "error" : session.stop_reason();
  timing["sim_time_s"] = robot.time();
  timing["wall_time_s"] = wall;
  timing["real_time_factor"] = rtf;
  timing["physics_steps"] = robot.physics_steps();
  timing["control_ticks"] = robot.ticks();
  timing["sensors_sent"] = c.sent;
  timing["send_errors"] = c.send_errors;
  timing["sensor_latency_s"] = opt.sensor_latency;
  timing["hellos"] = c.hellos;
  timing["commands_received"] = c.commands;
  timing["commands_late"] = c.late;
  timing["ticks_without_command"] = c.ticks_without_command;
  timing["watchdog_timeouts"] = robot.watchdog_timeouts();
  timing["overruns"] = c.overruns;
  timing["datagrams_received"] = c.counters.received;
  timing["malformed_datagrams"] = c.counters.malformed;
  nlohmann::ordered_json reasons = nlohmann::ordered_json::object();
  for (int e = 1; e < ll::kDecodeErrorCount; ++e)
    if (c.counters.by_error[e] > 0)
      reasons[ll::to_string(static_cast<ll::DecodeError>(e))] = c.counters.by_error[e];
  timing["malformed_by_reason"] = reasons;
  timing["unexpected_datagrams"] = c.unexpected;
  timing["first_command_t"] = c.first_command_t;
  timing["last_command_t"] = c.last_command_t;
  return timing;
}

// truth.json's "sensor_noise".
nlohmann::ordered_json noise_json(const SensorNoise& n) {
  nlohmann::ordered_json noise;
  noise["gyro"] = n.gyro;
  noise["attitude"] = n.attitude;
  noise["accel"] = n.accel;
  noise["encoder_q"] = n.encoder_q;
  noise["encoder_qd"] = n.encoder_qd;
  return noise;
}

// The summary printed at the end, from truth.json's contents j written to path.
void print_summary(std::ostream& out, const ServedRobot& robot, const ServeSession& session,
                   double rtf, const nlohmann::ordered_json& j, const std::string& path) {
  const ServeCounts& c = session.counts();
  char line[256];
  std::snprintf(line, sizeof line, "stopped          %s\n",
                session.stop_reason().empty() ? "error" : session.stop_reason().c_str());
  out << line;
  std::snprintf(line, sizeof line,
                "sim time         %.3f s, %llu control ticks, %llu physics steps (%.2f x real "
                "time)\n",
                robot.time(), static_cast<unsigned long long>(robot.ticks()),
                static_cast<unsigned long long>(robot.physics_steps()), rtf);
  out << line;
  std::snprintf(line, sizeof line,
                "commands         %llu received, %llu late, %llu ticks without one, %llu "
                "watchdog timeouts\n",
                static_cast<unsigned long long>(c.commands),
                static_cast<unsigned long long>(c.late),
                static_cast<unsigned long long>(c.ticks_without_command),
                static_cast<unsigned long long>(robot.watchdog_timeouts()));
  out << line;
  std::snprintf(line, sizeof line,
                "datagrams        %llu sensors sent, %llu hellos, %llu malformed\n",
                static_cast<unsigned long long>(c.sent), static_cast<unsigned long long>(c.hellos),
                static_cast<unsigned long long>(c.counters.malformed));
  out << line;
  const auto& final_state = j.at("final");
  std::snprintf(line, sizeof line, "final            %s, trunk at z = %.3f m, %zu touchdown(s)\n",
                final_state.at("standing").get<bool>() ? "standing" : "not standing",
                final_state.at("base_pos").at(2).get<double>(), j.at("touchdowns").size());
  out << line;
  out << "truth            " << path << "\n" << std::flush;
}

}  // namespace

int serve(const ServeOptions& opt, std::ostream& out, std::ostream& err) {
  ServedRobot robot(opt);
  const ServeSocket sock = open_socket(opt, err);
  if (sock.fd < 0) return sock.rc;
  install_stop_signals();
  print_start(out, opt, sock.port, robot.sim().base());

  ServeSession session(opt, robot, sock.fd, err);
  const int rc = session.run();
  ::close(sock.fd);
  const double wall = wall_now() - session.wall_start();
  robot.finish();

  nlohmann::ordered_json j = robot.truth_json();
  const double rtf = real_time_factor(robot, session.counts(), wall);
  j["timing"] = timing_json(opt, robot, session, wall, rtf);
  j["sensor_noise"] = noise_json(opt.noise);
  const std::string path = opt.out_dir + "/truth.json";
  cli::write_file_atomically(path, j.dump(1) + "\n");
  print_summary(out, robot, session, rtf, j, path);
  return rc;
}

}  // namespace dlc::sim
