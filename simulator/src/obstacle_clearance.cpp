#include "dlc_sim/obstacle_clearance.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <vector>

#include "dlc_types/constants.hpp"

namespace dlc::sim {
namespace {

struct Point {
  double u = 0, z = 0;
};

Point operator-(const Point& a, const Point& b) {
  return {a.u - b.u, a.z - b.z};
}
double dot(const Point& a, const Point& b) {
  return a.u * b.u + a.z * b.z;
}
double cross(const Point& a, const Point& b) {
  return a.u * b.z - a.z * b.u;
}

double point_segment_distance(const Point& p, const Point& a, const Point& b) {
  const Point e = b - a;
  const double len2 = dot(e, e);
  const double k = len2 > 0 ? std::clamp(dot(p - a, e) / len2, 0.0, 1.0) : 0.0;
  return std::hypot(p.u - (a.u + k * e.u), p.z - (a.z + k * e.z));
}

bool inside(const Point& p, const Obstacle& o) {
  return p.u >= o.u_min && p.u <= o.u_max && p.z >= o.z_min && p.z <= o.z_max;
}

bool segments_cross(const Point& a, const Point& b, const Point& c, const Point& d) {
  const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
  const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

// Distance between a convex polygon (vertices in order; 1 vertex: a point, 2: a segment) and an
// obstacle rectangle: 0 when they overlap.
double polygon_distance(const std::vector<Point>& poly, const Obstacle& o) {
  const std::array<Point, 4> box = {Point{o.u_min, o.z_min}, Point{o.u_max, o.z_min},
                                    Point{o.u_max, o.z_max}, Point{o.u_min, o.z_max}};
  const std::size_t n = poly.size();
  for (const Point& p : poly)
    if (inside(p, o)) return 0.0;
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < n; ++i) {
    const Point& a = poly[i];
    const Point& b = poly[(i + 1) % n];
    for (std::size_t k = 0; k < 4; ++k) {
      const Point& c = box[k];
      const Point& e = box[(k + 1) % 4];
      if (n > 1 && segments_cross(a, b, c, e)) return 0.0;
      best = std::min({best, point_segment_distance(a, c, e), point_segment_distance(c, a, b)});
    }
  }
  // A rectangle inside a polygon of 3 or more vertices: its corners are all inside.
  if (n >= 3) {
    bool all_left = true, all_right = true;
    for (std::size_t i = 0; i < n; ++i) {
      const double s = cross(poly[(i + 1) % n] - poly[i], box[0] - poly[i]);
      all_left &= s >= 0;
      all_right &= s <= 0;
    }
    if (all_left || all_right) return 0.0;
  }
  return best;
}

// Andrew's monotone chain: the convex hull of the points, in order.
std::vector<Point> convex_hull(std::vector<Point> p) {
  std::sort(p.begin(), p.end(),
            [](const Point& a, const Point& b) { return a.u < b.u || (a.u == b.u && a.z < b.z); });
  if (p.size() < 3) return p;
  std::vector<Point> h(2 * p.size());
  std::size_t k = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 1] - h[k - 2], p[i] - h[k - 2]) <= 0) --k;
    h[k++] = p[i];
  }
  for (std::size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 1] - h[k - 2], p[i - 1] - h[k - 2]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// A cylinder's end discs as this many rim points each: the hull lies inside the cylinder's
// outline by at most r·(1 − cos(π/16)), 0.2 mm for the abad motors.
constexpr int kRimPoints = 16;

// A geom as a convex shape in the plane grown by a radius.
struct PlaneShape {
  std::vector<Point> hull;
  double radius = 0;
};

bool plane_shape(const mjModel* m, const mjData* d, const Terrain& t, int g, PlaneShape* out) {
  const mjtNum* pos = d->geom_xpos + 3 * g;
  const mjtNum* R = d->geom_xmat + 9 * g;  // row-major: column k is the geom's axis k
  const mjtNum* size = m->geom_size + 3 * g;
  auto project = [&](double lx, double ly, double lz) {
    const double x = pos[0] + R[0] * lx + R[1] * ly + R[2] * lz;
    const double y = pos[1] + R[3] * lx + R[4] * ly + R[5] * lz;
    const double z = pos[2] + R[6] * lx + R[7] * ly + R[8] * lz;
    return Point{t.u_of(x, y), z};
  };
  out->hull.clear();
  switch (m->geom_type[g]) {
    case mjGEOM_SPHERE:
      out->hull.push_back(project(0, 0, 0));
      out->radius = size[0];
      return true;
    case mjGEOM_CAPSULE:
      out->hull = {project(0, 0, -size[1]), project(0, 0, size[1])};
      out->radius = size[0];
      return true;
    case mjGEOM_CYLINDER: {
      std::vector<Point> rims;
      rims.reserve(2 * kRimPoints);
      for (int k = 0; k < kRimPoints; ++k) {
        const double a = 2 * types::kPi * k / kRimPoints;
        for (const double end : {-size[1], size[1]})
          rims.push_back(project(size[0] * std::cos(a), size[0] * std::sin(a), end));
      }
      out->hull = convex_hull(rims);
      out->radius = 0;
      return true;
    }
    case mjGEOM_BOX: {
      std::vector<Point> corners;
      corners.reserve(8);
      for (int c = 0; c < 8; ++c)
        corners.push_back(project((c & 1 ? 1 : -1) * size[0], (c & 2 ? 1 : -1) * size[1],
                                  (c & 4 ? 1 : -1) * size[2]));
      out->hull = convex_hull(corners);
      out->radius = 0;
      return true;
    }
    default:
      return false;  // the robot model has no other collision shapes
  }
}

}  // namespace

ObstacleClearance obstacle_clearance(const mjModel* m, const mjData* d, const Terrain& terrain) {
  ObstacleClearance best;
  if (terrain.obstacles.empty()) return best;
  PlaneShape shape;
  for (int g = 0; g < m->ngeom; ++g) {
    if (m->geom_bodyid[g] == 0) continue;                                  // the world: terrain
    if (m->geom_contype[g] == 0 && m->geom_conaffinity[g] == 0) continue;  // visual only
    if (!plane_shape(m, d, terrain, g, &shape)) continue;
    for (std::size_t i = 0; i < terrain.obstacles.size(); ++i) {
      const double dist = polygon_distance(shape.hull, terrain.obstacles[i]) - shape.radius;
      if (dist < best.distance) best = {dist, g, static_cast<int>(i)};
    }
  }
  return best;
}

}  // namespace dlc::sim
