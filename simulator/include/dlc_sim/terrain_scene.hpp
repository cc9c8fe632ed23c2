#pragma once
// The terrain of a plan file (its optional top-level key "terrain") and the MuJoCo scene built
// from it: the robot, a floor, a desk or a platform where the ground height changes, and one box
// per obstacle, all turned to the jump plane's heading.
#include <mujoco/mujoco.h>

#include <nlohmann/json.hpp>
#include <stdexcept>
#include <string>

#include "dlc_types/plan_file.hpp"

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

// The plan file's terrain (dlc_types/plan_file.hpp): its obstacles are rectangles in the jump
// plane (u along the jump direction from the start CoM, z world height).
using Obstacle = types::Rectangle;
using Terrain = types::PlanTerrain;

// Parses and checks a "terrain" object as the plan file reader does
// (dlc::robot::parse_plan_terrain: finite numbers, a unit direction consistent with the heading,
// ordered intervals, an edge when the two ground heights differ, no unknown keys). Throws
// BadTerrain with a message naming the field ("terrain.direction: ...").
Terrain parse_terrain(const nlohmann::json& j);
nlohmann::ordered_json to_json(const Terrain& t);  // as in the plan file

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
