// k-nearest neighbours of a configuration among a subset of a roadmap's
// nodes, by brute force (O(nodes * k)): the PMD roadmap connects a node only
// to nodes of nearby arm layers (accept = LayerWindow{&map, k - 1, k + 1}),
// and its roadmaps are small. The result is sorted by distance, ties by node
// id, so it does not depend on anything but the input.
#pragma once

#include <cstddef>
#include <cstdint>
#include <limits>

#include "handplan/config/capacities.hpp"
#include "handplan/config/fixed.hpp"
#include "handplan/config/status.hpp"
#include "handplan/planner/metric.hpp"
#include "handplan/planner/roadmap.hpp"

namespace handplan {

struct Neighbor {
  NodeId id = kNoNode;
  double distance = 0.0;
};

template <std::size_t K>
using NeighborList = FixedVector<Neighbor, K>;
using DefaultNeighborList = NeighborList<static_cast<std::size_t>(kNearestCapacity)>;

// Accepts every node.
struct AcceptAll {
  bool operator()(NodeId) const noexcept { return true; }
};

// Accepts the nodes whose layer is in [lo, hi].
template <class RoadmapT>
struct LayerWindow {
  const RoadmapT* map;
  std::int32_t lo;
  std::int32_t hi;
  bool operator()(NodeId n) const noexcept {
    const std::int32_t k = map->layer(n);
    return k >= lo && k <= hi;
  }
};

// The (at most) k nodes n with accept(n) nearest to q within max_distance,
// nearest first, into `out`. InvalidArgument if k > K or q's size differs
// from the roadmap's dimension (a non-empty roadmap); out is empty then.
template <class RoadmapT, std::size_t K, class Accept = AcceptAll, class Distance = EuclideanDistance>
Status k_nearest(const RoadmapT& map, const DofVector& q, std::size_t k, NeighborList<K>& out,
                 Accept accept = Accept{}, double max_distance = std::numeric_limits<double>::infinity(),
                 Distance distance = Distance{}) noexcept {
  out.clear();
  if (k > K || (map.node_count() > 0 && static_cast<int>(q.size()) != map.dimension())) {
    return Status::InvalidArgument;
  }
  if (k == 0) return Status::Ok;
  auto closer = [](const Neighbor& a, const Neighbor& b) noexcept {
    return a.distance < b.distance || (a.distance == b.distance && a.id < b.id);
  };
  for (NodeId n = 0; n < map.node_count(); ++n) {
    if (!accept(n)) continue;
    const Neighbor candidate{n, distance(q, map.config(n))};
    if (!(candidate.distance <= max_distance)) continue;
    if (out.size() == k && !closer(candidate, out.back())) continue;
    // Insertion into the sorted list, dropping its farthest entry when full.
    std::size_t i = out.size() < k ? out.size() : k - 1;
    if (out.size() < k) out.push_back(candidate);
    while (i > 0 && closer(candidate, out[i - 1])) {
      out[i] = out[i - 1];
      --i;
    }
    out[i] = candidate;
  }
  return Status::Ok;
}

}  // namespace handplan
