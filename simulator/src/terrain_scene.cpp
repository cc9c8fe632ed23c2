#include "dlc_sim/terrain_scene.hpp"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>

#include "dlc_cli/data_dir.hpp"
#include "dlc_sim/mujoco_robot.hpp"
#include "dlc_types/constants.hpp"

namespace dlc::sim {
namespace {

// Contact with the terrain (as in scene_floor.xml): friction 0.8, and a contact stiffer than
// MuJoCo's default (solref time constant 5 ms, not 20 ms; priority 1, so the terrain's settings
// govern its contacts with the feet). At the default a loaded foot sinks millimetres into the
// floor and its contact point creeps at the end of a push, well inside the friction cone, which
// the controller's kinematic estimate cannot see: the robot leaves with forward velocity the plan
// does not have.
constexpr const char* kTerrainContact =
    "friction=\"0.8 0.02 0.01\" solref=\"0.005 1\" priority=\"1\"";

using json = nlohmann::json;

[[noreturn]] void fail(const std::string& field, const std::string& what) {
  throw BadTerrain(field + ": " + what);
}

double finite_number(const json& v, const std::string& field) {
  if (!v.is_number()) fail(field, "expected a number, got " + v.dump());
  const double x = v.get<double>();
  if (!std::isfinite(x)) fail(field, "is not a finite number");
  return x;
}

std::array<double, 2> number_pair(const json& v, const std::string& field) {
  if (!v.is_array() || v.size() != 2)
    fail(field, "expected an array of 2 numbers, got " + v.dump());
  return {finite_number(v[0], field + "[0]"), finite_number(v[1], field + "[1]")};
}

std::array<double, 2> interval(const json& v, const std::string& field) {
  const std::array<double, 2> a = number_pair(v, field);
  if (!(a[0] < a[1]))
    fail(field, "the interval must be ordered, lower < upper (got " + v.dump() + ")");
  return a;
}

void reject_unknown_keys(const json& obj, const std::set<std::string>& allowed,
                         const std::string& field) {
  for (const auto& item : obj.items())
    if (!allowed.count(item.key())) {
      std::string list;
      for (const std::string& k : allowed) list += (list.empty() ? "" : ", ") + k;
      fail(field, "unknown key '" + item.key() + "' (allowed: " + list + ")");
    }
}

using types::kPi;

std::string xml_escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// Distinct obstacle colours (semi-transparent, so the robot stays visible inside a window).
const char* const kObstacleColours[] = {"0.9 0.5 0.1 0.6",   "0.2 0.6 0.3 0.6",
                                        "0.6 0.3 0.75 0.6",  "0.9 0.8 0.15 0.6",
                                        "0.15 0.7 0.75 0.6", "0.8 0.25 0.45 0.6"};

}  // namespace

double Terrain::ground_at(double u) const {
  if (!edge) return ground_start;
  return land_side * (u - *edge) >= 0 ? ground_land : ground_start;
}

Terrain parse_terrain(const json& j) {
  if (!j.is_object()) fail("terrain", "expected an object, got " + j.dump());
  reject_unknown_keys(j,
                      {"plane", "direction", "heading", "ground_start", "ground_land", "edge",
                       "land_side", "obstacles"},
                      "terrain");
  Terrain t;
  if (j.contains("plane")) {
    const json& p = j["plane"];
    if (!p.is_string() || (p != "sagittal" && p != "coronal" && p != "3d"))
      fail("terrain.plane", "expected \"sagittal\", \"coronal\" or \"3d\", got " + p.dump());
    t.plane = p.get<std::string>();
  }
  const bool has_direction = j.contains("direction"), has_heading = j.contains("heading");
  if (has_direction) {
    const std::array<double, 2> d = number_pair(j["direction"], "terrain.direction");
    const double norm = std::hypot(d[0], d[1]);
    if (std::abs(norm - 1) > 1e-3)
      fail("terrain.direction",
           "must be a unit vector (its length is " + std::to_string(norm) + ")");
    t.direction = {d[0] / norm, d[1] / norm};
    t.heading = std::atan2(t.direction[1], t.direction[0]);
  }
  if (has_heading) {
    const double h = finite_number(j["heading"], "terrain.heading");
    if (has_direction) {
      if (std::abs(std::remainder(h - t.heading, 2 * kPi)) > 1e-3)
        fail("terrain.heading", std::to_string(h) + " does not match the direction (atan2 = " +
                                    std::to_string(t.heading) + ")");
    } else {
      t.direction = {std::cos(h), std::sin(h)};
    }
    t.heading = h;
  }
  if (j.contains("ground_start"))
    t.ground_start = finite_number(j["ground_start"], "terrain.ground_start");
  if (j.contains("ground_land"))
    t.ground_land = finite_number(j["ground_land"], "terrain.ground_land");
  if (j.contains("edge") && !j["edge"].is_null()) t.edge = finite_number(j["edge"], "terrain.edge");
  if (j.contains("land_side")) {
    const json& side = j["land_side"];
    if (!side.is_number_integer() || (side.get<int>() != 1 && side.get<int>() != -1))
      fail("terrain.land_side", "must be 1 or -1, got " + side.dump());
    t.land_side = side.get<int>();
  }
  if (!t.edge && t.ground_land != t.ground_start)
    fail("terrain.edge", "is required (a number) when ground_start (" +
                             std::to_string(t.ground_start) + ") and ground_land (" +
                             std::to_string(t.ground_land) + ") differ");
  if (j.contains("obstacles")) {
    const json& obs = j["obstacles"];
    if (!obs.is_array()) fail("terrain.obstacles", "expected an array, got " + obs.dump());
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string field = "terrain.obstacles[" + std::to_string(i) + "]";
      const json& o = obs[i];
      if (!o.is_object()) fail(field, "expected an object {\"u\": [u0, u1], \"z\": [z0, z1]}");
      reject_unknown_keys(o, {"u", "z"}, field);
      if (!o.contains("u")) fail(field + ".u", "is missing");
      if (!o.contains("z")) fail(field + ".z", "is missing");
      t.obstacles.push_back({interval(o["u"], field + ".u"), interval(o["z"], field + ".z")});
    }
  }
  return t;
}

