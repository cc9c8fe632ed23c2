#include "dlc/jump_kinematics.hpp"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

namespace dlc {
namespace {

// Quintic from (q0, v0, 0) to (q1, 0, 0) over T, evaluated at s ∈ [0, T].
void quintic(const Eigen::Vector3d& q0, const Eigen::Vector3d& v0, const Eigen::Vector3d& q1,
             double T, double s, Eigen::Vector3d* q, Eigen::Vector3d* qd) {
  if (T <= 0 || s >= T) {
    *q = q1;
    qd->setZero();
    return;
  }
  // q = q0 + v0 s + c3 s³ + c4 s⁴ + c5 s⁵; c3..c5 from position, velocity, acceleration at T.
  const Eigen::Vector3d d = q1 - q0 - v0 * T;
  const Eigen::Vector3d e = -v0;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  const Eigen::Vector3d c3 = (10 * d - 4 * e * T) / T3;
  const Eigen::Vector3d c4 = (-15 * d + 7 * e * T) / T4;
  const Eigen::Vector3d c5 = (6 * d - 3 * e * T) / T5;
  const double s2 = s * s, s3 = s2 * s;
  *q = q0 + v0 * s + c3 * s3 + c4 * s3 * s + c5 * s3 * s2;
  *qd = v0 + 3 * c3 * s2 + 4 * c4 * s3 + 5 * c5 * s2 * s2;
}

// The folded pose a swing leg holds in the air: the motion's own, else the robot's.
Eigen::Vector3d swing_tuck_pose(const MotionSettings& motion, const RobotModel& model) {
  if (!motion.swing_pose) return model.tuck_joints;
  const std::array<double, 3>& q = *motion.swing_pose;
  return Eigen::Vector3d(q[0], q[1], q[2]);
}

// A phase's nodes take 0.1–0.5 MB and a search builds thousands of grids: taking fresh pages
// from the allocator for each (and handing them back) costs more than the nodes' arithmetic.
// Each thread keeps a few buffers of the grids it discarded for the next ones.
constexpr std::size_t kPooledNodeBuffers = 8;  // per thread: bounds the memory kept

std::vector<std::vector<RobotState>>& node_buffer_pool() {
  thread_local std::vector<std::vector<RobotState>> pool;
  return pool;
}

std::vector<RobotState> take_node_buffer() {
  std::vector<std::vector<RobotState>>& pool = node_buffer_pool();
  if (pool.empty()) return {};
  std::vector<RobotState> buffer = std::move(pool.back());
  pool.pop_back();
  buffer.clear();
  return buffer;
}

void return_node_buffer(std::vector<RobotState>&& buffer) {
  std::vector<std::vector<RobotState>>& pool = node_buffer_pool();
  if (buffer.capacity() > 0 && pool.size() < kPooledNodeBuffers) pool.push_back(std::move(buffer));
}

}  // namespace

void LegSwing::at(double t, Eigen::Vector3d* q, Eigen::Vector3d* qd) const {
  const double s = std::max(0.0, t - t_liftoff);
  if (s < tuck_duration) {
    quintic(q_liftoff, qd_liftoff, q_tuck, tuck_duration, s, q, qd);
  } else if (s < tuck_duration + hold_duration) {
    *q = q_tuck;
    qd->setZero();
  } else {
    quintic(q_tuck, Eigen::Vector3d::Zero(), q_land, extend_duration,
            s - tuck_duration - hold_duration, q, qd);
  }
}

LandingPose compute_landing_pose(const RobotModel& model, const MotionSpec& motion,
                                 const JumpSetup& setup, double touchdown_vx) {
  LandingPose out;
  const PlanarState& t = setup.target_plane;
  const Eigen::Matrix3d R = setup.plane.rotation(t.theta);
  const Eigen::Vector3d trunk = setup.plane.to_world(t.x, t.z);
  const double lead_time = motion.landing_foot_lead.value_or(model.landing_foot_lead);
  const Eigen::Vector3d lead = lead_time * touchdown_vx * setup.plane.e_u();
  const double ground = setup.terrain.ground_land;
  for (int leg = 0; leg < kLegs; ++leg) {
    out.lands[leg] = motion.landing == Landing::four_feet || !setup.leading[leg];
    if (!out.lands[leg]) {
      out.q[leg] = model.stand_joints;  // folded, in the air
      continue;
    }
    // The foot where it stands under its hip (level body), led by the touchdown speed.
    const Eigen::Vector3d hip_world = trunk + R * model.hip_location(leg);
    Eigen::Vector3d under = foot_position(model, leg, model.stand_joints);
    under.y() += side_sign(leg) * motion.landing_foot_spread;  // a wider stance when asked
    if (setup.plane.vertical_axis) under = R * under;  // the body has turned about the vertical
    const Eigen::Vector3d foot(hip_world.x() + under.x() + lead.x(),
                               hip_world.y() + under.y() + lead.y(), ground);
    const Eigen::Vector3d rel = R.transpose() * (foot - trunk) - model.hip_location(leg);
    IkResult ik = inverse_kinematics(model, leg, rel);
    if (!ik.reachable) {
      out.reachable = false;
      out.excess += ik.excess;
      out.q[leg] = model.stand_joints;
      continue;
    }
    double over = joint_range_excess(model, ik.q);
    // The knee must land above the ground too (in metres, scaled like a joint-range excess).
    const LegPoints pts = leg_points(model, leg, ik.q);
    const double knee_z = (trunk + R * (model.hip_location(leg) + pts.knee)).z();
    over += std::max(0.0, ground + model.min_joint_height - knee_z) / 0.05;
    // Landing feet must be on the landing ground, a foot length past the edge.
    if (setup.terrain.edge)
      over += std::max(0.0, 0.03 - setup.terrain.land_side *
                                       (setup.plane.u_of(foot) - *setup.terrain.edge)) /
              0.05;
    if (over > 0) {
      out.reachable = false;
      out.excess += over;
    }
    out.q[leg] = ik.q;
  }
  return out;
}

PlanarState landing_com(const RobotModel& model, const JumpSetup& setup,
                        const LandingPose& landing) {
  const PlanarState& t = setup.target_plane;
  const Eigen::Vector3d c =
      setup.plane.to_world(t.x, t.z) + setup.plane.rotation(t.theta) * com_offset(model, landing.q);
  return {setup.plane.u_of(c), c.z(), t.theta};
}

JumpKinematics::JumpKinematics(const RobotModel& model, const JumpSetup& setup,
                               const JumpProfile& profile, const LandingPose& landing,
                               std::array<bool, kLegs> mask, double dt,
                               const JumpKinematics* same_phase1, LegDynamics leg_dynamics)
    : model_(model), setup_(setup), profile_(profile), landing_(landing), mask_(mask) {
  feet_centroid_.setZero();
  for (const Eigen::Vector3d& f : setup_.feet) feet_centroid_ += f / kLegs;
  feet_spread_ = 0;
  for (const Eigen::Vector3d& f : setup_.feet)
    feet_spread_ += (f - feet_centroid_).head<2>().squaredNorm();
  if (setup_.turned) {
    Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
    for (const Eigen::Vector3d& f : setup_.feet) {
      const Eigen::Vector3d r = f - feet_centroid_;
      J += r.squaredNorm() * Eigen::Matrix3d::Identity() - r * r.transpose();
    }
    four_feet_inverse_ = J.inverse();
  }
  // In the sagittal plane the left legs mirror the right ones exactly (the links mirror in y and
  // so do the forces): two legs carry the whole robot's recovery.
  sagittal_mirror_ = setup_.mirror_mask() == std::array<bool, kLegs>{true, false, true, false};
  for (int leg = 0; leg < kLegs; ++leg) swing_[leg].q_land = landing_.q[leg];
  for (std::vector<RobotState>& n : nodes_) n = take_node_buffer();
  if (same_phase1 && same_phase1->phase1_complete_) {
    // The first phase depends only on the waypoints: take it over, with the legs that lift off
    // at its end.
    nodes_[0] = same_phase1->nodes_[0];
    h_correction_[0] = same_phase1->h_correction_[0];
    after_phase1_ = same_phase1->after_phase1_;
    phase1_complete_ = true;
    completed_phases_ = 1;
    for (int leg = 0; leg < kLegs; ++leg)
      if (in_contact(0, leg) && !in_contact(1, leg)) swing_[leg] = same_phase1->swing_[leg];
    integrate(dt, 1);
  } else {
    integrate(dt, 0);
  }
  if (leg_dynamics == LegDynamics::included) add_leg_dynamics();
}

JumpKinematics::~JumpKinematics() {
  for (std::vector<RobotState>& n : nodes_) return_node_buffer(std::move(n));
}

Eigen::Vector3d JumpKinematics::stance_foot(int leg) const {
  return setup_.feet[leg];
}

bool JumpKinematics::in_contact(int phase, int leg) const {
  if (phase >= 2) return false;
  const StancePhase& ph = phase == 0 ? profile_.phase1 : profile_.phase2;
  return setup_.leading[leg] ? ph.front_contact : ph.rear_contact;
}

Eigen::Vector3d JumpKinematics::com_world(const CoMState& c) const {
  const double h = setup_.plane.heading;
  return setup_.plane.to_world(c.pos.x, c.pos.z) +
         setup_.com_normal * Eigen::Vector3d(-std::sin(h), std::cos(h), 0.0);
}

std::array<Eigen::Vector3d, kLegs> JumpKinematics::turning_forces(
    const CoMState& com, const StancePhase& ph, double tau,
    const std::array<Eigen::Vector3d, kLegs>& planar) const {
  std::array<Eigen::Vector3d, kLegs> d;
  d.fill(Eigen::Vector3d::Zero());
  // The moment a body turning about a alone needs: I α + ω × I ω with α = Θ̈ a, ω = Θ̇ a and I
  // the composite inertia in the momentum angle's orientation; less what the pairs' forces give.
  const Eigen::Vector3d a = setup_.plane.axis();
  const Eigen::Vector3d c = com_world(com);
  const Eigen::Matrix3d R = setup_.plane.rotation(com.pos.theta);
  const Eigen::Vector3d Ia = R * (setup_.body_inertia * (R.transpose() * a));
  const double w = com.omega, alpha = ph.omega.derivative()(tau);
  Eigen::Vector3d missing = alpha * Ia + w * w * a.cross(Ia);
  std::array<int, 2> stance{-1, -1};
  int n = 0;
  for (int leg = 0; leg < kLegs; ++leg) {
    const bool contact = setup_.leading[leg] ? ph.front_contact : ph.rear_contact;
    if (!contact) continue;
    missing -= (setup_.contacts[leg] - c).cross(planar[leg]);
    if (n < 2) stance[n] = leg;
    ++n;
  }
  if (n == kLegs) {
    // Four feet: the least-norm zero-sum forces with that moment, μ × ρ_i.
    const Eigen::Vector3d mu = four_feet_inverse_ * missing;
    for (int leg = 0; leg < kLegs; ++leg) d[leg] = mu.cross(setup_.feet[leg] - feet_centroid_);
  } else if (n == 2) {
    // One pair: ±δ on its two feet has the moment D × δ (D = p_i − p_j), which reaches the plane
    // normal to the foot line; the moment about the line itself is the pair's own (what it
    // lacks is integrated into h, JumpKinematics::h_correction_).
    const int i = stance[0], j = stance[1];
    const Eigen::Vector3d D = setup_.feet[i] - setup_.feet[j];
    const double L2 = D.squaredNorm();
    const Eigen::Vector3d normal = missing - missing.dot(D) / L2 * D;
    d[i] = normal.cross(D) / L2;
    d[j] = -d[i];
  }
  return d;
}

std::array<Eigen::Vector3d, kLegs> JumpKinematics::forces(int phase, double tau) const {
  std::array<Eigen::Vector3d, kLegs> f;
  f.fill(Eigen::Vector3d::Zero());
  if (phase >= 2) return f;
  const StancePhase& ph = phase == 0 ? profile_.phase1 : profile_.phase2;
  // Each foot carries its share of the pair's force: halves in the sagittal plane (assumption
  // 2), shares that keep the resultant through the CoM's parallel of the plane otherwise.
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!in_contact(phase, leg)) continue;
    const bool front = setup_.leading[leg];
    const Polynomial& fx = front ? ph.fx_front : ph.fx_rear;
    const Polynomial& fz = front ? ph.fz_front : ph.fz_rear;
    f[leg] =
        setup_.share[leg] * (fx(tau) * setup_.plane.e_u() + Eigen::Vector3d(0.0, 0.0, fz(tau)));
    if (setup_.plane.vertical_axis) {
      // Yaw spin: tangential forces about the feet's centroid make the yaw torque.
      const Eigen::Vector3d r = setup_.feet[leg] - feet_centroid_;
      f[leg] += ph.yaw_torque(tau) / feet_spread_ * Eigen::Vector3d(-r.y(), r.x(), 0.0);
    }
  }
  if (setup_.turned) {
    const std::array<Eigen::Vector3d, kLegs> turning = turning_forces(ph.state(tau), ph, tau, f);
    for (int leg = 0; leg < kLegs; ++leg) f[leg] += turning[leg];
  }
  return f;
}

