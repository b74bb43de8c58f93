// The straight-line local planner: is the segment between two configurations
// free? It samples the segment at a resolution in normalized joint units and
// asks a caller's validity functor about each sample:
//   bool valid(const DofVector& q)   (a template parameter, no std::function)
// Order: the segment's end first (the start is known valid: it is a roadmap
// node or the previous waypoint), then interior points in bisection order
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

#include <cstddef>
#include <cstdint>

#include "handplan/geometry/types.hpp"
#include "handplan/planner/metric.hpp"

namespace handplan {

inline constexpr double kDefaultLocalResolution = 0.01;
// Deepest bisection level (2^20 - 1 interior samples); a segment that would
// need more is reported invalid (conservative) instead of looping for long.
inline constexpr int kMaxBisectionDepth = 20;

// The smallest d >= 0 with length / 2^d <= resolution, or -1 when length is
// not finite or negative, resolution is not positive and finite, or d would
// exceed kMaxBisectionDepth.
int bisection_depth(double length, double resolution) noexcept;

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
    if (from.size() != to.size()) return false;
    const int depth = bisection_depth(distance_(from, to), resolution_);
    if (depth < 0) return false;
    if (check_end && !check_state(to)) return false;
    const DofVector delta = to - from;
    DofVector q(from.size());
    for (int level = 1; level <= depth; ++level) {
      const std::int64_t denominator = std::int64_t{1} << level;
      const double inv = 1.0 / static_cast<double>(denominator);  // exact: a power of two
      for (std::int64_t i = 1; i < denominator; i += 2) {
        q = from + (static_cast<double>(i) * inv) * delta;
        if (!check_state(q)) return false;
      }
    }
    return true;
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
