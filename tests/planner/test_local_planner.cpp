#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include "alloc_counter.hpp"
#include "graph_reference.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/path.hpp"
#include "test_support.hpp"

using namespace handplan;

// GCC 12 -O3 warns that the tail of a fixed-max-size Eigen vector "may be used
// uninitialized" after inlining a vectorized dot product over a short vector
// (a false positive: Eigen reads only size() entries).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace {

// Records every configuration it is asked about; all are valid.
struct Recorder {
  std::vector<DofVector>* seen;
  bool operator()(const DofVector& q) const {
    seen->push_back(q);
    return true;
  }
};

// The same, taking the points a batch at a time (a batched functor), and
// recording where each batch starts.
struct BatchRecorder {
  std::vector<DofVector>* seen;
  std::vector<std::size_t>* batch_starts;
  bool operator()(const DofVector& q) const {
    seen->push_back(q);
    return true;
  }
  BatchVerdict batch(const DofVector* qs, int n) const {
    batch_starts->push_back(seen->size());
    for (int i = 0; i < n; ++i) seen->push_back(qs[i]);
    BatchVerdict v;
    v.evaluated = n;
    return v;
  }
};

// Parameter of q along from -> to.
double parameter(const DofVector& from, const DofVector& to, const DofVector& q) {
  const DofVector d = to - from;
  return (q - from).dot(d) / d.squaredNorm();
}

// Invalid inside the slab c <= n.x <= c + width.
struct Slab {
  DofVector normal;
  double c;
  double width;
  bool operator()(const DofVector& q) const noexcept {
    const double s = normal.dot(q);
    return !(s >= c && s <= c + width);
  }
};

DofVector random_unit(Rng& rng, int dim) {
  DofVector v(dim);
  do {
    for (int i = 0; i < dim; ++i) v[i] = rng.uniform(-1.0, 1.0);
  } while (v.norm() < 0.1);
  return v / v.norm();
}

}  // namespace

TEST_CASE("bisection_depth is the smallest depth whose spacing meets the resolution") {
  const int cases = test::sweep_count(200);
  Rng rng(test::sweep_seed(31));
  for (int c = 0; c < cases; ++c) {
    const double resolution = std::pow(10.0, rng.uniform(-3.0, -1.0));
    const double length = rng.uniform() < 0.1 ? 0.0 : std::pow(10.0, rng.uniform(-4.0, 1.0));
    const int d = bisection_depth(length, resolution);
    REQUIRE(d >= 0);
    CHECK(std::ldexp(length, -d) <= resolution);
    if (d > 0) CHECK(std::ldexp(length, -(d - 1)) > resolution);
  }
  CHECK(bisection_depth(0.01, 0.01) == 0);  // spacing == resolution is enough
  CHECK(bisection_depth(std::nan(""), 0.01) == -1);
  CHECK(bisection_depth(1.0, 0.0) == -1);
  CHECK(bisection_depth(1.0, -0.01) == -1);
  CHECK(bisection_depth(-1.0, 0.01) == -1);
  CHECK(bisection_depth(std::numeric_limits<double>::infinity(), 0.01) == -1);
  CHECK(bisection_depth(std::ldexp(1.0, kMaxBisectionDepth), 1.0) == kMaxBisectionDepth);
  CHECK(bisection_depth(std::ldexp(1.0, kMaxBisectionDepth) * 1.5, 1.0) == -1);
}

