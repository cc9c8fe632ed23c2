#include "dlc/cspace.hpp"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "dlc/file_io.hpp"
#include "dlc/kinematics.hpp"
#include "dlc/motion_kind.hpp"
#include "dlc_cli/atomic_file.hpp"

namespace dlc {
namespace {

constexpr const char* kFormat = "dlc.cspace/1";
const char* kB64 = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";

std::string base64_encode(const std::vector<unsigned char>& in) {
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    unsigned v = in[i] << 16;
    if (i + 1 < in.size()) v |= in[i + 1] << 8;
    if (i + 2 < in.size()) v |= in[i + 2];
    out += kB64[(v >> 18) & 63];
    out += kB64[(v >> 12) & 63];
    out += i + 1 < in.size() ? kB64[(v >> 6) & 63] : '=';
    out += i + 2 < in.size() ? kB64[v & 63] : '=';
  }
  return out;
}

bool base64_decode(const std::string& in, std::vector<unsigned char>* out) {
  // Unsigned: only the low bits are read, the older ones may be shifted out (for an int that
  // shift is undefined once a bit reaches the sign).
  std::uint32_t val = 0;
  int bits = -8;
  for (char c : in) {
    if (c == '=' || c == '\n' || c == ' ' || c == '\r') continue;
    const char* p = std::strchr(kB64, c);
    if (!p || !*p) return false;
    val = (val << 6) | static_cast<std::uint32_t>(p - kB64);
    bits += 6;
    if (bits >= 0) {
      out->push_back(static_cast<unsigned char>((val >> bits) & 0xFF));
      bits -= 8;
    }
  }
  return true;
}

std::string fnv1a(const std::vector<unsigned char>& bytes) {
  return fnv1a64_hex(bytes.data(), bytes.size());
}

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw std::runtime_error("C-space table " + path + ": " + what);
}

}  // namespace

CSpaceBox default_cspace_box(PlaneKind plane) {
  CSpaceBox b;
  b.axis = plane_kind_info(plane).cspace_box;
  return b;
}

std::string cspace_table_name(PlaneKind plane, ContactMode mode) {
  return std::string(plane_kind_info(plane).cspace_prefix) + to_string(mode) + ".yaml";
}

bool pose_in_cspace(const RobotModel& model, const JumpSetup& stance, ContactMode mode, double x,
                    double z, double theta) {
  const Eigen::Matrix3d R = stance.plane.rotation(theta);
  const double ground = stance.terrain.ground_start;
  const Eigen::Vector3d com = stance.plane.to_world(stance.start.x + x, ground + z);
  const double floor = ground + model.min_joint_height;
  for (int leg = 0; leg < kLegs; ++leg) {
    const bool front = stance.leading[leg];
    const bool contact = mode == ContactMode::four_feet ||
                         (mode == ContactMode::rear_pair && !front) ||
                         (mode == ContactMode::front_pair && front);
    if (!contact) continue;
    const Eigen::Vector3d& foot = stance.feet[leg];
    const Eigen::Vector3d p = R.transpose() * (foot - com) - model.hip_location(leg);
    const IkResult ik = inverse_kinematics(model, leg, p);
    if (!ik.reachable) return false;
    if (joint_range_excess(model, ik.q) > 0) return false;
    const LegPoints pts = leg_points(model, leg, ik.q);
    const Eigen::Vector3d base = com + R * model.hip_location(leg);
    if ((base + R * pts.hip).z() < floor || (base + R * pts.knee).z() < floor) return false;
  }
  return true;
}

CSpaceGrid CSpaceGrid::generate(const RobotModel& model, PlaneKind plane, ContactMode mode,
                                const CSpaceBox& box) {
  CSpaceGrid g;
  g.mode_ = mode;
  g.plane_ = plane;
  g.box_ = box;
  g.model_hash_ = model.hash();
  const JumpSetup stance = stand_setup(model, base_plane(plane));
  g.bits_.assign(static_cast<std::size_t>(box.cells[0]) * box.cells[1] * box.cells[2], false);
  for (std::size_t c = 0; c < g.bits_.size(); ++c) {
    const auto p = g.cell_center(c);
    g.bits_[c] = pose_in_cspace(model, stance, mode, p[0], p[1], p[2]);
  }
  g.finish();
  return g;
}

std::size_t CSpaceGrid::feasible_count() const {
  std::size_t n = 0;
  for (bool b : bits_) n += b;
  return n;
}

