// The world of the lazy-check tests (test_edge_walk.cpp, test_path_sweep.cpp):
// seeded random roadmaps in [0,1]^3 and a hidden truth, a point blocked inside
// a ball, as a validity functor that can record every point it is asked
// about (bit patterns), so that a test can compare the points, and their
// order, that two checkers visit. Test code: allocates freely, except
// PlainBall.
#pragma once

#include <cstdint>
#include <vector>

#include "handplan/planner/rng.hpp"
#include "handplan/planner/roadmap.hpp"

namespace handplan::test {

// The lazy-check tests' roadmap.
using LazyTestMap = Roadmap<64, 512>;

struct Ball {
  DofVector centre;
  double radius = 0.0;
  bool free(const DofVector& q) const noexcept { return (q - centre).norm() > radius; }
};

// Centre uniform in [0,1)^3, then radius uniform in [0.05, 0.35).
Ball random_ball(Rng& rng);

// A point's coordinates, bit for bit.
using PointKey = std::vector<std::uint64_t>;
PointKey key_of(const DofVector& q);

// The ball's verdict; every point asked about goes to *seen (if set).
struct RecordingBall {
  const Ball* ball = nullptr;
  std::vector<PointKey>* seen = nullptr;
  bool operator()(const DofVector& q) const;
};

// The ball's verdict, allocation-free (for the allocation-counting tests).
struct PlainBall {
  const Ball* ball = nullptr;
  bool operator()(const DofVector& q) const noexcept { return ball->free(q); }
};

// `nodes` random configurations in [0,1)^3 and `edges` random draws of an edge
// between two different nodes (a pair drawn again adds nothing).
void random_roadmap(Rng& rng, LazyTestMap& map, int nodes, int edges);

// One case of the lazy-check sweeps: in `map`, 2 to 41 nodes and three edge
// draws per node; a random ball; a resolution uniform in [0.01, 0.1); the
// query from node 0 to the last node.
struct LazyCase {
  Ball ball;
  double resolution = 0.0;
  NodeId start = 0;
  NodeId goal = 0;
};
LazyCase random_lazy_case(Rng& rng, LazyTestMap& map);

}  // namespace handplan::test