bool JumpKinematics::solve(double t, int phase, const Eigen::Matrix3d& R, double theta,
                           const Eigen::Vector3d& h_correction, const Eigen::Vector3d& offset_guess,
                           RobotState* out) const {
  RobotState& s = *out;
  s.t = t;
  s.phase = phase;
  const StancePhase* ph = phase == 0 ? &profile_.phase1 : (phase == 1 ? &profile_.phase2 : nullptr);
  const double tau = ph ? t - ph->t0 : t - profile_.t2;
  s.com = ph ? ph->state(tau) : profile_.state(t);
  const Eigen::Vector3d a = setup_.plane.axis();
  RecoveryInput in;
  in.com = com_world(s.com);
  in.com_vel = s.com.vx * setup_.plane.e_u() + Eigen::Vector3d(0, 0, s.com.vz);
  if (ph) {
    // The planned momentum: I_p Θ̇ a, or in a turned plane the composite body's turning about a
    // plus what its one-pair push adds (h_correction).
    if (setup_.turned) {
      const Eigen::Matrix3d Rs = setup_.plane.rotation(s.com.pos.theta);
      in.h = s.com.omega * (Rs * (setup_.body_inertia * (Rs.transpose() * a))) + h_correction;
    } else {
      in.h = setup_.inertia * s.com.omega * a;
    }
  } else {
    in.h = nodes_[1].back().h;  // conserved from take-off
  }
  in.R = R;
  in.sagittal_mirror = sagittal_mirror_;
  in.trunk_guess = in.com - offset_guess;
  for (int leg = 0; leg < kLegs; ++leg) {
    in.stance[leg] = in_contact(phase, leg);
    if (in.stance[leg])
      in.feet[leg] = setup_.feet[leg];
    else
      swing_[leg].at(t, &in.q[leg], &in.qd[leg]);
  }
  const RecoveryResult r = recover_trunk(model_, in);
  if (!r.ok) {
    s.trunk.pos.setConstant(r.ik_excess);  // read by integrate() for the graded violation
    return false;
  }
  s.trunk = r.trunk;
  s.theta = theta;
  s.axis_inertia = a.dot(r.locked_inertia * a);
  s.com_world = in.com;
  s.com_vel_world = in.com_vel;
  s.h = in.h;
  const std::array<Eigen::Vector3d, kLegs> f = forces(phase, tau);
  for (int leg = 0; leg < kLegs; ++leg) {
    LegState& ls = s.legs[leg];
    ls.contact = in.stance[leg];
    ls.q = r.q[leg];
    ls.qd = r.qd[leg];
    if (!mask_[leg]) continue;
    ls.force = f[leg];
    // The recovery's frames where it computed this leg (no copy), else computed here.
    LegFrames computed;
    const LegFrames& frames =
        r.has_frames[leg] ? r.frames[leg] : (computed = leg_frames(model_, leg, ls.q));
    // The ground pushes at the foot sphere's lowest point.
    ls.tau = ls.contact
                 ? Eigen::Vector3d(contact_jacobian(model_, frames, R, r.J[leg]).transpose() *
                                   (-(R.transpose() * f[leg])))
                 : Eigen::Vector3d::Zero();
    ls.hip = r.trunk.pos + R * frames.O[1];
    ls.knee = r.trunk.pos + R * frames.O[2];
    ls.foot = ls.contact ? setup_.feet[leg] : Eigen::Vector3d(r.trunk.pos + R * frames.foot);
  }
  return true;
}