std::size_t CSpaceGrid::cell_of(double x, double z, double theta) const {
  const double v[3] = {x, z, theta};
  std::size_t idx[3];
  for (int a = 0; a < 3; ++a) {
    const Interval& r = box_.axis[a];
    const int n = box_.cells[a];
    int i = static_cast<int>(std::floor((v[a] - r.min) / (r.max - r.min) * n));
    idx[a] = static_cast<std::size_t>(std::clamp(i, 0, n - 1));
  }
  return (idx[0] * box_.cells[1] + idx[1]) * box_.cells[2] + idx[2];
}

std::array<Interval, 3> CSpaceGrid::cell_bounds(std::size_t cell) const {
  const std::size_t i2 = cell % box_.cells[2];
  const std::size_t i1 = (cell / box_.cells[2]) % box_.cells[1];
  const std::size_t i0 = cell / (static_cast<std::size_t>(box_.cells[2]) * box_.cells[1]);
  const std::size_t idx[3] = {i0, i1, i2};
  std::array<Interval, 3> out;
  for (int a = 0; a < 3; ++a) {
    const double step = (box_.axis[a].max - box_.axis[a].min) / box_.cells[a];
    out[a] = {box_.axis[a].min + idx[a] * step, box_.axis[a].min + (idx[a] + 1) * step};
  }
  return out;
}

std::array<double, 3> CSpaceGrid::cell_center(std::size_t cell) const {
  const auto b = cell_bounds(cell);
  return {0.5 * (b[0].min + b[0].max), 0.5 * (b[1].min + b[1].max), 0.5 * (b[2].min + b[2].max)};
}

void CSpaceGrid::project(double* x, double* z, double* theta) const {
  const std::size_t c = cell_of(*x, *z, *theta);
  const std::int32_t target = nearest_[c];
  if (target < 0) return;  // empty C-space: nothing to project onto
  const auto b = cell_bounds(static_cast<std::size_t>(target));
  double* v[3] = {x, z, theta};
  // Clamp into the cell's interior: cell_of() floors, so a point on a face belongs to a neighbour.
  for (int a = 0; a < 3; ++a) {
    const double inset = 1e-6 * (b[a].max - b[a].min);
    *v[a] = std::clamp(*v[a], b[a].min + inset, b[a].max - inset);
  }
}

void CSpaceGrid::finish() {
  // Multi-source breadth-first search over the 6-neighbourhood: each cell learns a nearest
  // feasible cell in grid steps (L1 metric). O(cells), done once at load.
  const int n0 = box_.cells[0], n1 = box_.cells[1], n2 = box_.cells[2];
  nearest_.assign(bits_.size(), -1);
  std::vector<std::int32_t> queue;
  queue.reserve(bits_.size());
  feasible_bounds_ = {Interval{1e9, -1e9}, Interval{1e9, -1e9}, Interval{1e9, -1e9}};
  for (std::size_t c = 0; c < bits_.size(); ++c) {
    if (!bits_[c]) continue;
    nearest_[c] = static_cast<std::int32_t>(c);
    queue.push_back(static_cast<std::int32_t>(c));
    const auto b = cell_bounds(c);
    for (int a = 0; a < 3; ++a) {
      feasible_bounds_[a].min = std::min(feasible_bounds_[a].min, b[a].min);
      feasible_bounds_[a].max = std::max(feasible_bounds_[a].max, b[a].max);
    }
  }
  if (queue.empty()) feasible_bounds_ = box_.axis;
  const std::int32_t stride[3] = {n1 * n2, n2, 1};
  const int extent[3] = {n0, n1, n2};
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const std::int32_t c = queue[head];
    const int idx[3] = {c / stride[0], (c / n2) % n1, c % n2};
    for (int a = 0; a < 3; ++a)
      for (int step : {-1, 1}) {
        const int j = idx[a] + step;
        if (j < 0 || j >= extent[a]) continue;
        const std::int32_t nb = c + step * stride[a];
        if (nearest_[nb] >= 0) continue;
        nearest_[nb] = nearest_[c];
        queue.push_back(nb);
      }
  }
}

void CSpaceGrid::save(const std::string& path) const {
  std::vector<unsigned char> bytes((bits_.size() + 7) / 8, 0);
  for (std::size_t i = 0; i < bits_.size(); ++i)
    if (bits_[i]) bytes[i / 8] |= static_cast<unsigned char>(1u << (i % 8));
  std::ostringstream s;
  s.precision(17);
  s << "# Configuration space of one plane and contact mode; generated by dlc_cspace, do not "
       "edit.\n";
  s << "format: " << kFormat << "\n";
  s << "plane: " << to_string(plane_) << "\n";
  s << "mode: " << to_string(mode_) << "\n";
  s << "robot_hash: \"" << model_hash_ << "\"\n";
  s << "axes: [u, z, theta]  # CoM relative to the stand-pose CoM and to the ground; m, m, rad\n";
  s << "box:\n";
  for (int a = 0; a < 3; ++a) s << "  - [" << box_.axis[a].min << ", " << box_.axis[a].max << "]\n";
  s << "cells: [" << box_.cells[0] << ", " << box_.cells[1] << ", " << box_.cells[2] << "]\n";
  s << "# cell index = (ix * nz + iz) * npitch + ipitch; bit i is bit (i % 8) of byte i / 8\n";
  s << "feasible_cells: " << feasible_count() << "\n";
  s << "checksum_fnv1a64: \"" << fnv1a(bytes) << "\"\n";
  s << "bits_base64: " << base64_encode(bytes) << "\n";
  cli::write_file_atomically(path, s.str());
}

