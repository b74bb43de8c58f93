// Brute-force references and random graphs for the planner's graph tests
// (test code: allocates freely, outside allocation-counting scopes).
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "handplan/planner/rng.hpp"
#include "handplan/planner/roadmap.hpp"
#include "random_config.hpp"

namespace handplan::test {

struct RefEdge {
  int u;
  int v;
  double length;
  EdgeState state;
};

// A random graph: n nodes with random 3-D configurations in [0,1]^3, m random
// edges (no self-loops; duplicates allowed), a fraction of them Invalid.
struct RandomGraph {
  std::vector<DofVector> configs;
  std::vector<RefEdge> edges;
};

// euclidean_lengths: edge length = distance of the endpoints (A* with the
// Euclidean heuristic is then optimal); otherwise random lengths in [0, 2).
inline RandomGraph random_graph(Rng& rng, int max_nodes, int max_edges_per_node, double invalid_fraction,
                                bool euclidean_lengths) {
  RandomGraph g;
  const int n = 1 + static_cast<int>(rng.below(static_cast<std::uint32_t>(max_nodes)));
  for (int i = 0; i < n; ++i) g.configs.push_back(random_config(rng, 3));
  if (n < 2) return g;
  const int m = static_cast<int>(rng.below(static_cast<std::uint32_t>(max_edges_per_node * n + 1)));
  for (int k = 0; k < m; ++k) {
    const int u = static_cast<int>(rng.below(static_cast<std::uint32_t>(n)));
    int v = static_cast<int>(rng.below(static_cast<std::uint32_t>(n - 1)));
    if (v >= u) ++v;
    const double length = euclidean_lengths ? (g.configs[static_cast<std::size_t>(u)] -
                                               g.configs[static_cast<std::size_t>(v)]).norm()
                                            : 2.0 * rng.uniform();
    const EdgeState state = rng.uniform() < invalid_fraction ? EdgeState::Invalid : EdgeState::Unchecked;
    g.edges.push_back(RefEdge{u, v, length, state});
  }
  return g;
}

template <class RoadmapT>
bool load_graph(RoadmapT& map, const RandomGraph& g) {
  map.clear();
  for (const DofVector& q : g.configs) {
    if (map.add_node(q) != Status::Ok) return false;
  }
  for (const RefEdge& e : g.edges) {
    if (map.add_edge(e.u, e.v, e.length, e.state) != Status::Ok) return false;
  }
  return true;
}

// Component label per node by BFS over the edges that are not Invalid.
inline std::vector<int> bfs_components(int n, const std::vector<RefEdge>& edges) {
  std::vector<std::vector<int>> adj(static_cast<std::size_t>(n));
  for (const RefEdge& e : edges) {
    if (e.state == EdgeState::Invalid) continue;
    adj[static_cast<std::size_t>(e.u)].push_back(e.v);
    adj[static_cast<std::size_t>(e.v)].push_back(e.u);
  }
  std::vector<int> label(static_cast<std::size_t>(n), -1);
  int next = 0;
  for (int s = 0; s < n; ++s) {
    if (label[static_cast<std::size_t>(s)] >= 0) continue;
    std::vector<int> queue{s};
    label[static_cast<std::size_t>(s)] = next;
    for (std::size_t h = 0; h < queue.size(); ++h) {
      for (int m : adj[static_cast<std::size_t>(queue[h])]) {
        if (label[static_cast<std::size_t>(m)] < 0) {
          label[static_cast<std::size_t>(m)] = next;
          queue.push_back(m);
        }
      }
    }
    ++next;
  }
  return label;
}

// Shortest distances from `source` by Bellman-Ford over the edges that are
// not Invalid (infinity where unreachable).
inline std::vector<double> bellman_ford(int n, const std::vector<RefEdge>& edges, int source) {
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> d(static_cast<std::size_t>(n), inf);
  d[static_cast<std::size_t>(source)] = 0.0;
  for (int round = 0; round < n; ++round) {
    bool changed = false;
    for (const RefEdge& e : edges) {
      if (e.state == EdgeState::Invalid) continue;
      const auto u = static_cast<std::size_t>(e.u);
      const auto v = static_cast<std::size_t>(e.v);
      if (d[u] + e.length < d[v]) {
        d[v] = d[u] + e.length;
        changed = true;
      }
      if (d[v] + e.length < d[u]) {
        d[u] = d[v] + e.length;
        changed = true;
      }
    }
    if (!changed) break;
  }
  return d;
}

}  // namespace handplan::test
