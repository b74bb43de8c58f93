// A roadmap in static buffers: nodes (a configuration plus a layer index and a
// user tag), undirected edges (endpoints, length, lazy-mode state), adjacency
// and connected components. Nothing allocates; a full buffer returns
// Status::CapacityExhausted and changes nothing.
//
// Adjacency: every node's incident edges form a singly linked list threaded
// through the edge buffer (each edge carries one "next" link per endpoint,
// new edges go to the front). Adding an edge is O(1) at any time, so a roadmap
// can grow and be searched in turns (FIND PATH adds nodes per dimension j)
// without a rebuild step, at the price of scattered memory access. Iterate:
//   for (EdgeId e = map.first_edge(n); e != kNoEdge; e = map.next_edge(e, n))
//     ... map.other_end(e, n) ...
//
// Components: union-find with path compression and union by rank over every
// edge not added as Invalid. Marking an edge Invalid later does not split a
// component (union-find cannot), so between rebuilds the components are a
// superset of the true connectivity: "different components" is exact proof
// that no path exists, "same component" is a hint. rebuild_components()
// recomputes them from the edges that are not Invalid.
#pragma once

#include <array>
#include <cmath>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/metric.hpp"

namespace handplan {

using NodeId = std::int32_t;
using EdgeId = std::int32_t;
inline constexpr NodeId kNoNode = -1;
inline constexpr EdgeId kNoEdge = -1;

// Lazy planners add edges Unchecked and validate them only when a search
// wants to use them; a search never traverses an Invalid edge.
enum class EdgeState : std::uint8_t { Unchecked = 0, Valid = 1, Invalid = 2 };

struct RoadmapNode {
  DofVector q;            // normalized joint units
  std::int32_t layer = 0; // FIND PATH: the arm layer k; others: free to use
  std::int32_t tag = 0;   // free for the caller (e.g. the dimension j that added it)
};

struct RoadmapEdge {
  double length = 0.0;
  NodeId u = kNoNode;
  NodeId v = kNoNode;
  EdgeId next_at_u = kNoEdge;  // next edge in u's adjacency list
  EdgeId next_at_v = kNoEdge;  // next edge in v's adjacency list
  EdgeState state = EdgeState::Unchecked;
};

template <int MaxNodes, int MaxEdges>
class Roadmap {
  static_assert(MaxNodes > 0 && MaxEdges > 0, "a roadmap needs room for nodes and edges");

 public:
  static constexpr int kMaxNodes = MaxNodes;
  static constexpr int kMaxEdges = MaxEdges;

  Roadmap() noexcept { clear(); }

  // Empties the roadmap for reuse; keeps the run-time node cap.
  void clear() noexcept {
    node_count_ = 0;
    edge_count_ = 0;
    component_count_ = 0;
    dimension_ = 0;
  }

  // Run-time cap on the number of nodes (the scenario's planner.max_nodes):
  // 1..MaxNodes and not below the current node count, else InvalidArgument.
  Status set_max_nodes(int n) noexcept {
    if (n < 1 || n > MaxNodes || n < node_count_) return Status::InvalidArgument;
    max_nodes_ = n;
    return Status::Ok;
  }
  int max_nodes() const noexcept { return max_nodes_; }

  int node_count() const noexcept { return node_count_; }
  int edge_count() const noexcept { return edge_count_; }
  bool nodes_full() const noexcept { return node_count_ >= max_nodes_; }
  bool edges_full() const noexcept { return edge_count_ >= MaxEdges; }
  // Length of every node's configuration (set by the first node; 0 if empty).
  int dimension() const noexcept { return dimension_; }

  // Adds a node; `*id` (if given) receives its index. InvalidArgument for an
  // empty or non-finite configuration or one whose size differs from the
  // first node's; CapacityExhausted at the node cap.
  Status add_node(const DofVector& q, std::int32_t layer = 0, std::int32_t tag = 0, NodeId* id = nullptr) noexcept {
    const int dim = static_cast<int>(q.size());
    if (dim == 0 || (dimension_ != 0 && dim != dimension_) || !q.allFinite()) return Status::InvalidArgument;
    if (node_count_ >= max_nodes_) return Status::CapacityExhausted;
    const NodeId n = node_count_++;
    RoadmapNode& node = nodes_[static_cast<std::size_t>(n)];
    node.q = q;
    node.layer = layer;
    node.tag = tag;
    head_[static_cast<std::size_t>(n)] = kNoEdge;
    parent_[static_cast<std::size_t>(n)] = n;
    rank_[static_cast<std::size_t>(n)] = 0;
    ++component_count_;
    dimension_ = dim;
    if (id != nullptr) *id = n;
    return Status::Ok;
  }

  // Adds the undirected edge u-v with the given length (>= 0, finite).
  // InvalidArgument for bad ids, u == v or a bad length; CapacityExhausted
  // when the edge buffer is full. Duplicates are not detected (see find_edge).
  Status add_edge(NodeId u, NodeId v, double length, EdgeState state = EdgeState::Unchecked,
                  EdgeId* id = nullptr) noexcept {
    if (!has_node(u) || !has_node(v) || u == v || !std::isfinite(length) || length < 0.0) {
      return Status::InvalidArgument;
    }
    if (edge_count_ >= MaxEdges) return Status::CapacityExhausted;
    const EdgeId e = edge_count_++;
    // At the front of both endpoints' adjacency lists.
    edges_[static_cast<std::size_t>(e)] =
        RoadmapEdge{length, u, v, head_[static_cast<std::size_t>(u)], head_[static_cast<std::size_t>(v)], state};
    head_[static_cast<std::size_t>(u)] = e;
    head_[static_cast<std::size_t>(v)] = e;
    if (state != EdgeState::Invalid) unite(u, v);
    if (id != nullptr) *id = e;
    return Status::Ok;
  }

