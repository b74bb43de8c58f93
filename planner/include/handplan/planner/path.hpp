// Fixed-capacity paths: a list of roadmap node ids (what a graph search
// returns) and a list of waypoints (configurations, what smoothing and the
// callers consume), their conversion, and the length of a waypoint path.
#pragma once

#include <cstddef>

#include "handplan/config/capacities.hpp"
#include "handplan/config/fixed.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/metric.hpp"
#include "handplan/planner/roadmap.hpp"

namespace handplan {

template <std::size_t N>
using NodePath = FixedVector<NodeId, N>;
template <std::size_t N>
using WaypointPath = FixedVector<DofVector, N>;

using DefaultNodePath = NodePath<static_cast<std::size_t>(kPathCapacity)>;
using DefaultWaypointPath = WaypointPath<static_cast<std::size_t>(kPathCapacity)>;

// Sum of the segment lengths (0 for fewer than two waypoints), summed in
// path order.
template <class Path, class Distance = EuclideanDistance>
double path_length(const Path& path, Distance distance = Distance{}) noexcept {
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) sum += distance(path[i - 1], path[i]);
  return sum;
}

// The configurations of `nodes` in order. InvalidArgument for an unknown node
// id, CapacityExhausted when `out` is too small (out is then empty).
template <class RoadmapT, std::size_t N, std::size_t M>
Status waypoints_from_nodes(const RoadmapT& map, const NodePath<N>& nodes, WaypointPath<M>& out) noexcept {
  out.clear();
  if (nodes.size() > M) return Status::CapacityExhausted;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!map.has_node(nodes[i])) {
      out.clear();
      return Status::InvalidArgument;
    }
    out.push_back(map.config(nodes[i]));
  }
  return Status::Ok;
}

}  // namespace handplan