TEST_CASE("the local planner checks the ends first (the start only when asked), then in bisection order") {
  const int cases = test::sweep_count(50);
  Rng rng(test::sweep_seed(32));
  std::vector<DofVector> seen;
  for (int c = 0; c < cases; ++c) {
    const int dim = 1 + static_cast<int>(rng.below(16));
    const DofVector from = test::random_config(rng, dim);
    const DofVector to = test::random_config(rng, dim);
    const double resolution = rng.uniform(0.005, 0.05);
    const double length = (to - from).norm();
    if (length < 1e-6) continue;
    // Expected depth from logarithms (independent of the planner's loop);
    // skip the rare cases within rounding of a power of two.
    const double levels = std::log2(length / resolution);
    if (std::fabs(levels - std::round(levels)) < 1e-9) continue;
    const int depth = levels <= 0.0 ? 0 : static_cast<int>(std::ceil(levels));

    for (const int ends : {0, 1, 2, 3}) {
      const bool check_end = (ends & 1) != 0;
      const bool check_from = (ends & 2) != 0;
      seen.clear();
      LocalPlanner<Recorder> planner(Recorder{&seen}, resolution);
      SegmentProgress progress;
      planner.begin_segment(progress, from, to, check_end, check_from);
      REQUIRE(planner.advance_segment(progress, 0) == SegmentState::Free);
      std::vector<double> expected;
      if (check_from) expected.push_back(0.0);
      if (check_end) expected.push_back(1.0);
      for (int level = 1; level <= depth; ++level) {
        for (int i = 1; i < (1 << level); i += 2) expected.push_back(std::ldexp(static_cast<double>(i), -level));
      }
      REQUIRE(seen.size() == expected.size());
      CHECK(planner.checks() == static_cast<std::int64_t>(expected.size()));
      for (std::size_t k = 0; k < seen.size(); ++k) {
        CHECK(parameter(from, to, seen[k]) == doctest::Approx(expected[k]).epsilon(1e-9));
        CHECK((seen[k] - (from + expected[k] * (to - from))).norm() < 1e-12);
      }
      // Spacing: at most the resolution, and no finer than needed.
      std::vector<double> t{0.0, 1.0};
      for (const DofVector& q : seen) t.push_back(parameter(from, to, q));
      std::sort(t.begin(), t.end());
      double widest = 0.0;
      for (std::size_t k = 1; k < t.size(); ++k) widest = std::max(widest, (t[k] - t[k - 1]) * length);
      CHECK(widest <= resolution * (1 + 1e-9));
      if (depth > 0) CHECK(2.0 * widest > resolution);
      if (check_from) CHECK(seen[0] == from);
      if (check_end) CHECK(seen[check_from ? 1 : 0] == to);
      // A batched functor gets the same points in the same order, kBatchLanes
      // at a time: the ends lead the first batch.
      std::vector<DofVector> batched;
      std::vector<std::size_t> starts;
      LocalPlanner<BatchRecorder> batch_planner(BatchRecorder{&batched, &starts}, resolution);
      batch_planner.begin_segment(progress, from, to, check_end, check_from);
      REQUIRE(batch_planner.advance_segment(progress, 0) == SegmentState::Free);
      REQUIRE(batched.size() == seen.size());
      for (std::size_t k = 0; k < seen.size(); ++k) CHECK(batched[k] == seen[k]);
      for (std::size_t b = 0; b < starts.size(); ++b) CHECK(starts[b] == b * static_cast<std::size_t>(kBatchLanes));
    }
  }
}

TEST_CASE("the local planner stops at the first invalid sample") {
  DofVector from(2), to(2);
  from << 0.0, 0.0;
  to << 1.0, 0.0;
  int calls = 0;
  auto midpoint_blocked = [&](const DofVector& q) {
    ++calls;
    return std::fabs(q[0] - 0.5) > 1e-12;
  };
  LocalPlanner planner(midpoint_blocked, 0.01);
  CHECK_FALSE(planner.check_segment(from, to));
  CHECK(calls == 2);  // the end, then the midpoint
  CHECK(planner.checks() == 2);
  auto end_blocked = [&](const DofVector& q) { return q[0] < 0.999; };  // last interior sample: 127/128
  LocalPlanner planner2(end_blocked, 0.01);
  CHECK_FALSE(planner2.check_segment(from, to));
  CHECK(planner2.checks() == 1);
  CHECK(planner2.check_segment(from, to, false));  // end trusted: interior only
  planner2.reset_checks();
  CHECK(planner2.checks() == 0);

  // Bad input is invalid and costs no check.
  DofVector three(3);
  three << 0, 0, 0;
  CHECK_FALSE(planner.check_segment(from, three));
  DofVector far(2);
  far << std::nan(""), 0.0;
  CHECK_FALSE(planner.check_segment(from, far));
  CHECK(planner.checks() == 2);
}

