#include <doctest/doctest.h>

#include <array>
#include <cmath>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/roadmap.hpp"
#include "handplan/planner/search.hpp"
#include "handplan/planner/smoothing.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

// A 2-D toy world: the unit square with disc obstacles (no allocation).
struct Discs {
  std::array<double, 8> x{};
  std::array<double, 8> y{};
  std::array<double, 8> r{};
  int count = 0;
  bool operator()(const DofVector& q) const noexcept {
    if (q[0] < 0.0 || q[0] > 1.0 || q[1] < 0.0 || q[1] > 1.0) return false;
    for (int i = 0; i < count; ++i) {
      const double dx = q[0] - x[static_cast<std::size_t>(i)];
      const double dy = q[1] - y[static_cast<std::size_t>(i)];
      if (dx * dx + dy * dy <= r[static_cast<std::size_t>(i)] * r[static_cast<std::size_t>(i)]) return false;
    }
    return true;
  }
};

Discs random_discs(Rng& rng) {
  Discs d;
  d.count = 3 + static_cast<int>(rng.below(6));
  for (std::size_t i = 0; i < static_cast<std::size_t>(d.count); ++i) {
    d.x[i] = rng.uniform(0.15, 0.85);
    d.y[i] = rng.uniform(0.15, 0.85);
    d.r[i] = rng.uniform(0.04, 0.14);
  }
  return d;
}

DofVector point(double x, double y) {
  DofVector q(2);
  q << x, y;
  return q;
}

using GridMap = Roadmap<441, 4096>;
constexpr int kGrid = 21;  // 21 x 21 lattice, step 0.05

// A valid lattice path (8-connected, every edge checked by the local
// planner) between two random free lattice points, or an empty path.
template <std::size_t N>
void grid_path(Rng& rng, const Discs& world, GridMap& map, GraphSearch<441>& search, WaypointPath<N>& out) {
  out.clear();
  map.clear();
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) REQUIRE(map.add_node(point(0.05 * i, 0.05 * j)) == Status::Ok);
  }
  LocalPlanner<Discs> planner(world);
  auto id = [](int i, int j) { return static_cast<NodeId>(i * kGrid + j); };
  for (int i = 0; i < kGrid; ++i) {
    for (int j = 0; j < kGrid; ++j) {
      if (!planner.check_state(map.config(id(i, j)))) continue;
      const int di[4] = {1, 0, 1, 1};
      const int dj[4] = {0, 1, 1, -1};
      for (int k = 0; k < 4; ++k) {
        const int i2 = i + di[k];
        const int j2 = j + dj[k];
        if (i2 >= kGrid || j2 < 0 || j2 >= kGrid) continue;
        if (planner.check_segment(map.config(id(i, j)), map.config(id(i2, j2)))) {
          REQUIRE(map.connect(id(i, j), id(i2, j2), EdgeState::Valid) == Status::Ok);
        }
      }
    }
  }
  // Start near the left edge, goal near the right edge.
  const NodeId start = id(static_cast<int>(rng.below(3)), static_cast<int>(rng.below(kGrid)));
  const NodeId goal = id(kGrid - 1 - static_cast<int>(rng.below(3)), static_cast<int>(rng.below(kGrid)));
  if (!planner.check_state(map.config(start)) || !planner.check_state(map.config(goal))) return;
  NodePath<N> nodes;
  const SearchResult r = search.astar(map, start, goal, nodes);
  REQUIRE(r.status == Status::Ok);
  if (!r.found) return;
  REQUIRE(waypoints_from_nodes(map, nodes, out) == Status::Ok);
}

}  // namespace

TEST_CASE("shortcutting never lengthens a path and keeps every segment valid") {
  const int cases = test::sweep_count(40);
  Rng rng(test::sweep_seed(51));
  auto map = std::make_unique<GridMap>();
  auto search = std::make_unique<GraphSearch<441>>();
  auto path = std::make_unique<DefaultWaypointPath>();
  auto again = std::make_unique<DefaultWaypointPath>();
  int smoothed = 0;
  double saved = 0.0;
  for (int c = 0; c < cases; ++c) {
    const Discs world = random_discs(rng);
    grid_path(rng, world, *map, *search, *path);
    if (path->size() < 2) continue;
    LocalPlanner<Discs> check(world);
    REQUIRE(check.check_path(*path));  // the input is valid
    const DofVector start = (*path)[0];
    const DofVector goal = path->back();
    *again = *path;

    const std::uint64_t seed = rng.next_u64();
    Rng smoothing_rng(seed);
    LocalPlanner<Discs> planner(world);
    const double before = path_length(*path);
    const ShortcutResult r = shortcut_path(*path, planner, smoothing_rng, ShortcutOptions{200, 1e-9});
    REQUIRE(r.status == Status::Ok);
    CHECK(r.length_before == before);
    CHECK(r.length_after == path_length(*path));
    CHECK(r.length_after <= r.length_before);
    CHECK(r.checks == planner.checks());
    CHECK(r.attempts <= 200);
    CHECK((*path)[0] == start);
    CHECK(path->back() == goal);
    LocalPlanner<Discs> recheck(world);
    CHECK(recheck.check_path(*path));
    if (r.shortcuts > 0) {
      ++smoothed;
      CHECK(r.length_after < r.length_before);
    }
    saved += r.length_before - r.length_after;

    // Same seed, same input: the same path, bit for bit.
    Rng same(seed);
    LocalPlanner<Discs> planner2(world);
    const ShortcutResult r2 = shortcut_path(*again, planner2, same, ShortcutOptions{200, 1e-9});
    CHECK(r2.shortcuts == r.shortcuts);
    REQUIRE(again->size() == path->size());
    for (std::size_t i = 0; i < path->size(); ++i) CHECK((*again)[i] == (*path)[i]);
  }
  CHECK(smoothed > 0);
  CHECK(saved > 0.0);
}

