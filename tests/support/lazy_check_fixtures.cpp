#include "lazy_check_fixtures.hpp"

#include <doctest/doctest.h>

#include <cstddef>
#include <cstring>

#include "random_config.hpp"

namespace handplan::test {

Ball random_ball(Rng& rng) {
  Ball b;
  b.centre = random_config(rng, 3);
  b.radius = rng.uniform(0.05, 0.35);
  return b;
}

PointKey key_of(const DofVector& q) {
  PointKey k(static_cast<std::size_t>(q.size()));
  for (int i = 0; i < q.size(); ++i) std::memcpy(&k[static_cast<std::size_t>(i)], &q[i], sizeof(double));
  return k;
}

bool RecordingBall::operator()(const DofVector& q) const {
  if (seen != nullptr) seen->push_back(key_of(q));
  return ball->free(q);
}

void random_roadmap(Rng& rng, LazyTestMap& map, int nodes, int edges) {
  map.clear();
  for (int i = 0; i < nodes; ++i) REQUIRE(map.add_node(random_config(rng, 3)) == Status::Ok);
  for (int i = 0; i < edges; ++i) {
    const auto u = static_cast<NodeId>(rng.below(static_cast<std::uint32_t>(nodes)));
    const auto v = static_cast<NodeId>((static_cast<std::uint32_t>(u) + 1 +
                                        rng.below(static_cast<std::uint32_t>(nodes - 1))) %
                                       static_cast<std::uint32_t>(nodes));
    if (map.find_edge(u, v) == kNoEdge) REQUIRE(map.connect(u, v) == Status::Ok);
  }
}

LazyCase random_lazy_case(Rng& rng, LazyTestMap& map) {
  const int nodes = 2 + static_cast<int>(rng.below(40));
  random_roadmap(rng, map, nodes, 3 * nodes);
  LazyCase lc;
  lc.ball = random_ball(rng);
  lc.resolution = rng.uniform(0.01, 0.1);
  lc.start = 0;
  lc.goal = static_cast<NodeId>(nodes - 1);
  return lc;
}

}  // namespace handplan::test
