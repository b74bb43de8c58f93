#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <memory>
#include <set>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "graph_reference.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/roadmap.hpp"
#include "handplan/planner/search.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

DofVector config2(double x, double y) {
  DofVector q(2);
  q << x, y;
  return q;
}

// The bytes of an object, to prove that a refused call wrote nothing.
template <class T>
std::vector<unsigned char> bytes_of(const T& object) {
  std::vector<unsigned char> b(sizeof(T));
  std::memcpy(b.data(), &object, sizeof(T));
  return b;
}

struct GuardedTinyRoadmap {
  std::array<unsigned char, 64> before{};
  Roadmap<4, 3> map;
  std::array<unsigned char, 64> after{};
};

}  // namespace

TEST_CASE("a tiny roadmap returns CapacityExhausted and never writes past its end") {
  auto guarded = std::make_unique<GuardedTinyRoadmap>();
  guarded->before.fill(0xA5);
  guarded->after.fill(0x5A);
  Roadmap<4, 3>& map = guarded->map;

  for (int i = 0; i < 4; ++i) {
    NodeId id = kNoNode;
    REQUIRE(map.add_node(config2(0.1 * i, 0.2), i, 10 + i, &id) == Status::Ok);
    CHECK(id == i);
  }
  CHECK(map.nodes_full());
  CHECK(map.component_count() == 4);
  REQUIRE(map.add_edge(0, 1, 0.5) == Status::Ok);
  REQUIRE(map.add_edge(1, 2, 0.5, EdgeState::Valid) == Status::Ok);
  REQUIRE(map.connect(2, 3, EdgeState::Invalid) == Status::Ok);
  CHECK(map.edges_full());

  const std::vector<unsigned char> snapshot = bytes_of(map);
  NodeId node_id = 77;
  EdgeId edge_id = 77;
  CHECK(map.add_node(config2(0.9, 0.9), 0, 0, &node_id) == Status::CapacityExhausted);
  CHECK(map.add_edge(0, 3, 1.0, EdgeState::Unchecked, &edge_id) == Status::CapacityExhausted);
  CHECK(map.connect(0, 2, EdgeState::Valid, &edge_id) == Status::CapacityExhausted);
  CHECK(node_id == 77);
  CHECK(edge_id == 77);
  CHECK(bytes_of(map) == snapshot);
  for (unsigned char c : guarded->before) CHECK(c == 0xA5);
  for (unsigned char c : guarded->after) CHECK(c == 0x5A);

  CHECK(map.node_count() == 4);
  CHECK(map.edge_count() == 3);
  for (int i = 0; i < 4; ++i) {
    CHECK(map.config(i) == config2(0.1 * i, 0.2));
    CHECK(map.layer(i) == i);
    CHECK(map.tag(i) == 10 + i);
  }
  CHECK(map.edge(2).length == doctest::Approx(0.1));
  // 0-1-2 joined; 3 only through an Invalid edge.
  CHECK(map.component_count() == 2);
  CHECK(map.same_component(0, 2));
  CHECK_FALSE(map.same_component(0, 3));
}

TEST_CASE("the run-time node cap, clear() and reuse") {
  auto map = std::make_unique<Roadmap<8, 8>>();
  CHECK(map->max_nodes() == 8);
  CHECK(map->set_max_nodes(0) == Status::InvalidArgument);
  CHECK(map->set_max_nodes(9) == Status::InvalidArgument);
  REQUIRE(map->set_max_nodes(3) == Status::Ok);
  for (int i = 0; i < 3; ++i) REQUIRE(map->add_node(config2(i, 0)) == Status::Ok);
  CHECK(map->add_node(config2(5, 0)) == Status::CapacityExhausted);
  CHECK(map->set_max_nodes(2) == Status::InvalidArgument);  // below the current count
  CHECK(map->node_count() == 3);

  map->clear();
  CHECK(map->node_count() == 0);
  CHECK(map->edge_count() == 0);
  CHECK(map->component_count() == 0);
  CHECK(map->dimension() == 0);
  CHECK(map->max_nodes() == 3);  // clear keeps the cap
  DofVector q3(3);
  q3 << 0.1, 0.2, 0.3;
  REQUIRE(map->add_node(q3) == Status::Ok);  // a new dimension after clear
  REQUIRE(map->add_node(q3) == Status::Ok);
  CHECK(map->first_edge(0) == kNoEdge);
  CHECK(map->first_edge(1) == kNoEdge);
  REQUIRE(map->add_edge(0, 1, 0.0) == Status::Ok);  // zero length is fine
  CHECK(map->degree(0) == 1);
}

