// The straight-line local planner: is the segment between two configurations
// free? It samples the segment at a resolution in normalized joint units and
// asks a caller's validity functor about each sample:
//   bool valid(const DofVector& q)   (a template parameter, no std::function)
// Order: the segment's end first (the start is known valid: it is a roadmap
// node or the previous waypoint; when it is not, it goes before the end),
// then interior points in bisection order
// (midpoint, quarter points, eighth points, ...) until neighbouring samples
// are at most `resolution` apart. Bisection order finds an obstacle in the
// middle of a long segment after few checks, and it stops at the first
// invalid sample.
//
// Why 0.01 by default: a step of 0.01 in the Euclidean norm moves no joint by
// more than 1% of its range (0.45 deg on the paper's shoulder, 0.8 deg on a
// finger joint), and bounds the displacement of any point of the sah_arm3
// robot by about 0.01 * sqrt(sum over joints of (lever arm * range)^2),
// roughly 10 mm at the fingertips, half the diameter of the paper's thin bar
// (r = 10 mm); a finger link sweeps < 2 mm per step. A collision that only
// overlaps less than that between two samples can still be missed: this is a
// sampled check, as in the paper; `handplan validate` re-checks paths densely.
// Longer arms (the TX90) want a finer resolution.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/metric.hpp"
#include "handplan/planner/validity.hpp"

namespace handplan {

inline constexpr double kDefaultLocalResolution = 0.01;
// Deepest bisection level (2^20 - 1 interior samples); a segment that would
// need more is reported invalid (conservative) instead of looping for long.
inline constexpr int kMaxBisectionDepth = 20;

// The smallest d >= 0 with length / 2^d <= resolution, or -1 when length is
// not finite or negative, resolution is not positive and finite, or d would
// exceed kMaxBisectionDepth.
int bisection_depth(double length, double resolution) noexcept;

// Where a segment check spread over several calls stands.
enum class SegmentState : std::uint8_t { Pending, Free, Blocked };
struct SegmentProgress {
  DofVector from, to, delta;
  int depth = 0;
  int level = 1;              // bisection level being sampled
  std::int64_t index = 1;     // odd numerator at that level
  bool from_pending = false;  // `from` still to be checked (before `to`)
  bool end_pending = false;   // `to` still to be checked
  SegmentState state = SegmentState::Blocked;
};

template <class Validity, class Distance = EuclideanDistance>
class LocalPlanner {
 public:
  explicit LocalPlanner(Validity valid, double resolution = kDefaultLocalResolution,
                        Distance distance = Distance{}) noexcept
      : valid_(valid), distance_(distance), resolution_(resolution) {}

  // One counted validity check.
  bool check_state(const DofVector& q) noexcept {
    ++checks_;
    return valid_(q);
  }

  // Is the straight segment from -> to free at this resolution? `from` is
  // taken as valid; `to` is checked first unless the caller already knows it
  // is valid (check_end = false). False for mismatched sizes, non-finite
  // input, or a segment needing more than kMaxBisectionDepth levels.
  bool check_segment(const DofVector& from, const DofVector& to, bool check_end = true) noexcept {
    SegmentProgress p;
    begin_segment(p, from, to, check_end);
    return advance_segment(p, 0) == SegmentState::Free;
  }

  // The same check spread over several calls (an incremental planner's
  // bounded steps): begin_segment() sets it up without checking anything;
  // each advance_segment() does at most max_checks (0: no limit) more checks
  // in check_segment's order and says whether the verdict is in. check_from:
  // `from` is not known valid either and goes first, before `to`.
  void begin_segment(SegmentProgress& p, const DofVector& from, const DofVector& to, bool check_end,
                     bool check_from = false) noexcept {
    p = SegmentProgress{};
    if (from.size() != to.size()) {
      p.state = SegmentState::Blocked;
      return;
    }
    p.depth = bisection_depth(distance_(from, to), resolution_);
    if (p.depth < 0) {
      p.state = SegmentState::Blocked;
      return;
    }
    p.from = from;
    p.delta = to - from;
    p.from_pending = check_from;
    p.end_pending = check_end;
    p.to = to;
    p.level = 1;
    p.index = 1;
    p.state = SegmentState::Pending;
  }
  // The points go to the validity functor a batch at a time, in this order
  // (validity.hpp): a batched checker rakes the edge, its first batch spread
  // over the whole segment (the end, the midpoint, the quarter and eighth
  // points), the next ones refining it. A batch is never split: with a
  // batched functor max_checks may be overrun by less than one batch, so
  // that the checks do not depend on how the work is spread over calls.
  SegmentState advance_segment(SegmentProgress& p, std::int64_t max_checks) noexcept {
    std::int64_t left = max_checks > 0 ? max_checks : -1;
    if (p.state != SegmentState::Pending) return p.state;
    constexpr int kLanes = batch_lanes_of<Validity>();
    std::array<DofVector, kLanes> batch;
    for (;;) {
      // The next points: a batch, if the allowance has any check left.
      int n = 0;
      if (left == 0) {
        const bool done = p.level > p.depth && !p.end_pending && !p.from_pending;
        return done ? p.state = SegmentState::Free : SegmentState::Pending;
      }
      if (p.from_pending) {
        p.from_pending = false;
        batch[static_cast<std::size_t>(n++)] = p.from;
      }
      if (p.end_pending && n < kLanes) {
        p.end_pending = false;
        batch[static_cast<std::size_t>(n++)] = p.to;
      }
      while (n < kLanes && p.level <= p.depth) {
        const std::int64_t denominator = std::int64_t{1} << p.level;
        const double inv = 1.0 / static_cast<double>(denominator);  // exact: a power of two
        batch[static_cast<std::size_t>(n++)] = p.from + (static_cast<double>(p.index) * inv) * p.delta;
        p.index += 2;
        if (p.index >= denominator) {
          ++p.level;
          p.index = 1;
        }
      }
      if (n == 0) return p.state = SegmentState::Free;
      const BatchVerdict v = check_batch(valid_, batch.data(), n);
      checks_ += v.evaluated;
      if (v.first_invalid >= 0) return p.state = SegmentState::Blocked;
      if (left > 0) left = left > v.evaluated ? left - v.evaluated : 0;
    }
  }

  // The first waypoint, then every segment (each end checked once).
  template <class Path>
  bool check_path(const Path& path) noexcept {
    if (path.size() == 0) return false;
    if (!check_state(path[0])) return false;
    for (std::size_t i = 1; i < path.size(); ++i) {
      if (!check_segment(path[i - 1], path[i], true)) return false;
    }
    return true;
  }

  std::int64_t checks() const noexcept { return checks_; }
  void reset_checks() noexcept { checks_ = 0; }
  double resolution() const noexcept { return resolution_; }
  Validity& validity() noexcept { return valid_; }
  const Distance& distance() const noexcept { return distance_; }

 private:
  Validity valid_;
  Distance distance_;
  double resolution_;
  std::int64_t checks_ = 0;
};

}  // namespace handplan
