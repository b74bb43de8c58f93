// Shortcut smoothing of a waypoint path, in place and in its fixed buffer.
// Each attempt draws two points uniformly by arc length along the path (from
// the caller's Rng), and replaces the stretch between them by the straight
// segment when that is shorter and free: the new segment and the two
// sub-segments that now end at the new points are each checked with the
// local planner, and the new points themselves first. A point within
// kShortcutSnap of a waypoint is that waypoint (no near-duplicate is
// inserted). So every segment of the result has passed the local planner, the
// first and last waypoints never change, and the length never increases: a
// shortcut is taken only if it shortens the path by more than
// options.min_improvement, which also keeps rounding from adding length.
#pragma once

#include <cstddef>
#include <cstdint>

#include "handplan/config/status.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan {

inline constexpr double kShortcutSnap = 1e-9;  // normalized units

struct ShortcutOptions {
  int max_attempts = 100;         // random draws; each costs at most a few segment checks
  double min_improvement = 1e-9;  // normalized units a shortcut must save
};

struct ShortcutResult {
  Status status = Status::Ok;   // InvalidArgument: empty path or bad options
  int attempts = 0;
  int shortcuts = 0;            // attempts that changed the path
  std::int64_t checks = 0;      // validity checks spent
  double length_before = 0.0;
  double length_after = 0.0;
};

template <std::size_t N, class Validity, class Distance>
ShortcutResult shortcut_path(WaypointPath<N>& path, LocalPlanner<Validity, Distance>& planner, Rng& rng,
                             const ShortcutOptions& options = ShortcutOptions{}) noexcept {
  ShortcutResult result;
  const Distance& distance = planner.distance();
  if (path.size() == 0 || options.max_attempts < 0 || !(options.min_improvement >= 0.0)) {
    result.status = Status::InvalidArgument;
    return result;
  }
  const std::int64_t checks_before = planner.checks();
  result.length_before = path_length(path, distance);
  result.length_after = result.length_before;

  // A point on the path: waypoint `index` itself (snapped), or the point at
  // parameter t on the segment index -> index + 1.
  struct PathPoint {
    std::size_t index;
    bool snapped;
    double t;
  };
  auto locate = [&](double s) noexcept {
    const std::size_t last = path.size() - 1;
    for (std::size_t i = 0; i < last; ++i) {
      const double length = distance(path[i], path[i + 1]);
      if (s <= length || i + 1 == last) {
        if (s <= kShortcutSnap) return PathPoint{i, true, 0.0};
        if (length - s <= kShortcutSnap) return PathPoint{i + 1, true, 0.0};
        return PathPoint{i, false, s / length};
      }
      s -= length;
    }
    return PathPoint{last, true, 0.0};
  };

  for (; result.attempts < options.max_attempts; ++result.attempts) {
    const std::size_t n = path.size();
    if (n < 3) break;  // a single segment is already straight
    const double total = path_length(path, distance);
    double s1 = rng.uniform() * total;
    double s2 = rng.uniform() * total;
    if (s2 < s1) {
      const double tmp = s1;
      s1 = s2;
      s2 = tmp;
    }
    const PathPoint pa = locate(s1);
    const PathPoint pb = locate(s2);
    // Kept: waypoints 0..keep_to, then [a], [b], then resume..n-1.
    const std::size_t keep_to = pa.index;
    const std::size_t resume = pb.snapped ? pb.index : pb.index + 1;
    if (resume < keep_to + 2) continue;  // nothing to cut out
    const std::size_t inserted = (pa.snapped ? 0u : 1u) + (pb.snapped ? 0u : 1u);
    const std::size_t removed = resume - keep_to - 1;
    const std::size_t new_size = n - removed + inserted;
    if (new_size > N) continue;

    const DofVector a = pa.snapped ? path[pa.index] : DofVector(path[pa.index] + pa.t * (path[pa.index + 1] - path[pa.index]));
    const DofVector b = pb.snapped ? path[pb.index] : DofVector(path[pb.index] + pb.t * (path[pb.index + 1] - path[pb.index]));

    double old_length = 0.0;
    for (std::size_t m = keep_to; m < resume; ++m) old_length += distance(path[m], path[m + 1]);
    double new_length = distance(a, b);
    if (!pa.snapped) new_length += distance(path[keep_to], a);
    if (!pb.snapped) new_length += distance(b, path[resume]);
    if (!(new_length < old_length - options.min_improvement)) continue;

    // Cheapest rejections first: the new points, then the shortcut, then the
    // pieces of old segments that become segments of their own.
    if (!pa.snapped && !planner.check_state(a)) continue;
    if (!pb.snapped && !planner.check_state(b)) continue;
    if (!planner.check_segment(a, b, false)) continue;
    if (!pa.snapped && !planner.check_segment(path[keep_to], a, false)) continue;
    if (!pb.snapped && !planner.check_segment(b, path[resume], false)) continue;

    // Move the tail path[resume..n-1] to start at keep_to + 1 + inserted.
    const std::size_t tail = n - resume;
    const std::size_t dest = keep_to + 1 + inserted;
    if (dest < resume) {
      for (std::size_t j = 0; j < tail; ++j) path[dest + j] = path[resume + j];
      path.resize(new_size);
    } else if (dest > resume) {
      path.resize(new_size);
      for (std::size_t j = tail; j-- > 0;) path[dest + j] = path[resume + j];
    }
    std::size_t w = keep_to + 1;
    if (!pa.snapped) path[w++] = a;
    if (!pb.snapped) path[w++] = b;
    ++result.shortcuts;
  }
  result.length_after = path_length(path, distance);
  result.checks = planner.checks() - checks_before;
  return result;
}

}  // namespace handplan
