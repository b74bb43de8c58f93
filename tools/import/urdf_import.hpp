// handplan import-urdf: a URDF (+ SRDF) robot into a handplan-robot/1 file
// (docs/FORMATS.md, "Robot file"; docs/URDF.md). Host only: urdfdom parses
// the URDF, tinyxml2 the SRDF; the link meshes become containing convex hulls
// (tools/fitting/mesh_fit). Every error is an ImportError naming the file and the
// element (exit 2), or a capacity of the core (exit 3).
#pragma once

#include <nlohmann/json.hpp>

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "handplan/geometry/types.hpp"
#include "import_error.hpp"

namespace handplan::import {

struct UrdfImportOptions {
  std::string urdf;
  std::string srdf;                        // empty: none (then --tip is required)
  std::string base;                        // empty: the URDF's root link
  std::string tip;                         // empty: the tip of the SRDF's only <chain> group
  std::map<std::string, std::string> package_paths;  // package://NAME/... -> DIR
  std::map<std::string, double> joint_values;        // joints outside the chain, fixed at these (rad or m)
  // The SAH in place of the gripper: the subtree below mount_link is dropped
  // and the SAH's flange frame placed at mount_link * Trans(xyz) * Rot(rpy).
  std::string mount_link;
  Vec3 mount_xyz = Vec3::Zero();
  Vec3 mount_rpy = Vec3::Zero();
  std::string sah_robot;                   // the robot file the SAH is taken from (its "palm" subtree)
  std::string output;                      // the robot file to be written (relative paths in it)
  std::string name;                        // the robot's name; empty: the URDF's
  double tolerance = 1.5e-3;               // m: mesh hull fit (the reduced hull's distance before growing; raised until it fits)
  int max_vertices = 48;                   // per hull (at most kMaxHullVertices)
  int max_pieces = 1;                      // convex pieces per mesh
  double scene_padding = -1.0;             // m; < 0: 0.002, or the SAH robot's with the SAH
  double self_padding = -1.0;              // m; < 0: 0, or the SAH robot's with the SAH
  double edge_resolution = 0.0;            // > 0: the planner default as given; 0: derived (docs/URDF.md)
  std::uint64_t seed = 1;                  // for the planner-default estimate
};

struct UrdfImport {
  nlohmann::json robot;                    // the handplan-robot/1 document
  std::vector<std::string> report;         // what was done, one line each (printed)
};

UrdfImport import_urdf(const UrdfImportOptions& options);

// Writes `doc` to `path` atomically: a temporary file beside it, checked by
// `check` (which may throw), then renamed over `path`. Nothing is left on error.
void write_json_atomically(const nlohmann::json& doc, const std::string& path,
                           const std::function<void(const std::string& tmp)>& check);

// rpy (roll, pitch, yaw) of a rotation, R = Rz(yaw) Ry(pitch) Rx(roll).
Vec3 rpy_of(const Mat3& R);

}  // namespace handplan::import
