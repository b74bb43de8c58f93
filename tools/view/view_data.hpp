// The viewer's data (`handplan view`, docs/VIEWER.md): everything the page
// draws, computed here on the host from the public geometry API (forward
// kinematics, the collision shapes' world poses), so that the page's script
// only draws and knows nothing of how a robot's kinematics are described.
//
//   format "handplan-view/1": scenario, run (planner, mode, seed, dimension
//   j, status), obstacles and robot shapes (type and size; convex hulls as
//   triangles), the camera, frames (time, waypoint, every robot shape's world
//   pose as x y z qx qy qz qw), the goal's poses, the validation (the first
//   contact of a path `handplan validate` rejects).
#pragma once

#include <nlohmann/json.hpp>

#include <stdexcept>
#include <string>
#include <vector>

#include "handplan/planner/plan_result.hpp"
#include "scenario_io.hpp"

namespace handplan::view {

// A view that cannot be made (no three.js, a path that does not fit the
// scenario); the CLI turns it into exit code 2.
class ViewError : public std::runtime_error {
 public:
  explicit ViewError(const std::string& what) : std::runtime_error(what) {}
};

// What was planned, as a result file or a planner run gives it.
struct RunInfo {
  std::string planner;          // pmd, prm, rrtc, ...
  std::string mode;             // lazy, paper (empty: not a handplan planner)
  long long seed = -1;
  int dimension = -1;           // pmd: the j that solved it
  std::string status;
  bool solved = false;
  std::string source;           // the result file, or "" for a run in this process
};

struct ViewRequest {
  const io::ScenarioFile* scenario = nullptr;
  // Joint values (rad) per waypoint; empty: the view shows start and goal.
  std::vector<DofVector> path;
  bool has_run = false;
  RunInfo run;
  double frames_per_second = 30.0;
  int max_frames = 1200;        // long trajectories are sampled more coarsely
};

// The page's data. Throws ViewError for a path whose waypoints do not have the
// robot's DOF count or that exceeds the trajectory's capacity.
nlohmann::json view_data(const ViewRequest& request);

// The request for a planner run in this process: its path in joint values
// (start and goal exactly the scenario's), its planner, mode, seed and j.
ViewRequest request_for_run(const io::ScenarioFile& scenario, const PlanResult& result, RunInfo run);

// The run info of a result file (handplan plan --json's keys; absent keys
// stay empty).
RunInfo run_info_from_result(const std::string& result_file);

}  // namespace handplan::view
