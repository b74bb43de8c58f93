// Lazy A* in its plainest form, the tests' reference for the planners' lazy
// edge orders: search; check the path's Unchecked edges from the start side
// with edge_valid(q_from, q_to) -> bool, marking each Valid or Invalid and
// stopping at the first Invalid one; search again; until every edge of the
// path is Valid, no path is left, or max_rounds searches have run. Each
// failed round invalidates an edge, so at most edge_count() + 1 rounds run
// even without max_rounds. EdgeWalk (planner/edge_walk.hpp) checks the same
// points in the same order, resumably; test_edge_walk.cpp compares the two.
// Allocation-free, like the search it drives.
#pragma once

#include <cstddef>
#include <limits>

#include "handplan/planner/search.hpp"

namespace handplan::test {

struct LazySearchResult : SearchResult {
  int rounds = 0;             // searches run
  int edges_checked = 0;      // calls of the edge validator
  int edges_invalidated = 0;  // edges it rejected (now marked Invalid)
  bool round_limit = false;   // gave up at max_rounds without a verified path
};

template <int MaxNodes, class RoadmapT, std::size_t N, class EdgeValid, class Heuristic = EuclideanDistance>
LazySearchResult lazy_astar(GraphSearch<MaxNodes>& search, RoadmapT& map, NodeId start, NodeId goal,
                            NodePath<N>& path, EdgeValid&& edge_valid,
                            int max_rounds = std::numeric_limits<int>::max(),
                            Heuristic heuristic = Heuristic{}) noexcept {
  LazySearchResult total;
  for (;;) {
    if (total.rounds >= max_rounds) {
      total.round_limit = true;
      total.found = false;
      path.clear();
      return total;
    }
    ++total.rounds;
    const SearchResult r = search.astar(map, start, goal, path, heuristic);
    total.status = r.status;
    total.found = r.found;
    total.cost = r.cost;
    total.expanded += r.expanded;
    if (r.status != Status::Ok || !r.found) return total;

    bool all_valid = true;
    for (std::size_t i = 1; i < path.size(); ++i) {
      const EdgeId e = search.edge_into(path[i]);
      if (map.edge_state(e) == EdgeState::Valid) continue;
      ++total.edges_checked;
      const bool ok = edge_valid(map.config(path[i - 1]), map.config(path[i]));
      map.set_edge_state(e, ok ? EdgeState::Valid : EdgeState::Invalid);
      if (!ok) {
        ++total.edges_invalidated;
        all_valid = false;
        break;
      }
    }
    if (all_valid) return total;
  }
}

}  // namespace handplan::test