std::optional<Terrain> terrain_of_plan(const json& plan) {
  if (!plan.is_object() || !plan.contains("terrain") || plan["terrain"].is_null())
    return std::nullopt;
  return parse_terrain(plan["terrain"]);
}

nlohmann::ordered_json to_json(const Terrain& t) {
  nlohmann::ordered_json j;
  j["plane"] = t.plane;
  j["direction"] = t.direction;
  j["heading"] = t.heading;
  j["ground_start"] = t.ground_start;
  j["ground_land"] = t.ground_land;
  j["edge"] = t.edge ? nlohmann::ordered_json(*t.edge) : nlohmann::ordered_json(nullptr);
  j["land_side"] = t.land_side;
  auto obs = nlohmann::ordered_json::array();
  for (const Obstacle& o : t.obstacles) obs.push_back({{"u", o.u}, {"z", o.z}});
  j["obstacles"] = obs;
  return j;
}

std::string terrain_scene_xml(const Terrain& t, const std::string& robot_include) {
  std::ostringstream x;
  x.precision(9);
  const double ex = t.direction[0], ey = t.direction[1];
  // Box frames: x along the jump direction e_u, y across the plane, z up.
  std::ostringstream axes_s;
  axes_s.precision(9);
  axes_s << ex << " " << ey << " 0 " << -ey << " " << ex << " 0";
  const std::string axes = axes_s.str();
  auto box = [&](const std::string& name, double u0, double u1, double half_width, double z0,
                 double z1, const std::string& rgba) {
    const double uc = 0.5 * (u0 + u1), zc = 0.5 * (z0 + z1);
    x << "    <geom name=\"" << name << "\" type=\"box\" pos=\"" << uc * ex << " " << uc * ey << " "
      << zc << "\" xyaxes=\"" << axes << "\" size=\"" << 0.5 * (u1 - u0) << " " << half_width << " "
      << 0.5 * (z1 - z0) << "\" rgba=\"" << rgba << "\" contype=\"1\" conaffinity=\"1\" "
      << kTerrainContact << "/>\n";
  };
  const double r = kFootRadius;
  x << "<!-- Generated by dlc_sim from the plan's terrain: ground surfaces lie one foot radius ("
    << r << " m) below the planner's ground heights, obstacles are where the terrain puts them. "
    << "plane " << t.plane << ", heading " << t.heading << " rad, ground_start " << t.ground_start
    << ", ground_land " << t.ground_land << ", edge ";
  if (t.edge)
    x << *t.edge;
  else
    x << "none";
  x << ", " << t.obstacles.size() << " obstacle(s). -->\n"
    << "<mujoco model=\"mini_cheetah_terrain\">\n"
    << "  <include file=\"" << xml_escape(robot_include)
    << "\"/>\n"
    // Stiff elliptic friction, as in scene_floor.xml: feet hold inside the friction cone.
    << "  <option timestep=\"0.001\" gravity=\"0 0 -9.81\" cone=\"elliptic\" impratio=\"10\"/>\n"
    << "  <visual>\n"
    << "    <global offwidth=\"640\" offheight=\"480\"/>\n"
    << "    <quality shadowsize=\"2048\"/>\n"
    << "    <headlight ambient=\"0.45 0.45 0.45\" diffuse=\"0.65 0.65 0.65\" "
       "specular=\"0.1 0.1 0.1\"/>\n"
    << "  </visual>\n"
    << "  <asset>\n"
    << "    <texture name=\"grid\" type=\"2d\" builtin=\"checker\" rgb1=\"0.85 0.85 0.85\" "
       "rgb2=\"0.7 0.7 0.7\" width=\"512\" height=\"512\"/>\n"
    << "    <material name=\"grid\" texture=\"grid\" texrepeat=\"8 8\" reflectance=\"0.05\" "
       "emission=\"0.3\"/>\n"
    << "    <texture name=\"sky\" type=\"skybox\" builtin=\"gradient\" rgb1=\"0.62 0.74 0.9\" "
       "rgb2=\"0.97 0.97 1\" width=\"256\" height=\"256\"/>\n"
    << "  </asset>\n"
    << "  <worldbody>\n"
    << "    <light pos=\"0 -1 3\" dir=\"0 0.3 -1\" diffuse=\"0.8 0.8 0.8\" directional=\"true\"/>\n"
    << "    <geom name=\"" << kFloorGeom << "\" type=\"plane\" pos=\"0 0 " << t.ground_min() - r
    << "\" xyaxes=\"" << axes
    << "\" size=\"5 5 0.1\" material=\"grid\" contype=\"1\" conaffinity=\"1\" " << kTerrainContact
    << "/>\n";
  // The raised part: a desk on the landing side of the edge, or a platform under the start.
  const double s = t.land_side;
  if (t.edge && t.ground_land > t.ground_start) {
    const double a = *t.edge, b = *t.edge + s * kStepLength;
    box(kDeskGeom, std::min(a, b), std::max(a, b), kStepHalfWidth, t.ground_start - r,
        t.ground_land - r, "0.35 0.5 0.65 1");
  }
  if (t.edge && t.ground_start > t.ground_land) {
    const double a = *t.edge, b = *t.edge - s * (kStepLength + std::max(0.0, s * *t.edge));
    box(kPlatformGeom, std::min(a, b), std::max(a, b), kStepHalfWidth, t.ground_land - r,
        t.ground_start - r, "0.55 0.42 0.3 1");
  }
  const std::size_t colours = sizeof kObstacleColours / sizeof kObstacleColours[0];
  for (std::size_t i = 0; i < t.obstacles.size(); ++i) {
    const Obstacle& o = t.obstacles[i];
    box(kObstaclePrefix + std::to_string(i), o.u[0], o.u[1], kObstacleHalfWidth, o.z[0], o.z[1],
        kObstacleColours[i % colours]);
  }
  x << "  </worldbody>\n</mujoco>\n";
  return x.str();
}

