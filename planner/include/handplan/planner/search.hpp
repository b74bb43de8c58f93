// Shortest paths on a Roadmap: A* (Dijkstra with the zero heuristic) on a
// fixed-capacity indexed binary heap, never traversing an Invalid edge. The
// lazy searches validate each candidate path's edges between searches with
// PathSweep (path_sweep.hpp) or EdgeWalk (edge_walk.hpp), reading the path's
// edges with edge_into().
//
// The workspace (costs, parents, heap) lives in the GraphSearch object: size
// it for the roadmap (GraphSearch<RoadmapT::kMaxNodes>), keep it next to the
// roadmap, reuse it for every query. Nothing allocates.
//
// A heuristic is a Distance-like functor h(q, q_goal). With edge lengths
// measured by the same metric (Roadmap::connect), EuclideanDistance is
// consistent and the path is optimal; ZeroDistance gives Dijkstra for any
// non-negative lengths. An inconsistent but admissible heuristic still gives
// optimal paths (closed nodes are reopened when a cheaper way turns up).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "handplan/config/status.hpp"
#include "handplan/planner/metric.hpp"
#include "handplan/planner/min_heap.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/roadmap.hpp"

namespace handplan {

struct SearchResult {
  // Ok, or an error: InvalidArgument (unknown start/goal),
  // CapacityExhausted (the path buffer is too small, or the heap is full).
  Status status = Status::Ok;
  bool found = false;      // a path exists (with status Ok: it is in `path`)
  double cost = 0.0;       // sum of the path's edge lengths
  int expanded = 0;        // nodes taken off the heap
};

template <int MaxNodes>
class GraphSearch {
 public:
  // A* from start to goal. On success `path` holds the node ids start..goal.
  template <class RoadmapT, std::size_t N, class Heuristic = EuclideanDistance>
  SearchResult astar(const RoadmapT& map, NodeId start, NodeId goal, NodePath<N>& path,
                     Heuristic heuristic = Heuristic{}) noexcept {
    static_assert(RoadmapT::kMaxNodes <= MaxNodes, "the search workspace is smaller than the roadmap");
    SearchResult result;
    path.clear();
    if (!map.has_node(start) || !map.has_node(goal)) {
      result.status = Status::InvalidArgument;
      return result;
    }
    const int n_nodes = map.node_count();
    for (int i = 0; i < n_nodes; ++i) {
      cost_[at(i)] = kInfinity;
      parent_[at(i)] = kNoNode;
      via_[at(i)] = kNoEdge;
    }
    heap_.reset(n_nodes);

    const DofVector& q_goal = map.config(goal);
    cost_[at(start)] = 0.0;
    heap_.push(start, heuristic(map.config(start), q_goal));
    while (!heap_.empty()) {
      const NodeId n = heap_.pop().item;
      ++result.expanded;
      if (n == goal) {
        result.found = true;
        result.cost = cost_[at(goal)];
        result.status = extract(goal, path);
        return result;
      }
      const double cost_n = cost_[at(n)];
      for (EdgeId e = map.first_edge(n); e != kNoEdge; e = map.next_edge(e, n)) {
        const RoadmapEdge& edge = map.edge(e);
        if (edge.state == EdgeState::Invalid) continue;
        const NodeId m = edge.u == n ? edge.v : edge.u;
        const double cost_m = cost_n + edge.length;
        if (!(cost_m < cost_[at(m)])) continue;
        cost_[at(m)] = cost_m;
        parent_[at(m)] = n;
        via_[at(m)] = e;
        // Re-inserts m if it was already expanded (only with an inconsistent heuristic).
        if (!heap_.push(m, cost_m + heuristic(map.config(m), q_goal))) {
          result.status = Status::CapacityExhausted;
          return result;
        }
      }
    }
    return result;  // goal unreachable: Ok, not found
  }

  template <class RoadmapT, std::size_t N>
  SearchResult dijkstra(const RoadmapT& map, NodeId start, NodeId goal, NodePath<N>& path) noexcept {
    return astar(map, start, goal, path, ZeroDistance{});
  }

  // The edge the last search used to reach node n (kNoEdge for its start and
  // for nodes it did not reach).
  EdgeId edge_into(NodeId n) const noexcept { return via_[at(n)]; }

 private:
  static constexpr double kInfinity = std::numeric_limits<double>::infinity();
  static constexpr std::size_t at(int i) noexcept { return static_cast<std::size_t>(i); }

  template <std::size_t N>
  Status extract(NodeId goal, NodePath<N>& path) const noexcept {
    std::size_t count = 0;
    for (NodeId n = goal; n != kNoNode; n = parent_[at(n)]) ++count;
    if (count > N) return Status::CapacityExhausted;
    path.resize(count);
    std::size_t i = count;
    for (NodeId n = goal; n != kNoNode; n = parent_[at(n)]) path[--i] = n;
    return Status::Ok;
  }

  std::array<double, MaxNodes> cost_{};
  std::array<NodeId, MaxNodes> parent_{};
  std::array<EdgeId, MaxNodes> via_{};
  IndexedMinHeap<MaxNodes> heap_;
};

// The search workspace for the default roadmap.
using DefaultGraphSearch = GraphSearch<kRoadmapNodes>;

}  // namespace handplan