void JumpKinematics::add_leg_dynamics() {
  if (dynamics_added_) return;
  dynamics_added_ = true;
  for (int p = 0; p < completed_phases_; ++p) add_leg_dynamics(p);
}

void JumpKinematics::add_leg_dynamics(int phase) {
  std::vector<RobotState>& nodes = nodes_[phase];
  const int n = static_cast<int>(nodes.size());
  if (n < 2) return;
  // Neighbours closer than this (a phase boundary just past a grid node) are skipped: their
  // difference quotients would be rounding.
  constexpr double kMinStep = 1e-4;
  auto neighbour = [&](int k, int dir) {
    int j = k + dir;
    while (j >= 0 && j < n && std::abs(nodes[j].t - nodes[k].t) < kMinStep) j += dir;
    return (j >= 0 && j < n) ? j : k;
  };
  // Scratch kept by the thread, for the reason of the node buffers above.
  thread_local std::vector<LegSnapshot> snapshots;
  snapshots.resize(n);
  for (int leg = 0; leg < kLegs; ++leg) {
    if (!mask_[leg]) continue;
    for (int k = 0; k < n; ++k)
      snapshots[k] = leg_snapshot(
          model_, leg, LegMotion{nodes[k].trunk, nodes[k].legs[leg].q, nodes[k].legs[leg].qd});
    // Each node's torque from its neighbours' snapshots; written after all are read.
    std::vector<Eigen::Vector3d> extra(n, Eigen::Vector3d::Zero());
    for (int k = 0; k < n; ++k) {
      const int a = neighbour(k, -1), b = neighbour(k, +1);
      const double h_before = nodes[k].t - nodes[a].t, h_after = nodes[b].t - nodes[k].t;
      if (h_before + h_after <= 0) continue;
      // Without the foot force: its share, Jᵀ(−Rᵀ f), is in tau already.
      extra[k] = leg_inverse_dynamics(model_, snapshots[a], snapshots[k], snapshots[b], h_before,
                                      h_after, Eigen::Vector3d::Zero());
    }
    for (int k = 0; k < n; ++k) {
      LegState& l = nodes[k].legs[leg];
      l.tau_dynamics = extra[k];
      l.tau += extra[k];
    }
  }
}