std::string robot_model_path(const std::string& robot) {
  const std::filesystem::path p =
      std::filesystem::path(cli::default_data_dir()) / "sim" / (robot + ".xml");
  return std::filesystem::absolute(p).lexically_normal().string();
}

std::string default_robot_model_path() {
  return robot_model_path(kDefaultRobot);
}

mjModel* load_scene_from_string(const std::string& xml) {
  // MuJoCo 2.2 reads <include> files from disk only, joined to the directory of the including
  // file; a file in the virtual file system has no directory, so an absolute include path works.
  auto vfs = std::make_unique<mjVFS>();  // about 2 MB: not on the stack
  mj_defaultVFS(vfs.get());
  const char* name = "dlc_terrain_scene.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(xml.size())) != 0)
    throw std::runtime_error("cannot hold the generated scene in MuJoCo's virtual file system");
  std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name)], xml.data(), xml.size());
  char error[1000] = "";
  mjModel* m = nullptr;
  {
    const std::lock_guard<std::mutex> lock(model_loader_mutex());
    m = mj_loadXML(name, vfs.get(), error, sizeof error);
  }
  mj_deleteVFS(vfs.get());
  if (!m)
    throw std::runtime_error(std::string("cannot load the generated terrain scene: ") + error);
  return m;
}

}  // namespace dlc::sim
