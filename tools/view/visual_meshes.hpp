// A robot's visual meshes for the viewer: the robot file's optional
// "visual_meshes" block names a folder of meshes (relative to the robot file),
// their length scale, an optional scene-graph file that places meshes in their
// link frames (as Kautham's arm.iv places the palm), and the mesh of each
// frame. The meshes are drawn only where the folder exists: the SAH's are in
// the shared reference data, not in the repository.
//
//   "visual_meshes": {"dir": "../../../shared/data/kautham-sah/meshes",
//                     "format": "iv", "scale": 0.001, "placements": "../arm.iv",
//                     "links": {"palm": "SAH-palm-right.iv", ...}}
#pragma once

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "robot_io.hpp"

namespace handplan::view {

struct VisualMeshes {
  bool declared = false;       // the robot file has the block
  bool available = false;      // and its folder exists
  std::string dir;             // as resolved
  std::string missing_reason;  // why not available
  // One mesh per distinct file, in its link frame (metres): a flat vertex
  // list (x y z ...) and triangles (i j k ...).
  struct Mesh {
    std::string file;
    std::vector<double> vertices;
    std::vector<int> triangles;
  };
  std::vector<Mesh> meshes;
  struct Instance {
    int frame = -1;  // robot frame index
    int mesh = -1;   // index into meshes
  };
  std::vector<Instance> instances;
};

// Reads the block and, when its folder exists, the meshes. io::LoadError
// naming the robot file and key for a malformed block or an unreadable mesh.
VisualMeshes load_visual_meshes(const RobotModel& robot, const io::RobotInfo& info);

}  // namespace handplan::view
