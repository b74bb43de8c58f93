// What a planner returns: status, the path in planning coordinates, counters
// and diagnostics. Plain struct, fixed capacity.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/planning_space.hpp"

namespace handplan {

// Diagnostics of one dimension j of FIND PATH (or of a whole baseline run).
struct DimensionReport {
  int j = 0;
  std::int64_t samples = 0;                  // configurations drawn and checked
  std::array<std::int64_t, kRejectionKinds> rejected{};  // by Rejection
  Contact top_scene_pair;                    // the most frequent scene contact
  std::int32_t top_scene_count = 0;
  Contact top_self_pair;
  std::int32_t top_self_count = 0;
  int set_size = 0;                          // |S| reached (of N)
  int nodes_added = 0;
  int edges_added = 0;
  int components = 0;                        // after this dimension
  bool start_goal_connected = false;
};

// A checked sample's bookkeeping: one more sample, and when it was rejected,
// its reason and colliding pair.
inline void count_sample(bool valid, Rejection why, const Contact& contact, DimensionReport& rep,
                         RejectionStats& stats) noexcept {
  ++rep.samples;
  if (valid) return;
  rep.rejected[static_cast<std::size_t>(why)] += 1;
  stats.note(why, contact);
}

struct PlanResult {
  Status status = Status::InvalidArgument;
  bool solved = false;
  int dimension = 0;              // j that solved it (0: none / full-space planner)
  int k_max = 0;                  // arm configurations on the line
  int nodes = 0;
  int edges = 0;
  std::int64_t collision_checks = 0;
  double path_length = 0.0;       // normalized joint units over arm + 13 hand DOF
  bool box_grown = false;         // start or goal lay outside W^H: the box was grown
  bool smoothed = false;
  DefaultWaypointPath path;       // planning coordinates, start .. goal
  int dims_tried = 0;
  std::array<DimensionReport, kMaxPmdDims> per_dim{};
  std::array<std::int32_t, kMaxLayers> nodes_per_layer{};
  Contact blocked_contact;        // ArmTubeBlocked: a rigid shape certainly inside an obstacle at the layer's centre
  int blocked_layer = -1;

  // Back to the freshly constructed state, in place: `result = PlanResult{}`
  // would build a ~93 KB temporary on the stack (too much for a firmware
  // task's stack).
  void reset() noexcept {
    status = Status::InvalidArgument;
    solved = false;
    dimension = k_max = nodes = edges = 0;
    collision_checks = 0;
    path_length = 0.0;
    box_grown = smoothed = false;
    path.clear();
    dims_tried = 0;
    for (DimensionReport& d : per_dim) d = DimensionReport{};
    nodes_per_layer.fill(0);
    blocked_contact = Contact{};
    blocked_layer = -1;
  }
};

}  // namespace handplan
