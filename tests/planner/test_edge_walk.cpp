// EdgeWalk (planner/edge_walk.hpp): the edge-by-edge validation of a lazy
// search's candidate paths, resumable, against lazy A* with the local planner
// (tests/support/lazy_astar_reference.hpp: the same order, not resumable) on
// seeded random roadmaps.
#include <doctest/doctest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/planner/edge_walk.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/search.hpp"
#include "lazy_astar_reference.hpp"
#include "lazy_check_fixtures.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {
namespace walk_test {

using TestMap = test::LazyTestMap;
using TestSearch = GraphSearch<TestMap::kMaxNodes>;
constexpr std::size_t kPath = 64;

}  // namespace walk_test
}  // namespace

TEST_CASE("the edge walk checks lazy_astar's points in lazy_astar's order, however it is paused") {
  using namespace walk_test;
  // At least 50 cases whatever the sweep count: the outcome checks at the end
  // need both a found and an unfound path among them.
  const int cases = std::max(50, test::sweep_count(200));
  Rng rng(test::sweep_seed(67));
  auto map = std::make_unique<TestMap>();
  auto ref_map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  auto ref_search = std::make_unique<TestSearch>();
  int found_total = 0, blocked_total = 0, paused_total = 0;
  for (int c = 0; c < cases; ++c) {
    CAPTURE(c);
    const test::LazyCase lc = test::random_lazy_case(rng, *map);
    *ref_map = *map;

    // The reference: lazy A* with the local planner, each edge in full.
    std::vector<test::PointKey> ref_seen, seen;
    LocalPlanner<test::RecordingBall> ref_local(test::RecordingBall{&lc.ball, &ref_seen}, lc.resolution);
    NodePath<kPath> ref_path, path;
    const test::LazySearchResult ref = test::lazy_astar(
        *ref_search, *ref_map, lc.start, lc.goal, ref_path,
        [&](const DofVector& a, const DofVector& b) { return ref_local.check_segment(a, b, false); });
    REQUIRE(ref.status == Status::Ok);

    // The walk in a lazy search's loop; half the cases in allowances of one to three checks.
    const test::RecordingBall valid{&lc.ball, &seen};
    EdgeWalk<kPath, test::RecordingBall> walk;
    const std::int64_t allowance = c % 2 == 0 ? 0 : 1 + static_cast<std::int64_t>(rng.below(3));
    bool found = false;
    for (int round = 0; round < 2000; ++round) {
      const SearchResult r = search->astar(*map, lc.start, lc.goal, path);
      REQUIRE(r.status == Status::Ok);
      if (!r.found) break;
      walk.begin(valid, path, [&](NodeId n) { return search->edge_into(n); }, lc.resolution);
      SegmentState st = SegmentState::Pending;
      while ((st = walk.advance(*map, allowance)) == SegmentState::Pending) ++paused_total;
      if (st == SegmentState::Blocked) {
        CHECK(map->edge_state(walk.blocked_edge()) == EdgeState::Invalid);
        ++blocked_total;
        continue;
      }
      found = true;
      break;
    }
    CHECK(found == ref.found);
    found_total += found ? 1 : 0;
    if (found && ref.found) {
      REQUIRE(path.size() == ref_path.size());
      for (std::size_t i = 0; i < path.size(); ++i) CHECK(path[i] == ref_path[i]);
    }
    CHECK(seen == ref_seen);
    for (EdgeId e = 0; e < map->edge_count(); ++e) CHECK(map->edge_state(e) == ref_map->edge_state(e));
  }
  // The sweep exercised every outcome.
  CHECK(found_total > 0);
  CHECK(found_total < cases);
  CHECK(blocked_total > 0);
  CHECK(paused_total > 0);
}