TEST_CASE("a zigzag in free space gets strictly shorter, within a tiny buffer too") {
  Discs empty;
  LocalPlanner<Discs> planner(empty);
  Rng rng(test::sweep_seed(52));
  WaypointPath<5> path;
  for (int i = 0; i < 5; ++i) REQUIRE(path.push_back(point(0.1 + 0.2 * i, i % 2 == 0 ? 0.2 : 0.8)));
  const double before = path_length(path);
  const ShortcutResult r = shortcut_path(path, planner, rng, ShortcutOptions{100, 1e-9});
  CHECK(r.status == Status::Ok);
  CHECK(r.shortcuts > 0);
  CHECK(path_length(path) < before);
  CHECK(path.size() <= 5);
  CHECK(path[0] == point(0.1, 0.2));
  CHECK(path.back() == point(0.9, 0.2));
  // A straight two-waypoint path is left alone.
  WaypointPath<5> line;
  REQUIRE(line.push_back(point(0.1, 0.1)));
  REQUIRE(line.push_back(point(0.9, 0.9)));
  const ShortcutResult r_line = shortcut_path(line, planner, rng);
  CHECK(r_line.status == Status::Ok);
  CHECK(r_line.shortcuts == 0);
  CHECK(line.size() == 2);
  // Bad input.
  WaypointPath<5> nothing;
  CHECK(shortcut_path(nothing, planner, rng).status == Status::InvalidArgument);
  CHECK(shortcut_path(line, planner, rng, ShortcutOptions{-1, 1e-9}).status == Status::InvalidArgument);
}

TEST_CASE("shortcut smoothing allocates nothing") {
  REQUIRE(test::allocation_counting_available());
  Discs world;
  world.count = 1;
  world.x[0] = 0.5;
  world.y[0] = 0.5;
  world.r[0] = 0.2;
  // Around the disc on a square's sides, many waypoints per side.
  auto path = std::make_unique<DefaultWaypointPath>();
  for (int i = 0; i <= 40; ++i) REQUIRE(path->push_back(point(0.1 + 0.02 * i, 0.1)));
  for (int i = 1; i <= 40; ++i) REQUIRE(path->push_back(point(0.9, 0.1 + 0.02 * i)));
  LocalPlanner<Discs> planner(world);
  REQUIRE(planner.check_path(*path));
  Rng rng(test::sweep_seed(53));
  long allocations = 0;
  ShortcutResult r;
  {
    test::CountAllocations counter;
    r = shortcut_path(*path, planner, rng, ShortcutOptions{300, 1e-9});
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(r.status == Status::Ok);
  CHECK(r.shortcuts > 0);
  CHECK(r.length_after < r.length_before);
  LocalPlanner<Discs> recheck(world);
  CHECK(recheck.check_path(*path));
}

TEST_CASE("a smoothing run stops at its check budget, keeping a valid path no longer than before") {
  Rng world_rng(test::sweep_seed(54));
  auto map = std::make_unique<GridMap>();
  auto search = std::make_unique<GraphSearch<441>>();
  const int cases = test::sweep_count(20);
  int budgeted = 0;
  for (int c = 0; c < cases; ++c) {
    const Discs world = random_discs(world_rng);
    auto path = std::make_unique<DefaultWaypointPath>();
    grid_path(world_rng, world, *map, *search, *path);
    if (path->size() < 3) continue;
    for (std::int64_t budget : {1, 7, 50}) {
      CAPTURE(budget);
      auto copy = std::make_unique<DefaultWaypointPath>(*path);
      LocalPlanner<Discs> planner(world);
      Rng rng(static_cast<std::uint64_t>(c + 1));
      ShortcutOptions options{100000, 1e-9};
      options.max_checks = budget;
      const ShortcutResult r = shortcut_path(*copy, planner, rng, options);
      CHECK(r.status == Status::Ok);
      CHECK(r.checks <= budget);
      // The budget ended it, or every attempt was made without spending it.
      CHECK((r.checks == budget || r.attempts == 100000));
      if (r.checks == budget) ++budgeted;
      CHECK(r.length_after <= r.length_before + 1e-12);
      CHECK(planner.check_path(*copy));
    }
  }
  CHECK(budgeted > 0);
  Discs empty;
  LocalPlanner<Discs> planner(empty);
  WaypointPath<3> line;
  REQUIRE(line.push_back(point(0.1, 0.1)));
  REQUIRE(line.push_back(point(0.9, 0.9)));
  Rng rng(1);
  ShortcutOptions negative{5, 1e-9};
  negative.max_checks = -1;
  CHECK(shortcut_path(line, planner, rng, negative).status == Status::InvalidArgument);
}
