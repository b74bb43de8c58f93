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
  // The run stops once it has spent this many validity checks, keeping the
  // path as it stands (an attempt under way is dropped); 0: no limit. The
  // planners pass what is left of the query's max_checks.
  std::int64_t max_checks = 0;
};

struct ShortcutResult {
  Status status = Status::Ok;   // InvalidArgument: empty path or bad options
  int attempts = 0;
  int shortcuts = 0;            // attempts that changed the path
  std::int64_t checks = 0;      // validity checks spent
  double length_before = 0.0;
  double length_after = 0.0;
};

// The shortcut smoothing as a resumable run, for planners that spread their
// work over bounded steps: begin(), then advance(max_checks) until it
// returns Ok. The same draws and checks in the same order as shortcut_path().
template <std::size_t N, class Validity, class Distance>
class ShortcutRun {
 public:
  using Planner = LocalPlanner<Validity, Distance>;

  // Binds the path, planner and rng (all must outlive the run). The result's
  // status is InvalidArgument (and advance() returns it) for an empty path or
  // bad options.
  void begin(WaypointPath<N>& path, Planner& planner, Rng& rng, const ShortcutOptions& options) noexcept {
    path_ = &path;
    planner_ = &planner;
    rng_ = &rng;
    options_ = options;
    result_ = ShortcutResult{};
    stage_ = Stage::Draw;
    if (path.size() == 0 || options.max_attempts < 0 || options.max_checks < 0 || !(options.min_improvement >= 0.0)) {
      result_.status = Status::InvalidArgument;
      stage_ = Stage::Done;
      return;
    }
    checks_before_ = planner.checks();
    result_.length_before = path_length(path, planner.distance());
    result_.length_after = result_.length_before;
  }

  // At most max_checks more validity checks (0: no limit; at least one when
  // any is due). InProgress, or the run's final status (result() filled).
  Status advance(std::int64_t max_checks) noexcept {
    const std::int64_t stop_at = max_checks > 0 ? planner_->checks() + max_checks : -1;
    const std::int64_t budget_end = options_.max_checks > 0 ? checks_before_ + options_.max_checks : -1;
    while (stage_ != Stage::Done) {
      if (budget_end >= 0 && planner_->checks() >= budget_end) {
        finish();  // the query's budget is spent: the path as it stands
        break;
      }
      if (stop_at >= 0 && planner_->checks() >= stop_at) return Status::InProgress;
      std::int64_t left = stop_at >= 0 ? stop_at - planner_->checks() : 0;
      if (budget_end >= 0 && (left == 0 || budget_end - planner_->checks() < left)) left = budget_end - planner_->checks();
      switch (stage_) {
        case Stage::Draw: draw(); break;
        case Stage::Check: check(left); break;
        case Stage::Done: break;
      }
    }
    return result_.status;
  }

  const ShortcutResult& result() const noexcept { return result_; }

 private:
  enum class Stage : std::uint8_t { Draw, Check, Done };
  // A point on the path: waypoint `index` itself (snapped), or the point at
  // parameter t on the segment index -> index + 1.
  struct PathPoint {
    std::size_t index;
    bool snapped;
    double t;
  };

  PathPoint locate(double s) const noexcept {
    const WaypointPath<N>& path = *path_;
    const std::size_t last = path.size() - 1;
    for (std::size_t i = 0; i < last; ++i) {
      const double length = planner_->distance()(path[i], path[i + 1]);
      if (s <= length || i + 1 == last) {
        if (s <= kShortcutSnap) return PathPoint{i, true, 0.0};
        if (length - s <= kShortcutSnap) return PathPoint{i + 1, true, 0.0};
        return PathPoint{i, false, s / length};
      }
      s -= length;
    }
    return PathPoint{last, true, 0.0};
  }

  void finish() noexcept {
    result_.length_after = path_length(*path_, planner_->distance());
    result_.checks = planner_->checks() - checks_before_;
    stage_ = Stage::Done;
  }

