#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <set>
#include <unordered_map>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "graph_reference.hpp"
#include "handplan/planner/min_heap.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/search.hpp"
#include "lazy_astar_reference.hpp"
#include "test_support.hpp"

using namespace handplan;

// GCC 12 -O3 warns that the tail of a fixed-max-size Eigen vector "may be used
// uninitialized" after inlining a vectorized dot product over a short vector
// (a false positive: Eigen reads only size() entries).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace {

using TestMap = Roadmap<64, 512>;
using TestSearch = GraphSearch<TestMap::kMaxNodes>;

// A returned path must run start..goal along edges that are not Invalid,
// through the edges the search reports, and its lengths must add up to cost.
template <std::size_t N>
void check_path_shape(const TestMap& map, const TestSearch& search, const NodePath<N>& path, NodeId start,
                      NodeId goal, double cost) {
  REQUIRE(path.size() >= 1);
  CHECK(path[0] == start);
  CHECK(path.back() == goal);
  double sum = 0.0;
  for (std::size_t i = 1; i < path.size(); ++i) {
    const EdgeId e = search.edge_into(path[i]);
    REQUIRE(map.has_edge(e));
    const RoadmapEdge& edge = map.edge(e);
    CHECK(edge.state != EdgeState::Invalid);
    CHECK(((edge.u == path[i - 1] && edge.v == path[i]) || (edge.v == path[i - 1] && edge.u == path[i])));
    sum += edge.length;
  }
  CHECK(sum == cost);  // summed in the same order as the search did
}

// The lazy tests' hidden truth: an edge is free unless its midpoint lies in a
// ball (symmetric in its ends, bit for bit).
struct BallBlocksMidpoint {
  bool operator()(const DofVector& a, const DofVector& b) const noexcept {
    DofVector mid = 0.5 * (a + b);
    mid.array() -= 0.5;
    return mid.norm() > 0.3;
  }
};

}  // namespace

TEST_CASE("the indexed heap pops in key order and supports decrease-key") {
  const int cases = test::sweep_count(30);
  Rng rng(test::sweep_seed(21));
  auto heap = std::make_unique<IndexedMinHeap<50>>();
  CHECK_FALSE(heap->push(-1, 0.0));
  CHECK_FALSE(heap->push(50, 0.0));
  for (int c = 0; c < cases; ++c) {
    heap->reset(50);
    std::map<int, double> reference;  // item -> key
    for (int op = 0; op < 400; ++op) {
      const double r = rng.uniform();
      if (r < 0.6) {
        const auto item = static_cast<std::int32_t>(rng.below(50));
        const double key = std::floor(rng.uniform() * 20.0);  // ties on purpose
        REQUIRE(heap->push(item, key));
        auto it = reference.find(item);
        if (it == reference.end()) {
          reference[item] = key;
        } else if (key < it->second) {
          it->second = key;
        }
      } else if (!reference.empty()) {
        std::pair<double, int> best{1e300, 0};
        for (const auto& [item, key] : reference) best = std::min(best, std::make_pair(key, item));
        const IndexedMinHeap<50>::Entry e = heap->pop();
        CHECK(e.key == best.first);
        CHECK(e.item == best.second);
        reference.erase(best.second);
      }
      REQUIRE(heap->size() == static_cast<int>(reference.size()));
      for (const auto& [item, key] : reference) {
        CHECK(heap->contains(item));
        CHECK(heap->key_of(item) == key);
      }
    }
  }
  // Full to capacity, every item once: pops come out sorted.
  heap->reset(50);
  for (int i = 0; i < 50; ++i) REQUIRE(heap->push(i, static_cast<double>((i * 37) % 50)));
  CHECK(heap->size() == heap->capacity());
  double last = -1.0;
  while (!heap->empty()) {
    const double k = heap->pop().key;
    CHECK(k > last);
    last = k;
  }
}

TEST_CASE("A* and Dijkstra equal a Bellman-Ford reference on random graphs") {
  const int cases = test::sweep_count(60);
  Rng rng(test::sweep_seed(22));
  auto map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  int found_count = 0;
  int unreachable_count = 0;
  for (int c = 0; c < cases; ++c) {
    const bool euclidean = (c % 2) == 0;
    const test::RandomGraph g = test::random_graph(rng, 64, 3, 0.2, euclidean);
    REQUIRE(test::load_graph(*map, g));
    const int n = static_cast<int>(g.configs.size());
    const auto start = static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(n)));
    const std::vector<double> reference = test::bellman_ford(n, g.edges, start);
    for (NodeId goal = 0; goal < n; ++goal) {
      NodePath<64> path;
      // A* with the Euclidean heuristic is only optimal for Euclidean lengths.
      const SearchResult r = euclidean ? search->astar(*map, start, goal, path)
                                       : search->dijkstra(*map, start, goal, path);
      REQUIRE(r.status == Status::Ok);
      const double expected = reference[static_cast<std::size_t>(goal)];
      CHECK(r.found == std::isfinite(expected));
      if (!r.found) {
        CHECK(path.empty());
        ++unreachable_count;
        continue;
      }
      ++found_count;
      CHECK(r.cost == doctest::Approx(expected).epsilon(1e-12));
      check_path_shape(*map, *search, path, start, goal, r.cost);
    }
  }
  // The sweep exercised both outcomes.
  CHECK(found_count > 0);
  CHECK(unreachable_count > 0);
}

