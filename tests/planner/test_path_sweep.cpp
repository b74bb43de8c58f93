// PathSweep (planner/path_sweep.hpp): the coarse-to-fine validation of a lazy
// search's candidate paths, against the local planner's edge-by-edge checks.
#include <doctest/doctest.h>

#include <cstring>
#include <memory>
#include <set>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/path_sweep.hpp"
#include "handplan/planner/search.hpp"
#include "lazy_check_fixtures.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

using TestMap = test::LazyTestMap;
using TestSearch = GraphSearch<TestMap::kMaxNodes>;
constexpr std::size_t kPath = 64;

}  // namespace

TEST_CASE("the path sweep gives each edge the local planner's verdict and checks no point twice") {
  const int cases = test::sweep_count(200);
  Rng rng(test::sweep_seed(61));
  auto map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  int blocked_total = 0, solved_total = 0, resumed_total = 0;
  for (int c = 0; c < cases; ++c) {
    CAPTURE(c);
    const test::LazyCase lc = test::random_lazy_case(rng, *map);
    std::vector<std::int8_t> verified(512, 0);
    std::vector<test::PointKey> seen;
    const test::RecordingBall valid{&lc.ball, &seen};
    PathSweep<kPath, test::RecordingBall> sweep;
    // The lazy search's loop: A*, sweep, until a path survives or none is left.
    NodePath<kPath> path;
    bool found = false;
    for (int round = 0; round < 600; ++round) {
      const SearchResult r = search->astar(*map, lc.start, lc.goal, path);
      REQUIRE(r.status == Status::Ok);
      if (!r.found) break;
      sweep.begin(valid, *map, path, [&](NodeId n) { return search->edge_into(n); }, lc.resolution,
                  verified.data());
      // Half the cases in allowances of one to three checks: the verdict must not depend on it.
      const std::int64_t allowance = c % 2 == 0 ? 0 : 1 + static_cast<std::int64_t>(rng.below(3));
      SegmentState st = SegmentState::Pending;
      int calls = 0;
      while ((st = sweep.advance(*map, allowance)) == SegmentState::Pending) ++calls;
      if (calls > 0) ++resumed_total;
      // Every edge of the path now Valid (Free), or the blocked one Invalid.
      for (std::size_t i = 1; i < path.size(); ++i) {
        const EdgeId e = search->edge_into(path[i]);
        LocalPlanner<test::PlainBall> local(test::PlainBall{&lc.ball}, lc.resolution);
        const bool free = local.check_segment(map->config(path[i - 1]), map->config(path[i]), false);
        if (st == SegmentState::Free) CHECK(map->edge_state(e) == EdgeState::Valid);
        if (map->edge_state(e) == EdgeState::Valid) CHECK(free);
        if (map->edge_state(e) == EdgeState::Invalid) CHECK_FALSE(free);
      }
      if (st == SegmentState::Blocked) {
        CHECK(map->edge_state(sweep.blocked_edge()) == EdgeState::Invalid);
        ++blocked_total;
        continue;
      }
      found = true;
      break;
    }
    // No point checked twice: the verified levels carry over between rounds.
    const std::set<test::PointKey> distinct(seen.begin(), seen.end());
    CHECK(distinct.size() == seen.size());
    CHECK(static_cast<std::int64_t>(seen.size()) == sweep.checks());
    // Every point is one the local planner checks on some roadmap edge.
    std::set<test::PointKey> planner_points;
    for (EdgeId e = 0; e < map->edge_count(); ++e) {
      std::vector<test::PointKey> pts;
      LocalPlanner<test::RecordingBall> local(test::RecordingBall{&lc.ball, &pts}, lc.resolution);
      SegmentProgress progress;
      local.begin_segment(progress, map->config(map->edge(e).u), map->config(map->edge(e).v), false);
      while (local.advance_segment(progress, 1) == SegmentState::Pending) {
      }
      // Also the reverse direction: a path may run an edge either way.
      LocalPlanner<test::RecordingBall> back(test::RecordingBall{&lc.ball, &pts}, lc.resolution);
      back.begin_segment(progress, map->config(map->edge(e).v), map->config(map->edge(e).u), false);
      while (back.advance_segment(progress, 1) == SegmentState::Pending) {
      }
      planner_points.insert(pts.begin(), pts.end());
    }
    for (const test::PointKey& k : seen) CHECK(planner_points.count(k) == 1);
    solved_total += found ? 1 : 0;
  }
  // The sweep exercised both outcomes and the resumption.
  CHECK(blocked_total > 0);
  CHECK(solved_total > 0);
  CHECK(resumed_total > 0);
}