void JumpKinematics::integrate(double dt, int first_phase) {
  const double durations[3] = {profile_.t1, profile_.t2 - profile_.t1, profile_.t3 - profile_.t2};
  const double starts[3] = {0.0, profile_.t1, profile_.t2};
  const Eigen::Vector3d a = setup_.plane.axis();
  Integrator st = first_phase == 0 ? Integrator{} : after_phase1_;
  if (first_phase == 0) st.guess = setup_.stand_com_offset;  // the trunk level at the start
  Eigen::Matrix3d& R = st.R;
  double& theta = st.theta;
  Eigen::Vector3d& guess = st.guess;
  Eigen::Vector3d &h_corr = st.h_corr, &residual_prev = st.residual_prev;
  // Adams–Bashforth 2 on SO(3): the step's rotation vector from the last two angular velocities
  // (at a phase boundary the two phases' nodes share a time; the later one's ω counts).
  Eigen::Vector3d &w_last = st.w_last, &w_before = st.w_before;
  double &t_last = st.t_last, &t_before = st.t_before;
  bool &have_last = st.have_last, &have_before = st.have_before;
  for (int p = first_phase; p < 3; ++p) {
    const double T = durations[p];
    // Nodes on the jump's global grid k·dt (so a plan sampled every dt is sampled at the nodes),
    // plus the phase's start and end.
    std::vector<double> times{starts[p]};
    for (long k = static_cast<long>(std::floor(starts[p] / dt + 1e-9)) + 1;
         k * dt < starts[p] + T - 1e-9; ++k)
      times.push_back(k * dt);
    times.push_back(starts[p] + T);
    const int n = static_cast<int>(times.size()) - 1;
    nodes_[p].clear();
    nodes_[p].reserve(times.size());
    h_correction_[p].clear();
    for (int k = 0; k <= n; ++k) {
      const double t = times[k];
      const double step = have_last ? t - t_last : 0.0;
      if (step > 0) {
        Eigen::Vector3d w = w_last;
        if (have_before) w += 0.5 * step / (t_last - t_before) * (w_last - w_before);
        R = rotation_exp(step * w) * R;
        theta += step * a.dot(w);
      }
      if (setup_.turned && p < 2) {
        // h = rigid-body momentum + ∫ (the forces' moment about the CoM − its rate): trapezoid
        // on the grid.
        const StancePhase& ph = p == 0 ? profile_.phase1 : profile_.phase2;
        const double tau = t - ph.t0;
        const CoMState c = ph.state(tau);
        const std::array<Eigen::Vector3d, kLegs> f = forces(p, tau);
        Eigen::Vector3d moment = Eigen::Vector3d::Zero();
        for (int leg = 0; leg < kLegs; ++leg)
          moment += (setup_.contacts[leg] - com_world(c)).cross(f[leg]);
        const Eigen::Matrix3d Rs = setup_.plane.rotation(c.pos.theta);
        const Eigen::Vector3d Ia = Rs * (setup_.body_inertia * (Rs.transpose() * a));
        const double alpha = ph.omega.derivative()(tau);
        const Eigen::Vector3d residual = moment - (alpha * Ia + c.omega * c.omega * a.cross(Ia));
        if (step > 0) h_corr += 0.5 * step * (residual + residual_prev);
        residual_prev = residual;
      }
      RobotState s;
      if (!solve(t, p, R, theta, h_corr, guess, &s)) {
        ok_ = false;
        failure_time_ = t;
        reach_excess_ = s.trunk.pos.x();
        return;
      }
      // The CoM's offset from the trunk, carried on to the next node at its rate.
      guess = (s.com_world - s.trunk.pos) +
              (k < n ? times[k + 1] - t : 0.0) * (s.com_vel_world - s.trunk.vel);
      if (have_last && step > 0) {
        w_before = w_last;
        t_before = t_last;
        have_before = true;
      }
      w_last = s.trunk.omega;
      t_last = t;
      have_last = true;
      nodes_[p].push_back(std::move(s));
      h_correction_[p].push_back(h_corr);
    }
    completed_phases_ = p + 1;
    if (p == 2) break;
    if (p == 0) {
      after_phase1_ = st;
      phase1_complete_ = true;
    }
    // Legs that leave the ground at this phase's end start their swing from its last state.
    const RobotState& last = nodes_[p].back();
    const MotionSettings& motion = setup_.motion;
    for (int leg = 0; leg < kLegs; ++leg) {
      if (!in_contact(p, leg) || in_contact(p + 1, leg)) continue;
      LegSwing& sw = swing_[leg];
      const double t_lo = starts[p] + T, air = profile_.t3 - t_lo;
      sw.t_liftoff = t_lo;
      // Shares of this leg's time in the air (the default: 40 % to tuck, 40 % to extend, the
      // last 20 % held at the landing pose so the legs are settled at touchdown).
      sw.tuck_duration = motion.swing_tuck * air;
      sw.hold_duration = motion.swing_hold * air;
      sw.extend_duration = motion.swing_extend * air;
      sw.q_liftoff = last.legs[leg].q;
      sw.qd_liftoff = last.legs[leg].qd;
      sw.q_tuck = swing_tuck_pose(motion, model_);
      sw.q_land = landing_.q[leg];
    }
  }
}