TEST_CASE("A* stays optimal with an admissible but inconsistent heuristic") {
  const int cases = test::sweep_count(30);
  Rng rng(test::sweep_seed(23));
  auto map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  for (int c = 0; c < cases; ++c) {
    const test::RandomGraph g = test::random_graph(rng, 64, 3, 0.1, false);
    REQUIRE(test::load_graph(*map, g));
    const int n = static_cast<int>(g.configs.size());
    const auto start = static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(n)));
    const auto goal = static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(n)));
    const std::vector<double> to_goal = test::bellman_ford(n, g.edges, goal);
    const std::vector<double> from_start = test::bellman_ford(n, g.edges, start);
    // h(node) = a random fraction of its true distance to the goal.
    std::unordered_map<double, double> h_by_first_coordinate;
    for (int i = 0; i < n; ++i) {
      const double d = to_goal[static_cast<std::size_t>(i)];
      h_by_first_coordinate[g.configs[static_cast<std::size_t>(i)][0]] = std::isfinite(d) ? rng.uniform() * d : 0.0;
    }
    auto heuristic = [&](const DofVector& q, const DofVector&) { return h_by_first_coordinate.at(q[0]); };
    NodePath<64> path;
    const SearchResult r = search->astar(*map, start, goal, path, heuristic);
    REQUIRE(r.status == Status::Ok);
    const double expected = from_start[static_cast<std::size_t>(goal)];
    CHECK(r.found == std::isfinite(expected));
    if (r.found) {
      CHECK(r.cost == doctest::Approx(expected).epsilon(1e-12));
      check_path_shape(*map, *search, path, start, goal, r.cost);
    }
  }
}

TEST_CASE("search edge cases: start == goal, bad ids, a path buffer too small") {
  auto map = std::make_unique<TestMap>();
  for (int i = 0; i < 10; ++i) {
    DofVector q(1);
    q << 0.1 * i;
    REQUIRE(map->add_node(q) == Status::Ok);
    if (i > 0) REQUIRE(map->connect(i - 1, i) == Status::Ok);
  }
  auto search = std::make_unique<TestSearch>();
  NodePath<4> small;
  SearchResult r = search->astar(*map, 3, 3, small);
  CHECK(r.status == Status::Ok);
  CHECK(r.found);
  CHECK(r.cost == 0.0);
  REQUIRE(small.size() == 1);
  CHECK(small[0] == 3);

  r = search->astar(*map, 0, 10, small);
  CHECK(r.status == Status::InvalidArgument);
  r = search->astar(*map, -1, 2, small);
  CHECK(r.status == Status::InvalidArgument);

  r = search->astar(*map, 0, 9, small);  // needs 10 slots
  CHECK(r.status == Status::CapacityExhausted);
  CHECK(r.found);
  CHECK(small.empty());
  r = search->astar(*map, 0, 3, small);  // exactly 4 slots
  CHECK(r.status == Status::Ok);
  CHECK(small.size() == 4);

  // An Invalid edge cuts the chain.
  map->set_edge_state(map->find_edge(4, 5), EdgeState::Invalid);
  NodePath<16> path;
  r = search->astar(*map, 0, 9, path);
  CHECK(r.status == Status::Ok);
  CHECK_FALSE(r.found);
  CHECK(path.empty());
}

