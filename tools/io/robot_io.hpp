// Loading robot descriptions (config/robots/*.json, "handplan-robot/1") into
// the core's RobotModel. Host only; throws LoadError naming file, key and
// expectation.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "handplan/geometry/robot_model.hpp"
#include "handplan/planner/params.hpp"
#include "json_reader.hpp"

namespace handplan::io {

// What the loader knows beyond the core struct: file names, per-frame Kautham
// names, the fingertip point, the published PMD data as read.
struct RobotInfo {
  std::string path;                     // the robot file
  std::string geometry_path;            // the hand geometry file it referenced
  std::vector<std::string> kautham_frame_names;
  // Per DOF and per frame: the URDF joint or link name (the name itself unless
  // the file gives a longer "urdf" one); the base frame's is the URDF's base link.
  std::vector<std::string> dof_urdf_names;
  std::vector<std::string> frame_urdf_names;
  Vec3 fingertip = Vec3::Zero();        // point in every *_distal frame (m)
  std::string angle_unit = "deg";
  // The robot's planner defaults: PlannerParams{} with the robot file's
  // optional "planner" block applied (scenarios start from these).
  PlannerParams planner;
  bool has_planner_defaults = false;
  // The optional "visual_meshes" block as written (null without one): meshes
  // to draw per frame, which only the viewer reads (tools/view/visual_meshes).
  nlohmann::json visual_meshes;
  // DOF driven by a prismatic joint (metres; only in files in radians).
  std::vector<int> prismatic_dofs;
};

// The folders searched for robot names: the source tree's config/robots, then
// the installed share folder.
std::vector<std::string> robot_search_dirs();

// Resolve a scenario's "robot" value: a name (config/robots/<name>.json) or,
// when it contains '/' or ends in ".json", a path relative to `relative_to_dir`.
std::string resolve_robot_path(const std::string& robot, const std::string& relative_to_dir);

// Load a robot file. The model is large (fixed capacities): it is heap-allocated
// here, on the host, once.
std::unique_ptr<RobotModel> load_robot(const std::string& path, RobotInfo* info = nullptr);
// The same from a parsed document; `path` names it and anchors the geometry file.
std::unique_ptr<RobotModel> robot_from_json(const nlohmann::json& doc, const std::string& path, RobotInfo* info = nullptr);

// Adds the convex pieces of a geometry document (handplan-geometry/1) to the
// frames `links` names (a robot file's hand_geometry.links); used by the
// robot loader, and on its own by the fuzz targets.
void add_hand_geometry(const nlohmann::json& geometry, const std::string& geometry_path, JsonObject& links,
                       RobotModel& robot);

}  // namespace handplan::io