RobotState JumpKinematics::at(double t, int phase) const {
  const int p = phase >= 0 ? phase : profile_.phase_at(t);
  const std::vector<RobotState>& nodes = nodes_[p];
  RobotState s;
  if (nodes.empty()) return s;  // (a failed recovery keeps the nodes before the failure)
  // The node at or before t, and the orientation carried on from it with ω varying linearly.
  std::size_t k = 0;
  while (k + 1 < nodes.size() && nodes[k + 1].t <= t + 1e-12) ++k;
  if (k + 1 >= nodes.size() || std::abs(nodes[k].t - t) < 1e-12)
    return nodes[std::min(k, nodes.size() - 1)];
  const RobotState& n0 = nodes[k];
  const RobotState& n1 = nodes[k + 1];
  const double h = n1.t - n0.t, u = t - n0.t;
  const Eigen::Vector3d turn =
      u * n0.trunk.omega + 0.5 * u * u / h * (n1.trunk.omega - n0.trunk.omega);
  const Eigen::Matrix3d R = rotation_exp(turn) * n0.trunk.R;
  const double theta = n0.theta + setup_.plane.axis().dot(turn);
  const Eigen::Vector3d h_corr =
      h_correction_[p][k] + (u / h) * (h_correction_[p][k + 1] - h_correction_[p][k]);
  const Eigen::Vector3d offset =
      (n0.com_world - n0.trunk.pos) + u * (n0.com_vel_world - n0.trunk.vel);
  if (!solve(t, p, R, theta, h_corr, offset, &s)) return n0;
  for (int leg = 0; leg < kLegs; ++leg) {
    LegState& l = s.legs[leg];
    l.tau_dynamics = n0.legs[leg].tau_dynamics +
                     (u / h) * (n1.legs[leg].tau_dynamics - n0.legs[leg].tau_dynamics);
    l.tau += l.tau_dynamics;
  }
  return s;
}