TEST_CASE("the local planner detects any obstacle wider than its resolution") {
  const int cases = test::sweep_count(300);
  Rng rng(test::sweep_seed(33));
  int detected = 0;
  for (int c = 0; c < cases; ++c) {
    const int dim = 2 + static_cast<int>(rng.below(12));
    const DofVector from = test::random_config(rng, dim);
    DofVector to = test::random_config(rng, dim);
    const double resolution = rng.uniform(0.005, 0.03);
    const DofVector delta = to - from;
    const double length = delta.norm();
    // A slab of random orientation; the segment crosses it over a length of
    // width / |n.u| >= width > resolution, entirely inside the segment.
    Slab slab{random_unit(rng, dim), 0.0, resolution * rng.uniform(1.01, 2.0)};
    const double rate = slab.normal.dot(delta);  // d(n.x)/dt
    const double crossing_t = slab.width / std::fabs(rate);
    if (std::fabs(rate) < 1e-9 || crossing_t >= 0.98) continue;  // cannot fit the slab inside
    const double t0 = rng.uniform(0.01, 0.99 - crossing_t);
    const double s0 = slab.normal.dot(from) + rate * t0;
    slab.c = rate > 0.0 ? s0 : s0 - slab.width;
    REQUIRE_FALSE(slab(from + (t0 + 0.5 * crossing_t) * delta));  // really crossing
    REQUIRE(slab(from));
    REQUIRE(slab(to));
    LocalPlanner<Slab> planner(slab, resolution);
    CHECK_FALSE(planner.check_segment(from, to));
    ++detected;
    CHECK(length > 0.0);
  }
  CHECK(detected > cases / 4);
}

TEST_CASE("an obstacle thinner than the sample spacing can slip through (resolution is a real limit)") {
  // Samples at t = k/8 of a unit segment with resolution 0.125; a slab between
  // t = 0.13 and 0.24 lies between two samples.
  DofVector from(1), to(1);
  from << 0.0;
  to << 1.0;
  DofVector normal(1);
  normal << 1.0;
  const Slab thin{normal, 0.13, 0.11};
  LocalPlanner<Slab> coarse(thin, 0.125);
  CHECK(coarse.check_segment(from, to));
  LocalPlanner<Slab> fine(thin, 0.1);  // spacing 1/16 < 0.11 catches it
  CHECK_FALSE(fine.check_segment(from, to));
}

TEST_CASE("check_path checks the first waypoint and every segment") {
  DefaultWaypointPath path;
  for (int i = 0; i < 5; ++i) {
    DofVector q(2);
    q << 0.2 * i, (i % 2) * 0.3;
    REQUIRE(path.push_back(q));
  }
  std::vector<DofVector> seen;
  LocalPlanner<Recorder> planner(Recorder{&seen}, 0.05);
  CHECK(planner.check_path(path));
  CHECK(seen.front() == path[0]);
  for (std::size_t i = 1; i < path.size(); ++i) {
    CHECK(std::count(seen.begin(), seen.end(), path[i]) == 1);
  }
  DofVector normal(2);
  normal << 0.0, 1.0;
  LocalPlanner<Slab> blocked(Slab{normal, 0.1, 0.05}, 0.05);
  CHECK_FALSE(blocked.check_path(path));
  CHECK_FALSE(blocked.check_path(DefaultWaypointPath{}));
}

TEST_CASE("the local planner allocates nothing") {
  REQUIRE(test::allocation_counting_available());
  Rng rng(test::sweep_seed(34));
  std::vector<DofVector> configs;
  for (int i = 0; i < 64; ++i) configs.push_back(test::random_config(rng, kMaxDofs));
  const DofVector normal = random_unit(rng, kMaxDofs);
  // Across the first segment at least (crossing length >= 0.02 > 0.01).
  const double c = normal.dot(0.5 * (configs[0] + configs[1])) - 0.01;
  LocalPlanner<Slab> planner(Slab{normal, c, 0.02});
  long allocations = 0;
  int free_segments = 0;
  {
    test::CountAllocations counter;
    for (std::size_t i = 1; i < configs.size(); ++i) free_segments += planner.check_segment(configs[i - 1], configs[i]) ? 1 : 0;
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(planner.checks() > 63);
  CHECK(free_segments < 63);
}
