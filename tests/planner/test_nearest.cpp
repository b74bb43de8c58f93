#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <utility>
#include <vector>

#include "alloc_counter.hpp"
#include "graph_reference.hpp"
#include "handplan/planner/nearest.hpp"
#include "test_support.hpp"

using namespace handplan;

TEST_CASE("k_nearest equals a sorted brute force over the accepted nodes") {
  const int cases = test::sweep_count(60);
  Rng rng(test::sweep_seed(41));
  using Map = Roadmap<200, 8>;
  auto map = std::make_unique<Map>();
  for (int c = 0; c < cases; ++c) {
    map->clear();
    const int dim = 1 + static_cast<int>(rng.below(8));
    const int n = static_cast<int>(rng.below(200));
    for (int i = 0; i < n; ++i) {
      DofVector q = test::random_config(rng, dim);
      if (i > 0 && rng.uniform() < 0.1) q = map->config(static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(i))));  // ties
      REQUIRE(map->add_node(q, static_cast<std::int32_t>(rng.below(10))) == Status::Ok);
    }
    const DofVector query = test::random_config(rng, dim);
    const auto k = static_cast<std::size_t>(rng.below(kNearestCapacity + 1));
    const auto layer = static_cast<std::int32_t>(rng.below(10));
    const double radius = rng.uniform() < 0.5 ? std::numeric_limits<double>::infinity() : rng.uniform(0.1, 1.0);

    std::vector<std::pair<double, NodeId>> reference;
    for (NodeId i = 0; i < n; ++i) {
      if (map->layer(i) < layer - 1 || map->layer(i) > layer + 1) continue;
      const double d = (map->config(i) - query).norm();
      if (d <= radius) reference.emplace_back(d, i);
    }
    std::sort(reference.begin(), reference.end());
    if (reference.size() > k) reference.resize(k);

    DefaultNeighborList out;
    const Status s = k_nearest(*map, query, k, out, LayerWindow<Map>{map.get(), layer - 1, layer + 1}, radius);
    REQUIRE(s == Status::Ok);
    REQUIRE(out.size() == reference.size());
    for (std::size_t i = 0; i < out.size(); ++i) {
      CHECK(out[i].id == reference[i].second);
      CHECK(out[i].distance == reference[i].first);
    }
  }
}

TEST_CASE("k_nearest refuses a k beyond its buffer and a query of the wrong size") {
  auto map = std::make_unique<Roadmap<8, 8>>();
  DofVector q(2);
  q << 0.5, 0.5;
  REQUIRE(map->add_node(q) == Status::Ok);
  NeighborList<4> out;
  CHECK(k_nearest(*map, q, 5, out) == Status::InvalidArgument);
  DofVector q3(3);
  q3 << 0.5, 0.5, 0.5;
  CHECK(k_nearest(*map, q3, 2, out) == Status::InvalidArgument);
  CHECK(out.empty());
  CHECK(k_nearest(*map, q, 0, out) == Status::Ok);
  CHECK(out.empty());
  CHECK(k_nearest(*map, q, 4, out) == Status::Ok);
  REQUIRE(out.size() == 1);
  CHECK(out[0].id == 0);
  CHECK(out[0].distance == 0.0);
}

TEST_CASE("k_nearest allocates nothing") {
  REQUIRE(test::allocation_counting_available());
  Rng rng(test::sweep_seed(42));
  auto map = std::make_unique<Roadmap<1024, 8>>();
  for (int i = 0; i < 1024; ++i) REQUIRE(map->add_node(test::random_config(rng, kMaxDofs), i % 16) == Status::Ok);
  const DofVector query = test::random_config(rng, kMaxDofs);
  DefaultNeighborList out;
  long allocations = 0;
  Status s = Status::InvalidArgument;
  {
    test::CountAllocations counter;
    s = k_nearest(*map, query, kNearestCapacity, out, LayerWindow<Roadmap<1024, 8>>{map.get(), 3, 5});
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(s == Status::Ok);
  CHECK(out.size() == static_cast<std::size_t>(kNearestCapacity));
  for (const Neighbor& nb : out) CHECK((map->layer(nb.id) >= 3 && map->layer(nb.id) <= 5));
}