  // Draws the next attempt's two points; stays in Draw for an attempt that
  // needs no check (nothing to cut, no gain).
  void draw() noexcept {
    WaypointPath<N>& path = *path_;
    const Distance& distance = planner_->distance();
    if (result_.attempts >= options_.max_attempts || path.size() < 3) {  // a single segment is already straight
      finish();
      return;
    }
    ++result_.attempts;
    const std::size_t n = path.size();
    const double total = path_length(path, distance);
    double s1 = rng_->uniform() * total;
    double s2 = rng_->uniform() * total;
    if (s2 < s1) {
      const double tmp = s1;
      s1 = s2;
      s2 = tmp;
    }
    pa_ = locate(s1);
    pb_ = locate(s2);
    // Kept: waypoints 0..keep_to, then [a], [b], then resume..n-1.
    keep_to_ = pa_.index;
    resume_ = pb_.snapped ? pb_.index : pb_.index + 1;
    if (resume_ < keep_to_ + 2) return;  // nothing to cut out
    const std::size_t inserted = (pa_.snapped ? 0u : 1u) + (pb_.snapped ? 0u : 1u);
    const std::size_t removed = resume_ - keep_to_ - 1;
    new_size_ = n - removed + inserted;
    if (new_size_ > N) return;
    a_ = pa_.snapped ? path[pa_.index] : DofVector(path[pa_.index] + pa_.t * (path[pa_.index + 1] - path[pa_.index]));
    b_ = pb_.snapped ? path[pb_.index] : DofVector(path[pb_.index] + pb_.t * (path[pb_.index + 1] - path[pb_.index]));
    double old_length = 0.0;
    for (std::size_t m = keep_to_; m < resume_; ++m) old_length += distance(path[m], path[m + 1]);
    double new_length = distance(a_, b_);
    if (!pa_.snapped) new_length += distance(path[keep_to_], a_);
    if (!pb_.snapped) new_length += distance(b_, path[resume_]);
    if (!(new_length < old_length - options_.min_improvement)) return;
    check_index_ = 0;
    segment_started_ = false;
    stage_ = Stage::Check;
  }

  // The shortcut first, its new points first in its first batch (a batch of
  // the batched checker costs about what one point on its own costs), then
  // the pieces of old segments that become segments of their own.
  void check(std::int64_t left) noexcept {
    const WaypointPath<N>& path = *path_;
    for (; check_index_ < 3; ++check_index_, segment_started_ = false) {
      const bool needed = check_index_ == 0 || (check_index_ == 1 ? !pa_.snapped : !pb_.snapped);
      if (!needed) continue;
      if (!segment_started_) {
        if (check_index_ == 0) planner_->begin_segment(segment_, a_, b_, !pb_.snapped, !pa_.snapped);
        if (check_index_ == 1) planner_->begin_segment(segment_, path[keep_to_], a_, false);
        if (check_index_ == 2) planner_->begin_segment(segment_, b_, path[resume_], false);
        segment_started_ = true;
      }
      const std::int64_t before = planner_->checks();
      const SegmentState st = planner_->advance_segment(segment_, left);
      if (st == SegmentState::Blocked) return reject();
      if (st == SegmentState::Pending) return;  // out of budget: resume here
      if (left > 0) {
        left -= planner_->checks() - before;
        if (left <= 0) return next_and_pause();
      }
    }
    apply();
  }

  void next_and_pause() noexcept {
    ++check_index_;
    segment_started_ = false;
    if (check_index_ >= 3) apply();
  }
  void reject() noexcept { stage_ = Stage::Draw; }

  void apply() noexcept {
    WaypointPath<N>& path = *path_;
    const std::size_t n = path.size();
    const std::size_t inserted = (pa_.snapped ? 0u : 1u) + (pb_.snapped ? 0u : 1u);
    // Move the tail path[resume..n-1] to start at keep_to + 1 + inserted.
    const std::size_t tail = n - resume_;
    const std::size_t dest = keep_to_ + 1 + inserted;
    if (dest < resume_) {
      for (std::size_t j = 0; j < tail; ++j) path[dest + j] = path[resume_ + j];
      path.resize(new_size_);
    } else if (dest > resume_) {
      path.resize(new_size_);
      for (std::size_t j = tail; j-- > 0;) path[dest + j] = path[resume_ + j];
    }
    std::size_t w = keep_to_ + 1;
    if (!pa_.snapped) path[w++] = a_;
    if (!pb_.snapped) path[w++] = b_;
    ++result_.shortcuts;
    stage_ = Stage::Draw;
  }

  WaypointPath<N>* path_ = nullptr;
  Planner* planner_ = nullptr;
  Rng* rng_ = nullptr;
  ShortcutOptions options_;
  ShortcutResult result_;
  Stage stage_ = Stage::Done;
  std::int64_t checks_before_ = 0;
  PathPoint pa_{0, true, 0.0}, pb_{0, true, 0.0};
  std::size_t keep_to_ = 0, resume_ = 0, new_size_ = 0;
  DofVector a_, b_;
  int check_index_ = 0;          // 0 a-b (a and b first), 1 keep_to-a, 2 b-resume
  bool segment_started_ = false;
  SegmentProgress segment_;
};

// The whole smoothing at once.
template <std::size_t N, class Validity, class Distance>
ShortcutResult shortcut_path(WaypointPath<N>& path, LocalPlanner<Validity, Distance>& planner, Rng& rng,
                             const ShortcutOptions& options = ShortcutOptions{}) noexcept {
  ShortcutRun<N, Validity, Distance> run;
  run.begin(path, planner, rng, options);
  run.advance(0);
  return run.result();
}

}  // namespace handplan