namespace {

// The take-off momentum rate that lands the trunk at the target angle: secant steps on
// θ(t3) − θ_target, nearly affine in it, from out->profile's rate. Leaves out->kinematics set
// on success or when the trunk leaves a leg's reach (the evaluation grades how far it got).
// slope: in, d(error)/d(rate) for the first step (0: estimated from the flight); out, the last
// secant's.
std::string attitude_iteration(const RobotModel& model, const MotionSpec& motion,
                               const JumpSetup& setup, const JumpWaypoints& w,
                               const PlanarState& com3, std::array<bool, kLegs> legs_mask,
                               double dt, double tolerance, LegDynamics leg_dynamics,
                               WholeBodyJump* out, double* slope) {
  const double target = setup.target_plane.theta;
  double prev_rate = 0, prev_error = 0;
  constexpr int kMaxIterations = 8;
  std::unique_ptr<JumpKinematics> previous;
  for (int it = 0; it < kMaxIterations; ++it) {
    out->kinematics =
        std::make_unique<JumpKinematics>(model, setup, out->profile, out->landing, legs_mask, dt,
                                         previous.get(), LegDynamics::deferred);
    ++out->attitude_iterations;
    const bool done_here = !out->kinematics->ok();
    // The error about the plane axis: of the trunk's rotation against the target's when near it
    // (with the legs' momentum the trunk may also turn off the axis, and then ∫ a·ω dt is not
    // quite its angle about a); the unwrapped angle while still far (a flip's turns).
    double error = 0;
    if (!done_here) {
      const RobotState& td = out->kinematics->touchdown();
      error = td.theta - target;
      if (std::abs(error) < 0.5) {
        const Eigen::AngleAxisd turn(setup.plane.rotation(target).transpose() * td.trunk.R);
        error = (turn.angle() * turn.axis()).dot(setup.plane.axis());
      }
    }
    if (done_here || std::abs(error) < tolerance) {
      if (leg_dynamics == LegDynamics::included) out->kinematics->add_leg_dynamics();
      return {};
    }
    const double rate = out->profile.takeoff.omega;
    // First step: in flight the trunk turns at (I_p Θ̇ − C)/A about a, so a change of the
    // take-off rate turns it by ∫ I_p / A dt more by touchdown.
    // A slope measured on another grid (the presolve's last secant) is closer than that.
    double gain = *slope;
    if (!(gain > 0)) {
      gain = 0;
      const std::vector<RobotState>& flight = out->kinematics->nodes(2);
      for (std::size_t k = 1; k < flight.size(); ++k)
        gain += 0.5 * (flight[k].t - flight[k - 1].t) * setup.inertia *
                (1.0 / flight[k].axis_inertia + 1.0 / flight[k - 1].axis_inertia);
    }
    double next = rate - error / std::max(gain, 1e-3);
    if (it > 0 && std::abs(error - prev_error) > 1e-12) {
      *slope = (error - prev_error) / (rate - prev_rate);
      next = rate - error * (rate - prev_rate) / (error - prev_error);
    }
    if (!std::isfinite(next)) return "attitude iteration diverged";
    prev_rate = rate;
    prev_error = error;
    if (std::string e = build_jump_profile(model, motion, setup, w, com3, &out->profile, next);
        !e.empty())
      return e;
    previous = std::move(out->kinematics);
  }
  return "attitude iteration did not converge";
}

}  // namespace

