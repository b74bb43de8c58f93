// FIND PATH step 2c: complete the roadmap by connecting each new node to its
// nearest nodes with the straight-line local planner, one node per unit.
//
// Not the paper's (which leaves "neighboring" open): at most K =
// k_neighbors edges per node, split over the neighbouring layers so that
// every layer links to the next one: ⌈K/3⌉ nearest in each of layers k-1 and
// k+1, the rest (K - 2⌈K/3⌉) in layer k (docs/PLANNER.md). Without the
// split, a layer whose nodes are closer to each other than to the next layer
// can cut the roadmap. In paper mode an edge is checked as it is added and
// kept only if free; in lazy mode it is added unchecked (the search, 2d,
// checks the edges of candidate paths).
#pragma once

#include <cstddef>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/cursor.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/nearest.hpp"
#include "handplan/planner/query.hpp"

namespace handplan::find_path {

class LayerConnection : public UnitCursor<LayerConnection> {
 public:
  // Connects the nodes from `first_new` on (those this dimension added).
  void begin(NodeId first_new) noexcept { next_ = first_new; }

 private:
  friend UnitCursor<LayerConnection>;

  // One node's edges. InProgress: more nodes to connect; Ok: every new node
  // is connected; an error of the nearest-neighbour search or a full edge buffer.
  template <class Map>
  Status unit(Context<Map>& ctx) noexcept {
    Map& map = ctx.map;
    if (next_ >= map.node_count()) return Status::Ok;
    const NodeId n = next_++;
    const PlannerParams& p = ctx.params;
    LocalPlanner<CheckerValidity> local(CheckerValidity{&ctx.checker}, p.edge_resolution);
    const std::int32_t layer = map.layer(n);
    const int k_total = p.k_neighbors;
    const int k_side = (k_total + 2) / 3;  // ⌈K/3⌉
    const std::int32_t windows[3] = {layer - 1, layer + 1, layer};
    const int quota[3] = {k_side, k_side, k_total - 2 * k_side};
    DimensionReport& rep = ctx.report();
    NeighborList<static_cast<std::size_t>(kNearestCapacity)> near;
    for (int w = 0; w < 3; ++w) {
      if (quota[w] <= 0) continue;
      const LayerWindow<Map> window{&map, windows[w], windows[w]};
      near.clear();
      const Status st = k_nearest(map, map.config(n), static_cast<std::size_t>(quota[w] + 1), near, window);
      if (st != Status::Ok) return st;
      int linked = 0;
      for (const Neighbor& nb : near) {
        if (nb.id == n || linked == quota[w]) continue;
        ++linked;
        if (map.find_edge(n, nb.id) != kNoEdge) continue;
        EdgeState state = EdgeState::Unchecked;
        if (p.mode == EdgeMode::Paper) {
          // Both ends are nodes, known valid.
          if (!local.check_segment(map.config(n), map.config(nb.id), false)) continue;
          state = EdgeState::Valid;
        }
        const Status added = map.connect(n, nb.id, state);
        if (added != Status::Ok) return added;
        ++rep.edges_added;
      }
    }
    return Status::InProgress;
  }

  NodeId next_ = 0;  // the next node to connect
};

}  // namespace handplan::find_path