TEST_CASE("bad input is refused and changes nothing") {
  auto map = std::make_unique<Roadmap<8, 8>>();
  REQUIRE(map->add_node(config2(0, 0)) == Status::Ok);
  REQUIRE(map->add_node(config2(1, 0)) == Status::Ok);
  const std::vector<unsigned char> snapshot = bytes_of(*map);

  DofVector q3(3);
  q3 << 0, 0, 0;
  CHECK(map->add_node(q3) == Status::InvalidArgument);         // dimension differs
  CHECK(map->add_node(DofVector(0)) == Status::InvalidArgument);  // empty
  CHECK(map->add_node(config2(std::nan(""), 0)) == Status::InvalidArgument);
  CHECK(map->add_node(config2(std::numeric_limits<double>::infinity(), 0)) == Status::InvalidArgument);
  CHECK(map->add_edge(0, 0, 1.0) == Status::InvalidArgument);   // self-loop
  CHECK(map->add_edge(0, 2, 1.0) == Status::InvalidArgument);   // unknown node
  CHECK(map->add_edge(-1, 1, 1.0) == Status::InvalidArgument);
  CHECK(map->add_edge(0, 1, -0.5) == Status::InvalidArgument);
  CHECK(map->add_edge(0, 1, std::nan("")) == Status::InvalidArgument);
  CHECK(map->add_edge(0, 1, std::numeric_limits<double>::infinity()) == Status::InvalidArgument);
  CHECK(map->connect(0, 5) == Status::InvalidArgument);
  CHECK(bytes_of(*map) == snapshot);
  CHECK(map->find_edge(0, 1) == kNoEdge);
  CHECK(map->find_edge(0, 9) == kNoEdge);
}

TEST_CASE("adjacency lists match the edge list on random graphs") {
  const int cases = test::sweep_count(40);
  Rng rng(test::sweep_seed(11));
  auto map = std::make_unique<Roadmap<64, 256>>();
  for (int c = 0; c < cases; ++c) {
    const test::RandomGraph g = test::random_graph(rng, 64, 4, 0.2, false);
    REQUIRE(test::load_graph(*map, g));
    const int n = static_cast<int>(g.configs.size());
    REQUIRE(map->node_count() == n);
    REQUIRE(map->edge_count() == static_cast<int>(g.edges.size()));
    for (NodeId v = 0; v < n; ++v) {
      std::multiset<std::pair<int, int>> expected;  // (edge id, other end)
      for (std::size_t e = 0; e < g.edges.size(); ++e) {
        if (g.edges[e].u == v) expected.insert({static_cast<int>(e), g.edges[e].v});
        if (g.edges[e].v == v) expected.insert({static_cast<int>(e), g.edges[e].u});
      }
      std::multiset<std::pair<int, int>> got;
      for (EdgeId e = map->first_edge(v); e != kNoEdge; e = map->next_edge(e, v)) {
        got.insert({e, map->other_end(e, v)});
        if (got.size() > g.edges.size()) break;  // a cycle in the lists would loop forever
      }
      CHECK(got == expected);
      CHECK(map->degree(v) == static_cast<int>(expected.size()));
    }
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      const RoadmapEdge& edge = map->edge(static_cast<EdgeId>(e));
      CHECK(edge.u == g.edges[e].u);
      CHECK(edge.v == g.edges[e].v);
      CHECK(edge.length == g.edges[e].length);
      CHECK(edge.state == g.edges[e].state);
      const EdgeId found = map->find_edge(g.edges[e].u, g.edges[e].v);
      REQUIRE(found != kNoEdge);
      const RoadmapEdge& f = map->edge(found);
      CHECK(((f.u == edge.u && f.v == edge.v) || (f.u == edge.v && f.v == edge.u)));
    }
  }
}

namespace {
// Checks that the roadmap's components equal the BFS labels exactly.
template <class RoadmapT>
void check_components_equal(const RoadmapT& map, const std::vector<int>& label) {
  const int n = static_cast<int>(label.size());
  std::set<int> labels(label.begin(), label.end());
  CHECK(map.component_count() == static_cast<int>(labels.size()));
  for (int a = 0; a < n; ++a) {
    for (int b = a + 1; b < n; ++b) {
      CHECK(map.same_component(a, b) == (label[static_cast<std::size_t>(a)] == label[static_cast<std::size_t>(b)]));
    }
  }
}
}  // namespace

