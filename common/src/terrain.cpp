#include "dlc/terrain.hpp"

#include <algorithm>
#include <cmath>

namespace dlc {
namespace {

bool finite_interval(const Interval& i) {
  return std::isfinite(i.min) && std::isfinite(i.max) && i.min < i.max;
}

// Andrew's monotone chain: the convex hull, counter-clockwise.
std::vector<Eigen::Vector2d> convex_hull(std::vector<Eigen::Vector2d> p) {
  std::sort(p.begin(), p.end(), [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  auto cross = [](const Eigen::Vector2d& o, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Eigen::Vector2d> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Overlap of two point sets projected on an axis (negative when separated).
double overlap(const std::vector<Eigen::Vector2d>& a, const std::vector<Eigen::Vector2d>& b,
               const Eigen::Vector2d& axis) {
  double amin = 1e300, amax = -1e300, bmin = 1e300, bmax = -1e300;
  for (const auto& p : a) {
    const double d = p.dot(axis);
    amin = std::min(amin, d);
    amax = std::max(amax, d);
  }
  for (const auto& p : b) {
    const double d = p.dot(axis);
    bmin = std::min(bmin, d);
    bmax = std::max(bmax, d);
  }
  return std::min(amax, bmax) - std::max(amin, bmin);
}

}  // namespace

std::string Terrain::validate() const {
  if (!std::isfinite(ground_start) || !std::isfinite(ground_land))
    return "terrain: ground heights must be finite";
  if (std::abs(ground_land - ground_start) > 1.0)
    return "terrain: the landing ground is more than 1 m from the start ground";
  if (edge && !std::isfinite(*edge)) return "terrain: the edge must be finite";
  if (ground_start != ground_land && !edge)
    return "terrain: an edge is needed when the start and landing grounds differ";
  for (std::size_t i = 0; i < obstacles.size(); ++i)
    if (!finite_interval(obstacles[i].u) || !finite_interval(obstacles[i].z))
      return "terrain: obstacle " + std::to_string(i) + " needs finite u and z with min < max";
  return {};
}

std::vector<Obstacle> to_obstacles(const std::vector<types::Rectangle>& rectangles) {
  std::vector<Obstacle> out;
  out.reserve(rectangles.size());
  for (const types::Rectangle& r : rectangles)
    out.push_back({{r.u_min, r.u_max}, {r.z_min, r.z_max}});
  return out;
}

std::vector<Obstacle> load_obstacles_json(const std::string& path) {
  return to_obstacles(types::read_obstacle_file(path));
}

double terrain_penetration(const Terrain& t, double u, double z, double r) {
  double depth = std::max(0.0, t.ground_height(u) - z);
  for (const Obstacle& o : t.obstacles) {
    const double u0 = o.u.min - r, u1 = o.u.max + r, z0 = o.z.min - r, z1 = o.z.max + r;
    if (u <= u0 || u >= u1 || z <= z0 || z >= z1) continue;
    depth += std::min({u - u0, u1 - u, z - z0, z1 - z});
  }
  return depth;
}

double polygon_obstacle_penetration(const Terrain& t, const std::vector<Eigen::Vector2d>& pts,
                                    double margin) {
  if (t.obstacles.empty() || pts.empty()) return 0.0;
  const std::vector<Eigen::Vector2d> hull = convex_hull(pts);
  std::vector<Eigen::Vector2d> axes = {{1, 0}, {0, 1}};
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const Eigen::Vector2d e = hull[(i + 1) % hull.size()] - hull[i];
    if (e.norm() > 1e-12) axes.emplace_back(-e.y() / e.norm(), e.x() / e.norm());
  }
  double total = 0;
  for (const Obstacle& o : t.obstacles) {
    const double u0 = o.u.min - margin, u1 = o.u.max + margin;
    const double z0 = o.z.min - margin, z1 = o.z.max + margin;
    const std::vector<Eigen::Vector2d> box = {{u0, z0}, {u1, z0}, {u1, z1}, {u0, z1}};
    double depth = 1e300;
    for (const auto& axis : axes) depth = std::min(depth, overlap(hull, box, axis));
    total += std::max(0.0, depth);
  }
  return total;
}

}  // namespace dlc