CSpaceGrid CSpaceGrid::load(const std::string& path, const std::string& expected_hash) {
  const YAML::Node root =
      load_yaml_file(path, "C-space table", " (generate it with build/bin/dlc_cspace)");
  CSpaceGrid g;
  try {
    if (!root["format"] || root["format"].as<std::string>() != kFormat)
      fail(path, std::string("format is not ") + kFormat);
    g.mode_ = contact_mode_from_string(root["mode"].as<std::string>());
    if (root["plane"]) {  // absent: the sagittal plane (the tables before the other planes)
      if (const auto plane = plane_kind_named(root["plane"].as<std::string>()))
        g.plane_ = *plane;
      else
        fail(path, "'plane' must be " + plane_kind_names());
    }
    g.model_hash_ = root["robot_hash"].as<std::string>();
    if (g.model_hash_ != expected_hash)
      fail(path, "robot-model hash " + g.model_hash_ + " does not match the loaded robot model (" +
                     expected_hash + "); regenerate with dlc_cspace");
    const YAML::Node box = root["box"];
    if (!box || box.size() != 3) fail(path, "'box' must list 3 intervals");
    for (int a = 0; a < 3; ++a) g.box_.axis[a] = {box[a][0].as<double>(), box[a][1].as<double>()};
    const YAML::Node cells = root["cells"];
    if (!cells || cells.size() != 3) fail(path, "'cells' must list 3 counts");
    for (int a = 0; a < 3; ++a) {
      g.box_.cells[a] = cells[a].as<int>();
      if (g.box_.cells[a] < 1 || g.box_.cells[a] > 1000) fail(path, "'cells' out of range");
      if (!(g.box_.axis[a].max > g.box_.axis[a].min)) fail(path, "'box' interval is empty");
    }
    std::vector<unsigned char> bytes;
    if (!root["bits_base64"] || !base64_decode(root["bits_base64"].as<std::string>(), &bytes))
      fail(path, "'bits_base64' missing or not base64");
    const std::size_t n =
        static_cast<std::size_t>(g.box_.cells[0]) * g.box_.cells[1] * g.box_.cells[2];
    if (bytes.size() != (n + 7) / 8)
      fail(path, "bitset has " + std::to_string(bytes.size()) + " bytes, expected " +
                     std::to_string((n + 7) / 8) + " (truncated?)");
    if (!root["checksum_fnv1a64"] || root["checksum_fnv1a64"].as<std::string>() != fnv1a(bytes))
      fail(path, "checksum mismatch (file corrupted or edited)");
    g.bits_.assign(n, false);
    for (std::size_t i = 0; i < n; ++i) g.bits_[i] = (bytes[i / 8] >> (i % 8)) & 1u;
    if (root["feasible_cells"] && root["feasible_cells"].as<std::size_t>() != g.feasible_count())
      fail(path, "feasible_cells does not match the bitset");
  } catch (const YAML::Exception& e) {
    fail(path, std::string("bad field: ") + e.what());
  }
  g.finish();
  return g;
}

CSpaceSet CSpaceSet::load(const std::string& dir, const RobotModel& model) {
  CSpaceSet set;
  const std::string hash = model.hash();
  for (PlaneKind p : plane_kinds())
    for (ContactMode m :
         {ContactMode::four_feet, ContactMode::rear_pair, ContactMode::front_pair}) {
      const std::string path = dir + "/" + cspace_table_name(p, m);
      CSpaceGrid g = CSpaceGrid::load(path, hash);
      if (g.mode() != m || g.plane() != p)
        fail(path, "plane or mode field does not match the file name");
      set.grids_.emplace(std::make_pair(p, m), std::move(g));
    }
  return set;
}

std::string CSpaceSet::default_dir(const RobotModel& model) {
  return default_data_dir() + "/cspace/" + model.name;
}

const CSpaceGrid& CSpaceSet::get(PlaneKind plane, ContactMode mode) const {
  return grids_.at(std::make_pair(plane, mode));
}

}  // namespace dlc
