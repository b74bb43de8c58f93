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

// Drops every waypoint that lies on the straight segment between its two
// neighbours (within `tolerance`, normalized units, of that segment, strictly
// between its ends): the path is the same set of points with fewer stops.
// An RRT's CONNECT adds its nodes along one straight line, so its paths have
// long runs of such waypoints. The first and last waypoints stay. Returns the
// number dropped.
template <std::size_t N>
std::size_t merge_collinear_waypoints(WaypointPath<N>& path, double tolerance = 1e-9) noexcept {
  if (path.size() < 3) return 0;
  std::size_t kept = 1;  // path[0 .. kept) is the merged path so far
  for (std::size_t i = 1; i + 1 < path.size(); ++i) {
    const DofVector& a = path[kept - 1];
    const DofVector& b = path[i];
    const DofVector& c = path[i + 1];
    const Eigen::Index n = a.size();
    bool on_segment = b.size() == n && c.size() == n;
    double length_sq = 0.0, along = 0.0;
    for (Eigen::Index k = 0; on_segment && k < n; ++k) {
      length_sq += (c[k] - a[k]) * (c[k] - a[k]);
      along += (b[k] - a[k]) * (c[k] - a[k]);
    }
    const double t = length_sq > 0.0 ? along / length_sq : -1.0;
    on_segment = on_segment && t > 0.0 && t < 1.0;
    double off_sq = 0.0;
    for (Eigen::Index k = 0; on_segment && k < n; ++k) {
      const double d = b[k] - a[k] - t * (c[k] - a[k]);
      off_sq += d * d;
    }
    on_segment = on_segment && off_sq <= tolerance * tolerance;
    if (!on_segment) path[kept++] = path[i];
  }
  path[kept++] = path[path.size() - 1];
  const std::size_t dropped = path.size() - kept;
  path.resize(kept);
  return dropped;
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