  // add_edge with the length measured between the two nodes' configurations.
  template <class Distance = EuclideanDistance>
  Status connect(NodeId u, NodeId v, EdgeState state = EdgeState::Unchecked, EdgeId* id = nullptr,
                 Distance distance = Distance{}) noexcept {
    if (!has_node(u) || !has_node(v)) return Status::InvalidArgument;
    return add_edge(u, v, distance(config(u), config(v)), state, id);
  }

  bool has_node(NodeId n) const noexcept { return n >= 0 && n < node_count_; }
  bool has_edge(EdgeId e) const noexcept { return e >= 0 && e < edge_count_; }

  // Accessors: ids must be valid (has_node / has_edge); not checked here.
  const RoadmapNode& node(NodeId n) const noexcept { return nodes_[static_cast<std::size_t>(n)]; }
  const DofVector& config(NodeId n) const noexcept { return node(n).q; }
  std::int32_t layer(NodeId n) const noexcept { return node(n).layer; }
  std::int32_t tag(NodeId n) const noexcept { return node(n).tag; }
  void set_tag(NodeId n, std::int32_t tag) noexcept { nodes_[static_cast<std::size_t>(n)].tag = tag; }

  const RoadmapEdge& edge(EdgeId e) const noexcept { return edges_[static_cast<std::size_t>(e)]; }
  EdgeState edge_state(EdgeId e) const noexcept { return edge(e).state; }
  // Changes an edge's lazy state. Setting Invalid removes it from searches at
  // once; components follow only at the next rebuild_components().
  void set_edge_state(EdgeId e, EdgeState s) noexcept {
    RoadmapEdge& edge = edges_[static_cast<std::size_t>(e)];
    if (edge.state == EdgeState::Invalid && s != EdgeState::Invalid) unite(edge.u, edge.v);
    edge.state = s;
  }

  // Adjacency (see the comment at the top).
  EdgeId first_edge(NodeId n) const noexcept { return head_[static_cast<std::size_t>(n)]; }
  EdgeId next_edge(EdgeId e, NodeId at) const noexcept {
    const RoadmapEdge& edge = this->edge(e);
    return edge.u == at ? edge.next_at_u : edge.next_at_v;
  }
  NodeId other_end(EdgeId e, NodeId n) const noexcept {
    const RoadmapEdge& edge = this->edge(e);
    return edge.u == n ? edge.v : edge.u;
  }
  int degree(NodeId n) const noexcept {
    int d = 0;
    for (EdgeId e = first_edge(n); e != kNoEdge; e = next_edge(e, n)) ++d;
    return d;
  }
  // The first edge joining u and v (any state), or kNoEdge. O(degree(u)).
  EdgeId find_edge(NodeId u, NodeId v) const noexcept {
    if (!has_node(u) || !has_node(v)) return kNoEdge;
    for (EdgeId e = first_edge(u); e != kNoEdge; e = next_edge(e, u)) {
      if (other_end(e, u) == v) return e;
    }
    return kNoEdge;
  }

  // Union-find representative of n's component. Compresses the path it
  // walks (the parent array is a cache, hence mutable behind const).
  NodeId component(NodeId n) const noexcept {
    NodeId root = n;
    while (parent_[static_cast<std::size_t>(root)] != root) root = parent_[static_cast<std::size_t>(root)];
    while (parent_[static_cast<std::size_t>(n)] != root) {
      const NodeId next = parent_[static_cast<std::size_t>(n)];
      parent_[static_cast<std::size_t>(n)] = root;
      n = next;
    }
    return root;
  }
  bool same_component(NodeId a, NodeId b) const noexcept { return component(a) == component(b); }
  int component_count() const noexcept { return component_count_; }

  // Recomputes the components from the edges that are not Invalid.
  void rebuild_components() noexcept {
    for (NodeId n = 0; n < node_count_; ++n) {
      parent_[static_cast<std::size_t>(n)] = n;
      rank_[static_cast<std::size_t>(n)] = 0;
    }
    component_count_ = node_count_;
    for (EdgeId e = 0; e < edge_count_; ++e) {
      const RoadmapEdge& edge = edges_[static_cast<std::size_t>(e)];
      if (edge.state != EdgeState::Invalid) unite(edge.u, edge.v);
    }
  }

 private:
  void unite(NodeId a, NodeId b) noexcept {
    NodeId ra = component(a);
    NodeId rb = component(b);
    if (ra == rb) return;
    std::uint8_t& rank_a = rank_[static_cast<std::size_t>(ra)];
    std::uint8_t& rank_b = rank_[static_cast<std::size_t>(rb)];
    if (rank_a < rank_b) {
      parent_[static_cast<std::size_t>(ra)] = rb;
    } else if (rank_a > rank_b) {
      parent_[static_cast<std::size_t>(rb)] = ra;
    } else {
      parent_[static_cast<std::size_t>(rb)] = ra;
      ++rank_a;  // rank <= log2(MaxNodes) < 256
    }
    --component_count_;
  }

  std::array<RoadmapNode, MaxNodes> nodes_{};
  std::array<EdgeId, MaxNodes> head_{};
  mutable std::array<NodeId, MaxNodes> parent_{};
  std::array<std::uint8_t, MaxNodes> rank_{};
  std::array<RoadmapEdge, MaxEdges> edges_{};
  int node_count_ = 0;
  int edge_count_ = 0;
  int component_count_ = 0;
  int dimension_ = 0;
  int max_nodes_ = MaxNodes;
};

// The roadmap at the default capacities (config/capacities.hpp).
using DefaultRoadmap = Roadmap<kRoadmapNodes, kRoadmapEdges>;

}  // namespace handplan