TEST_CASE("union-find components equal a BFS reference on random graphs") {
  const int cases = test::sweep_count(40);
  Rng rng(test::sweep_seed(12));
  auto map = std::make_unique<Roadmap<64, 256>>();
  for (int c = 0; c < cases; ++c) {
    test::RandomGraph g = test::random_graph(rng, 64, 2, 0.25, false);
    REQUIRE(test::load_graph(*map, g));
    const int n = static_cast<int>(g.configs.size());
    check_components_equal(*map, test::bfs_components(n, g.edges));

    // Invalidate some edges: components may only be coarser than the truth
    // until rebuilt, then exact again.
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (rng.uniform() < 0.3) {
        g.edges[e].state = EdgeState::Invalid;
        map->set_edge_state(static_cast<EdgeId>(e), EdgeState::Invalid);
      }
    }
    const std::vector<int> label = test::bfs_components(n, g.edges);
    for (int a = 0; a < n; ++a) {
      for (int b = a + 1; b < n; ++b) {
        if (label[static_cast<std::size_t>(a)] == label[static_cast<std::size_t>(b)]) CHECK(map->same_component(a, b));
      }
    }
    map->rebuild_components();
    check_components_equal(*map, label);

    // Re-validating an edge joins its endpoints' components again.
    for (std::size_t e = 0; e < g.edges.size(); ++e) {
      if (g.edges[e].state == EdgeState::Invalid && rng.uniform() < 0.5) {
        g.edges[e].state = EdgeState::Valid;
        map->set_edge_state(static_cast<EdgeId>(e), EdgeState::Valid);
      }
    }
    check_components_equal(*map, test::bfs_components(n, g.edges));
  }
}

TEST_CASE("roadmap operations allocate nothing") {
  REQUIRE(test::allocation_counting_available());
  auto map = std::make_unique<Roadmap<128, 512>>();
  Rng rng(test::sweep_seed(13));
  std::vector<DofVector> configs;
  for (int i = 0; i < 130; ++i) configs.push_back(test::random_config(rng, 16));
  long allocations = 0;
  int components = 0;
  Status overflow = Status::Ok;
  {
    test::CountAllocations counter;
    for (int round = 0; round < 2; ++round) {
      map->clear();
      for (int i = 0; i < 128; ++i) map->add_node(configs[static_cast<std::size_t>(i)], i % 8, round);
      overflow = map->add_node(configs[128]);
      for (int i = 0; i < 600; ++i) {
        const auto u = static_cast<NodeId>(rng.below(128));
        const auto v = static_cast<NodeId>((static_cast<std::uint32_t>(u) + 1 + rng.below(127)) % 128);
        map->connect(u, v, i % 5 == 0 ? EdgeState::Invalid : EdgeState::Unchecked);
      }
      for (EdgeId e = 0; e < map->edge_count(); e += 3) map->set_edge_state(e, EdgeState::Invalid);
      map->rebuild_components();
      components = map->component_count();
    }
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(overflow == Status::CapacityExhausted);
  CHECK(map->edge_count() == 512);
  CHECK(components >= 1);
}

TEST_CASE("memory footprint of the default roadmap, search workspace and paths") {
  // Documented in docs/ROADMAP.md; the payload is the node and edge buffers.
  const std::size_t per_node = sizeof(RoadmapNode) + sizeof(EdgeId) + sizeof(NodeId) + sizeof(std::uint8_t);
  const std::size_t payload = static_cast<std::size_t>(kRoadmapNodes) * per_node +
                              static_cast<std::size_t>(kRoadmapEdges) * sizeof(RoadmapEdge);
  MESSAGE("sizeof(DofVector) = " << sizeof(DofVector) << ", sizeof(RoadmapNode) = " << sizeof(RoadmapNode)
                                 << ", sizeof(RoadmapEdge) = " << sizeof(RoadmapEdge)
                                 << ", sizeof(DefaultRoadmap) = " << sizeof(DefaultRoadmap) << " bytes");
  CHECK(sizeof(DefaultRoadmap) >= payload);
  CHECK(sizeof(DefaultRoadmap) <= payload + 64);  // only counters and alignment on top
  CHECK(sizeof(RoadmapEdge) <= 32);

  // Search workspace: cost, parent, edge in, heap entry and heap slot per node.
  const std::size_t search_payload = static_cast<std::size_t>(kRoadmapNodes) *
      (sizeof(double) + sizeof(NodeId) + sizeof(EdgeId) + sizeof(IndexedMinHeap<1>::Entry) + sizeof(std::int32_t));
  MESSAGE("sizeof(DefaultGraphSearch) = " << sizeof(DefaultGraphSearch) << ", sizeof(DefaultNodePath) = "
                                          << sizeof(DefaultNodePath) << ", sizeof(DefaultWaypointPath) = "
                                          << sizeof(DefaultWaypointPath) << " bytes");
  CHECK(sizeof(DefaultGraphSearch) >= search_payload);
  CHECK(sizeof(DefaultGraphSearch) <= search_payload + 64);
  CHECK(sizeof(DefaultWaypointPath) <= static_cast<std::size_t>(kPathCapacity) * sizeof(DofVector) + 64);
}