std::string build_whole_body_jump(const RobotModel& model, const MotionSpec& motion,
                                  const JumpSetup& setup, const JumpWaypoints& waypoints,
                                  std::array<bool, kLegs> legs_mask, double dt, double tolerance,
                                  WholeBodyJump* out, double presolve_dt) {
  JumpWaypoints w = waypoints;
  if (motion.uses_apex()) w.T3 = 0;  // recomputed from the apex
  // The landing pose depends on the touchdown speed and the landing CoM on the pose: a fixed
  // point that settles in two or three rounds (the feet's lead moves the CoM a little).
  out->landing = compute_landing_pose(model, motion, setup, 0.0);
  PlanarState com3 = landing_com(model, setup, out->landing);
  double vx = 0;
  for (int round = 0; round < 4; ++round) {
    if (std::string e = build_jump_profile(model, motion, setup, w, com3, &out->profile);
        !e.empty())
      return e;
    const double next_vx = out->profile.takeoff.vx;
    if (round > 0 && std::abs(next_vx - vx) < 1e-4) break;
    vx = next_vx;
    out->landing = compute_landing_pose(model, motion, setup, vx);
    com3 = landing_com(model, setup, out->landing);
  }
  out->attitude_iterations = 0;
  double slope = 0;  // d(touchdown angle error)/d(take-off rate), once measured
  if (presolve_dt > dt) {
    // The rate found on the coarse grid is close to the fine grid's, and its rounds cost a
    // tenth: the fine iteration starts from it. Where the coarse grid fails, from the first guess.
    const JumpProfile first_guess = out->profile;
    const std::string e =
        attitude_iteration(model, motion, setup, w, com3, legs_mask, presolve_dt,
                           kPresolveAttitudeTolerance, LegDynamics::deferred, out, &slope);
    const bool usable = e.empty() && out->kinematics->ok();
    out->kinematics.reset();
    if (!usable) {
      out->profile = first_guess;
      slope = 0;
    }
  }
  return attitude_iteration(model, motion, setup, w, com3, legs_mask, dt, tolerance,
                            LegDynamics::included, out, &slope);
}

}  // namespace dlc
