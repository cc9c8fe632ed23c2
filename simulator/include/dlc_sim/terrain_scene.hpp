#pragma once
// The terrain of a plan file (its optional top-level key "terrain") and the MuJoCo scene built
// from it: the robot, a floor, a desk or a platform where the ground height changes, and one box
// per obstacle, all turned to the jump plane's heading.
#include <mujoco/mujoco.h>

#include <array>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace dlc::sim {

// Foot sphere radius of library_data/sim/mini_cheetah.xml: the planner's foot point is the
// sphere's centre, so every ground surface of a scene lies this far below the planner's ground.
constexpr double kFootRadius = 0.019;
// Half-width of an obstacle box across the jump plane (perpendicular to the direction), m.
constexpr double kObstacleHalfWidth = 0.6;
// Desk and platform boxes: half-width across the plane and length along it beyond the edge, m.
constexpr double kStepHalfWidth = 1.0;
constexpr double kStepLength = 2.0;

// A terrain that is not valid (bad input, like a bad plan file); the message names the field.
struct BadTerrain : std::invalid_argument {
  using std::invalid_argument::invalid_argument;
};

struct Obstacle {
  std::array<double, 2> u{};  // m along the jump direction, from the start CoM; u[0] < u[1]
  std::array<double, 2> z{};  // world height; z[0] < z[1]
};

struct Terrain {
  std::string plane = "sagittal";            // "sagittal", "coronal" or "3d" (informative)
  std::array<double, 2> direction{1, 0};     // unit horizontal vector e_u, world frame
  double heading = 0;                        // atan2(direction[1], direction[0])
  double ground_start = 0, ground_land = 0;  // world z of the ground at the start / landing
  std::optional<double> edge;                // u where the ground changes; none: flat
  int land_side = 1;  // +1: the landing ground is from the edge on (u ≥ edge); −1: up to it
  std::vector<Obstacle> obstacles;

  double u_of(double x, double y) const { return x * direction[0] + y * direction[1]; }
  // The planner's ground height at u (ground_land on the landing side of the edge).
  double ground_at(double u) const;
  double ground_min() const { return ground_start < ground_land ? ground_start : ground_land; }
};

// Parses and checks a "terrain" object: finite numbers, a unit direction consistent with the
// heading, ordered intervals, an edge when the two ground heights differ, no unknown keys.
// Throws BadTerrain with a message naming the field ("terrain.direction: ...").
Terrain parse_terrain(const nlohmann::json& j);
// The plan's terrain; nullopt when the key is absent or null (flat ground z = 0 along +x).
std::optional<Terrain> terrain_of_plan(const nlohmann::json& plan);
nlohmann::ordered_json to_json(const Terrain& t);

// Geom names of a terrain scene (MujocoRobot counts every world geom as ground and the geoms
// whose name starts with kObstaclePrefix as obstacles).
inline const char* const kFloorGeom = "floor";
inline const char* const kDeskGeom = "desk";
inline const char* const kPlatformGeom = "platform";
inline const char* const kObstaclePrefix = "obstacle_";

// The MJCF scene of a terrain. robot_include is the <include file="..."/> path of the robot model:
// relative to the scene file's directory when the scene is loaded from a file, or absolute when
// it is loaded from memory with load_scene_from_string.
std::string terrain_scene_xml(const Terrain& t, const std::string& robot_include);
// The robot a plan file that does not name one (robot.name) was made for.
inline constexpr const char* kDefaultRobot = "mini_cheetah";
// library_data/sim/<robot>.xml (DLC_DATA_DIR overrides the data directory), absolute.
std::string robot_model_path(const std::string& robot);
std::string default_robot_model_path();  // kDefaultRobot's
// Compiles an MJCF document held in memory (through MuJoCo's virtual file system; an <include>
// inside it is read from disk at the path it gives). Throws std::runtime_error with MuJoCo's
// message. The caller owns the model (mj_deleteModel).
mjModel* load_scene_from_string(const std::string& xml);

}  // namespace dlc::sim
