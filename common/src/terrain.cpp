#include "dlc/terrain.hpp"

#include <algorithm>
#include <cmath>

namespace dlc {
namespace {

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

double cross2(const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  return a.x() * b.y() - a.y() * b.x();
}

bool segments_cross(const Eigen::Vector2d& a, const Eigen::Vector2d& b, const Eigen::Vector2d& c,
                    const Eigen::Vector2d& d) {
  const double d1 = cross2(b - a, c - a), d2 = cross2(b - a, d - a);
  const double d3 = cross2(d - c, a - c), d4 = cross2(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Distance between a convex polygon and an obstacle's rectangle b (its corners in order, the
// lowest first, the highest third) that do not overlap with depth: the shortest vertex–edge
// distance, 0 when edges cross or a vertex is inside (a polygon of two points, a link, has no
// width to overlap with).
double polygon_distance(const std::vector<Eigen::Vector2d>& a,
                        const std::vector<Eigen::Vector2d>& b) {
  for (const Eigen::Vector2d& p : a)
    if ((p.array() >= b[0].array()).all() && (p.array() <= b[2].array()).all()) return 0.0;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t k = 0; k < b.size(); ++k)
      if (segments_cross(a[i], a[(i + 1) % a.size()], b[k], b[(k + 1) % b.size()])) return 0.0;
  auto point_segment = [](const Eigen::Vector2d& p, const Eigen::Vector2d& s0,
                          const Eigen::Vector2d& s1) {
    const Eigen::Vector2d e = s1 - s0;
    const double len2 = e.squaredNorm();
    const double k = len2 > 0 ? std::clamp((p - s0).dot(e) / len2, 0.0, 1.0) : 0.0;
    return (p - (s0 + k * e)).norm();
  };
  double d = 1e300;
  for (int pass = 0; pass < 2; ++pass) {
    const std::vector<Eigen::Vector2d>& points = pass == 0 ? a : b;
    const std::vector<Eigen::Vector2d>& poly = pass == 0 ? b : a;
    for (const Eigen::Vector2d& p : points)
      for (std::size_t i = 0; i < poly.size(); ++i)
        d = std::min(d, point_segment(p, poly[i], poly[(i + 1) % poly.size()]));
  }
  return d;
}

}  // namespace

std::vector<Obstacle> load_obstacles_json(const std::string& path) {
  return types::read_obstacle_file(path);
}

double terrain_penetration(const Terrain& t, double u, double z, double r) {
  double depth = std::max(0.0, t.ground_height(u) - z);
  for (const Obstacle& o : t.obstacles) {
    // The rectangle grown by r with rounded corners: r minus the point's distance to it outside,
    // r plus the distance to the nearest side inside. Square corners would ask up to (√2 − 1)·r
    // more clearance at an obstacle's corner than at its sides.
    const double du = std::max({o.u_min - u, 0.0, u - o.u_max});
    const double dz = std::max({o.z_min - z, 0.0, z - o.z_max});
    const double inside =
        du == 0 && dz == 0 ? std::min({u - o.u_min, o.u_max - u, z - o.z_min, o.z_max - z}) : 0.0;
    depth += std::max(0.0, r + inside - std::hypot(du, dz));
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
    const std::vector<Eigen::Vector2d> box = {
        {o.u_min, o.z_min}, {o.u_max, o.z_min}, {o.u_max, o.z_max}, {o.u_min, o.z_max}};
    double depth = 1e300;
    for (const auto& axis : axes) depth = std::min(depth, overlap(hull, box, axis));
    // Overlapping: the smallest overlap plus the margin. Apart: the margin minus the distance
    // (the rectangle grown with rounded corners, as for a point).
    total += depth > 0 ? depth + margin : std::max(0.0, margin - polygon_distance(hull, box));
  }
  return total;
}

}  // namespace dlc