// Lazy A* (tests/support/lazy_astar_reference.hpp) is the reference of the
// planners' lazy edge orders (test_edge_walk.cpp): here it is proven itself.
TEST_CASE("lazy A* finds the shortest path over the truly valid edges") {
  const int cases = std::max(10, test::sweep_count(60));  // >= 10: the re-search must happen (with 3 it may not)
  Rng rng(test::sweep_seed(24));
  auto map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  const BallBlocksMidpoint truth;
  int invalidated_total = 0;
  for (int c = 0; c < cases; ++c) {
    test::RandomGraph g = test::random_graph(rng, 64, 4, 0.0, true);
    // Some edges start Valid (true ones only): lazy search must trust them.
    for (test::RefEdge& e : g.edges) {
      const bool ok = truth(g.configs[static_cast<std::size_t>(e.u)], g.configs[static_cast<std::size_t>(e.v)]);
      if (ok && rng.uniform() < 0.2) e.state = EdgeState::Valid;
    }
    REQUIRE(test::load_graph(*map, g));
    const int n = static_cast<int>(g.configs.size());
    std::vector<test::RefEdge> true_edges = g.edges;
    for (test::RefEdge& e : true_edges) {
      if (!truth(g.configs[static_cast<std::size_t>(e.u)], g.configs[static_cast<std::size_t>(e.v)])) {
        e.state = EdgeState::Invalid;
      }
    }
    const auto start = static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(n)));
    const auto goal = static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(n)));
    const std::vector<double> reference = test::bellman_ford(n, true_edges, start);

    int validator_calls = 0;
    auto validator = [&](const DofVector& a, const DofVector& b) {
      ++validator_calls;
      return truth(a, b);
    };
    NodePath<64> path;
    const test::LazySearchResult r = test::lazy_astar(*search, *map, start, goal, path, validator);
    REQUIRE(r.status == Status::Ok);
    CHECK_FALSE(r.round_limit);
    CHECK(r.edges_checked == validator_calls);
    CHECK(r.rounds == r.edges_invalidated + 1);
    CHECK(r.rounds <= map->edge_count() + 1);
    invalidated_total += r.edges_invalidated;
    const double expected = reference[static_cast<std::size_t>(goal)];
    CHECK(r.found == std::isfinite(expected));
    if (r.found) {
      CHECK(r.cost == doctest::Approx(expected).epsilon(1e-12));
      check_path_shape(*map, *search, path, start, goal, r.cost);
      for (std::size_t i = 1; i < path.size(); ++i) {
        CHECK(map->edge_state(search->edge_into(path[i])) == EdgeState::Valid);
      }
    }
    // Marks agree with the truth; untouched edges stay as they were.
    for (EdgeId e = 0; e < map->edge_count(); ++e) {
      const test::RefEdge& t = true_edges[static_cast<std::size_t>(e)];
      const EdgeState s = map->edge_state(e);
      if (s == EdgeState::Valid) CHECK(t.state != EdgeState::Invalid);
      if (s == EdgeState::Invalid) CHECK(t.state == EdgeState::Invalid);
      if (g.edges[static_cast<std::size_t>(e)].state == EdgeState::Valid) CHECK(s == EdgeState::Valid);
    }
  }
  CHECK(invalidated_total > 0);  // the sweep did re-search
}

TEST_CASE("lazy A* stops at max_rounds") {
  // Two routes 0-1-3 (short, blocked) and 0-2-3 (long, free).
  auto map = std::make_unique<TestMap>();
  const double xs[4][2] = {{0.0, 0.0}, {0.5, 0.1}, {0.5, 0.9}, {1.0, 0.0}};
  for (const auto& x : xs) {
    DofVector q(2);
    q << x[0], x[1];
    REQUIRE(map->add_node(q) == Status::Ok);
  }
  REQUIRE(map->connect(0, 1) == Status::Ok);
  REQUIRE(map->connect(1, 3) == Status::Ok);
  REQUIRE(map->connect(0, 2) == Status::Ok);
  REQUIRE(map->connect(2, 3) == Status::Ok);
  auto blocked_near_axis = [](const DofVector& a, const DofVector& b) { return a[1] + b[1] > 0.5; };
  auto search = std::make_unique<TestSearch>();
  NodePath<8> path;
  test::LazySearchResult r = test::lazy_astar(*search, *map, 0, 3, path, blocked_near_axis, 1);
  CHECK(r.round_limit);
  CHECK_FALSE(r.found);
  CHECK(path.empty());
  CHECK(r.edges_invalidated == 1);
  r = test::lazy_astar(*search, *map, 0, 3, path, blocked_near_axis);  // resumes with the marks kept
  CHECK(r.found);
  CHECK_FALSE(r.round_limit);
  REQUIRE(path.size() == 3);
  CHECK(path[1] == 2);
}

TEST_CASE("search and lazy search allocate nothing") {
  REQUIRE(test::allocation_counting_available());
  Rng rng(test::sweep_seed(25));
  using BigMap = Roadmap<512, 4096>;
  auto map = std::make_unique<BigMap>();
  auto search = std::make_unique<GraphSearch<BigMap::kMaxNodes>>();
  auto path = std::make_unique<DefaultNodePath>();
  auto waypoints = std::make_unique<DefaultWaypointPath>();
  for (int i = 0; i < 512; ++i) REQUIRE(map->add_node(test::random_config(rng, 3)) == Status::Ok);
  for (int i = 0; i < 4096; ++i) {
    const auto u = static_cast<NodeId>(rng.below(512));
    const auto v = static_cast<NodeId>((static_cast<std::uint32_t>(u) + 1 + rng.below(511)) % 512);
    REQUIRE(map->connect(u, v) == Status::Ok);
  }
  long allocations = 0;
  SearchResult plain;
  test::LazySearchResult lazy;
  Status converted = Status::InvalidArgument;
  {
    test::CountAllocations counter;
    plain = search->astar(*map, 0, 511, *path);
    lazy = test::lazy_astar(*search, *map, 0, 511, *path, BallBlocksMidpoint{});
    converted = waypoints_from_nodes(*map, *path, *waypoints);
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(plain.status == Status::Ok);
  CHECK(lazy.status == Status::Ok);
  CHECK(converted == Status::Ok);
  CHECK(waypoints->size() == path->size());
}