TEST_CASE("the path sweep checks every edge's midpoint before any quarter point") {
  // A chain 0-1-2-3-4 along x, each edge 0.25 long (exact in binary);
  // resolution 0.07 -> depth 2 (midpoint, then the two quarter points).
  auto map = std::make_unique<TestMap>();
  for (int i = 0; i < 5; ++i) {
    DofVector q(2);
    q << 0.25 * i, 0.0;
    REQUIRE(map->add_node(q) == Status::Ok);
  }
  for (int i = 0; i < 4; ++i) REQUIRE(map->connect(i, i + 1) == Status::Ok);
  map->set_edge_state(map->find_edge(2, 3), EdgeState::Valid);  // known: skipped
  auto search = std::make_unique<TestSearch>();
  NodePath<kPath> path;
  REQUIRE(search->astar(*map, 0, 4, path).found);
  REQUIRE(path.size() == 5);
  test::Ball nothing;
  nothing.centre = DofVector::Constant(2, 10.0);
  std::vector<test::PointKey> seen;
  std::vector<std::int8_t> verified(512, 0);
  PathSweep<kPath, test::RecordingBall> sweep;
  sweep.begin(test::RecordingBall{&nothing, &seen}, *map, path, [&](NodeId n) { return search->edge_into(n); }, 0.07,
              verified.data());
  REQUIRE(sweep.advance(*map, 0) == SegmentState::Free);
  // 3 unchecked edges x (1 midpoint + 2 quarter points); the midpoints first, in path order.
  REQUIRE(seen.size() == 9);
  auto x_of = [](const test::PointKey& k) {
    double x;
    std::memcpy(&x, &k[0], sizeof x);
    return x;
  };
  const double expected[9] = {0.125, 0.375, 0.875, 0.0625, 0.1875, 0.3125, 0.4375, 0.8125, 0.9375};
  for (std::size_t i = 0; i < 9; ++i) CHECK(x_of(seen[i]) == expected[i]);  // exact in binary
  for (int i = 0; i < 4; ++i) CHECK(map->edge_state(map->find_edge(i, i + 1)) == EdgeState::Valid);
  for (int i = 0; i < 4; ++i) {
    const std::int8_t v = verified[static_cast<std::size_t>(map->find_edge(i, i + 1))];
    CHECK(v == (i == 2 ? 0 : 2));
  }

  // A blocked quarter point on the last edge, the same sweep begun again with
  // that validity: it stops there; the other edges had all their levels
  // checked, so they are Valid.
  for (int i = 0; i < 4; ++i) map->set_edge_state(map->find_edge(i, i + 1), EdgeState::Unchecked);
  std::fill(verified.begin(), verified.end(), std::int8_t{0});
  test::Ball at_last;
  at_last.centre = DofVector::Zero(2);
  at_last.centre[0] = 0.9375;
  at_last.radius = 0.01;
  seen.clear();
  REQUIRE(search->astar(*map, 0, 4, path).found);
  sweep.begin(test::RecordingBall{&at_last, &seen}, *map, path, [&](NodeId n) { return search->edge_into(n); }, 0.07,
              verified.data());
  REQUIRE(sweep.advance(*map, 0) == SegmentState::Blocked);
  CHECK(sweep.blocked_edge() == map->find_edge(3, 4));
  CHECK(map->edge_state(map->find_edge(3, 4)) == EdgeState::Invalid);
  CHECK(seen.size() == 4 + 8);  // 4 midpoints, then the quarter points up to 0.9375
  for (int i = 0; i < 3; ++i) {
    CHECK(map->edge_state(map->find_edge(i, i + 1)) == EdgeState::Valid);  // all its levels done
  }
}

TEST_CASE("the path sweep refuses a segment the local planner refuses, without checking it") {
  auto map = std::make_unique<TestMap>();
  DofVector a(2), b(2);
  a << 0.0, 0.0;
  b << 1.0, 0.0;
  REQUIRE(map->add_node(a) == Status::Ok);
  REQUIRE(map->add_node(b) == Status::Ok);
  REQUIRE(map->connect(0, 1) == Status::Ok);
  auto search = std::make_unique<TestSearch>();
  NodePath<kPath> path;
  REQUIRE(search->astar(*map, 0, 1, path).found);
  test::Ball nothing;
  nothing.centre = DofVector::Constant(2, 10.0);
  std::vector<test::PointKey> seen;
  std::vector<std::int8_t> verified(512, 0);
  PathSweep<kPath, test::RecordingBall> sweep;
  // 1 / 2^20 > 1e-7: deeper than kMaxBisectionDepth.
  sweep.begin(test::RecordingBall{&nothing, &seen}, *map, path, [&](NodeId n) { return search->edge_into(n); }, 1e-7,
              verified.data());
  CHECK(sweep.advance(*map, 0) == SegmentState::Blocked);
  CHECK(seen.empty());
  CHECK(map->edge_state(0) == EdgeState::Invalid);
}

TEST_CASE("the path sweep allocates nothing") {
  REQUIRE(test::allocation_counting_available());
  Rng rng(test::sweep_seed(62));
  auto map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  auto path = std::make_unique<NodePath<kPath>>();
  test::random_roadmap(rng, *map, 60, 240);
  const test::Ball ball = test::random_ball(rng);
  auto verified = std::make_unique<std::array<std::int8_t, 512>>();
  verified->fill(0);
  auto sweep = std::make_unique<PathSweep<kPath, test::PlainBall>>();
  long allocations = 0;
  int rounds = 0;
  {
    test::CountAllocations counter;
    for (; rounds < 600; ++rounds) {
      if (!search->astar(*map, 0, 59, *path).found) break;
      sweep->begin(test::PlainBall{&ball}, *map, *path, [&](NodeId n) noexcept { return search->edge_into(n); }, 0.02,
                   verified->data());
      if (sweep->advance(*map, 0) == SegmentState::Free) break;
    }
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(rounds > 0);
}