TEST_CASE("the edge walk asks before each edge and leaves an edge it may not check unchecked") {
  using namespace walk_test;
  auto map = std::make_unique<TestMap>();
  // A chain 0 - 1 - 2 - 3 along x, all free.
  for (int i = 0; i < 4; ++i) {
    DofVector q(3);
    q << 0.2 * i, 0.5, 0.5;
    REQUIRE(map->add_node(q) == Status::Ok);
  }
  for (int i = 0; i < 3; ++i) REQUIRE(map->connect(static_cast<NodeId>(i), static_cast<NodeId>(i + 1)) == Status::Ok);
  test::Ball far;
  far.centre = DofVector::Constant(3, 5.0);
  far.radius = 0.1;
  auto search = std::make_unique<TestSearch>();
  NodePath<kPath> path;
  REQUIRE(search->astar(*map, 0, 3, path).found);
  std::vector<test::PointKey> seen;
  EdgeWalk<kPath, test::RecordingBall> walk;
  walk.begin(test::RecordingBall{&far, &seen}, path, [&](NodeId n) { return search->edge_into(n); }, 0.05);
  int asked = 0;
  bool allow = false;
  const auto before = [&]() {
    ++asked;
    return allow;
  };
  CHECK(walk.advance(*map, 0, before) == SegmentState::Pending);
  CHECK(asked == 1);
  CHECK(seen.empty());
  CHECK(map->edge_state(search->edge_into(1)) == EdgeState::Unchecked);
  allow = true;
  // One edge per call, each asked about once, then Free without asking.
  CHECK(walk.advance(*map, 0, before) == SegmentState::Pending);
  CHECK(map->edge_state(search->edge_into(1)) == EdgeState::Valid);
  CHECK(walk.advance(*map, 0, before) == SegmentState::Pending);
  CHECK(walk.advance(*map, 0, before) == SegmentState::Pending);
  CHECK(asked == 4);
  CHECK(walk.advance(*map, 0, before) == SegmentState::Free);
  CHECK(asked == 4);
  CHECK_FALSE(seen.empty());

  // The same walk, begun again with a ball on edge 1 - 2: it checks with that
  // validity, not the first one.
  for (int i = 1; i < 4; ++i) map->set_edge_state(search->edge_into(static_cast<NodeId>(i)), EdgeState::Unchecked);
  test::Ball on_middle;
  on_middle.centre = DofVector::Constant(3, 0.5);
  on_middle.centre[0] = 0.3;
  on_middle.radius = 0.05;
  std::vector<test::PointKey> seen_again;
  const std::size_t seen_before = seen.size();
  walk.begin(test::RecordingBall{&on_middle, &seen_again}, path, [&](NodeId n) { return search->edge_into(n); }, 0.05);
  SegmentState st = SegmentState::Pending;
  while ((st = walk.advance(*map, 0)) == SegmentState::Pending) {
  }
  CHECK(st == SegmentState::Blocked);
  CHECK(walk.blocked_edge() == search->edge_into(2));
  CHECK(seen.size() == seen_before);
  CHECK_FALSE(seen_again.empty());
}

TEST_CASE("the edge walk allocates nothing") {
  using namespace walk_test;
  REQUIRE(test::allocation_counting_available());
  Rng rng(5);
  auto map = std::make_unique<TestMap>();
  auto search = std::make_unique<TestSearch>();
  test::random_roadmap(rng, *map, 40, 120);
  test::Ball ball;
  ball.centre = DofVector::Constant(3, 0.5);
  ball.radius = 0.2;
  auto walk = std::make_unique<EdgeWalk<kPath, test::PlainBall>>();
  auto path = std::make_unique<NodePath<kPath>>();
  int rounds = 0;
  test::CountAllocations counter;
  for (; rounds < 500; ++rounds) {
    const SearchResult r = search->astar(*map, 0, 39, *path);
    if (r.status != Status::Ok || !r.found) break;
    walk->begin(test::PlainBall{&ball}, *path, [&](NodeId n) noexcept { return search->edge_into(n); }, 0.02);
    SegmentState st = SegmentState::Pending;
    while ((st = walk->advance(*map, 2)) == SegmentState::Pending) {
    }
    if (st == SegmentState::Free) break;
  }
  CHECK(counter.count() == 0);
  CHECK(rounds > 0);
}
