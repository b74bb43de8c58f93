// Lazy validation of a candidate path, coarse to fine: the midpoint of every
// unchecked edge of the path first, then every edge's quarter points, then its
// eighth points, ..., until neighbouring samples are at most `resolution`
// apart on every edge. A blocked edge is then found after about one check per
// edge of the path, instead of after every edge before it has been checked in
// full (the edge-by-edge order of plain lazy A*, EdgeWalk), and most candidate
// paths of a lazy search are abandoned that way (docs/PLANNER.md, "Lazy edge
// order").
//
// The points of an edge are exactly the local planner's
// (LocalPlanner::check_segment(from, to, false): both ends are roadmap nodes,
// known valid), computed with the same arithmetic, so every edge the sweep
// marks gets the verdict the local planner would give it; only the order of
// the checks, and hence which blocked edge is found first, differs.
// A search abandons a path at its first blocked edge, so the sweep keeps, per
// roadmap edge, the deepest level it has verified (`verified`, the caller's
// array indexed by EdgeId, 0 for a new edge): a later sweep of a path through
// that edge resumes below it, and no point is checked twice.
// Resumable: advance() does at most a given number of checks and says where
// the sweep stands. begin() takes the validity functor and keeps it for the
// advance() calls of that path, so a sweep is default-constructed and belongs
// to no checker. Nothing allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/roadmap.hpp"

namespace handplan {

template <std::size_t N, class Validity, class Distance = EuclideanDistance>
class PathSweep {
 public:
  // Sets up the sweep of `path`, checked with `valid`: edge_into(node) is the
  // roadmap edge by which the path reaches `node` (GraphSearch::edge_into);
  // verified[e] the levels of edge e already checked free. Edges already
  // Valid are skipped. Nothing is checked yet. `verified` must outlive the sweep.
  template <class RoadmapT, class EdgeInto>
  void begin(Validity valid, const RoadmapT& map, const NodePath<N>& path, EdgeInto edge_into,
             double resolution, std::int8_t* verified) noexcept {
    valid_ = valid;
    verified_ = verified;
    count_ = path.size() > 1 ? path.size() - 1 : 0;
    level_ = 1;
    index_ = 1;
    at_ = 0;
    max_depth_ = 0;
    blocked_ = kNoEdge;
    for (std::size_t i = 0; i < count_; ++i) {
      const NodeId from = path[i], to = path[i + 1];
      const EdgeId e = edge_into(to);
      edges_[i] = e;
      from_[i] = from;
      to_[i] = to;
      if (map.edge_state(e) == EdgeState::Valid) {
        depth_[i] = kSkip;
        continue;
      }
      // A segment the local planner refuses (non-finite, too long) is blocked, unchecked.
      const int depth = bisection_depth(distance_(map.config(from), map.config(to)), resolution);
      depth_[i] = static_cast<std::int8_t>(depth < 0 ? kRefused : depth);
      if (depth > max_depth_) max_depth_ = depth;
    }
    state_ = SegmentState::Pending;
  }

  // At most max_checks more checks (0: no limit). Pending: out of allowance,
  // call again. Free: every edge of the path is Valid now (marked). Blocked:
  // blocked_edge() is marked Invalid; of the path's other edges, those whose
  // every level is checked are Valid, the rest keep their state.
  // The points go to the validity functor a batch at a time in sweep order
  // (validity.hpp: a batched checker evaluates them together; a batch is
  // never split, so max_checks may be overrun by less than one batch); an
  // edge's level counts as verified once the batch holding its last point is
  // known free up to that point.
  template <class RoadmapT>
  SegmentState advance(RoadmapT& map, std::int64_t max_checks) noexcept {
    if (state_ != SegmentState::Pending) return state_;
    for (std::size_t i = 0; i < count_; ++i) {
      if (depth_[i] == kRefused) return block(map, i);
    }
    std::int64_t left = max_checks > 0 ? max_checks : -1;
    constexpr int kLanes = batch_lanes_of<Validity>();
    std::array<DofVector, kLanes> batch;
    std::array<std::size_t, kLanes> edge_of{};   // the path edge of each point
    std::array<bool, kLanes> closes_level{};     // its edge's last point at this level
    std::array<int, kLanes> level_of{};
    for (;;) {
      int n = 0;
      while (n < kLanes && level_ <= max_depth_) {
        // Done at a coarser level, skipped, or verified by an earlier sweep.
        if (at_ >= count_) {
          ++level_;
          at_ = 0;
          index_ = 1;
          continue;
        }
        if (depth_[at_] < level_ || verified_[edges_[at_]] >= level_) {
          ++at_;
          index_ = 1;
          continue;
        }
        if (left == 0 && n == 0) break;  // a batch, if the allowance has any check left
        const std::int64_t denominator = std::int64_t{1} << level_;
        const double inv = 1.0 / static_cast<double>(denominator);  // exact: a power of two
        const DofVector& from = map.config(from_[at_]);
        const auto lane = static_cast<std::size_t>(n++);
        batch[lane] = from + (static_cast<double>(index_) * inv) * (map.config(to_[at_]) - from);
        edge_of[lane] = at_;
        level_of[lane] = level_;
        index_ += 2;
        closes_level[lane] = index_ >= denominator;
        if (closes_level[lane]) {
          ++at_;
          index_ = 1;
        }
      }
      if (n == 0) break;
      const BatchVerdict v = check_batch(valid_, batch.data(), n);
      checks_ += v.evaluated;
      if (left > 0) left = left > v.evaluated ? left - v.evaluated : 0;
      // The levels this batch completed (before the blocked point, when the
      // points before it are known free).
      const int known = v.first_invalid < 0 ? n : (v.prefix_valid ? v.first_invalid : 0);
      for (int l = 0; l < known; ++l) {
        if (!closes_level[static_cast<std::size_t>(l)]) continue;
        const std::size_t e = edge_of[static_cast<std::size_t>(l)];
        verified_[edges_[e]] = static_cast<std::int8_t>(level_of[static_cast<std::size_t>(l)]);
        // Its last level: the edge is valid whatever the rest of the path holds.
        if (verified_[edges_[e]] == depth_[e]) map.set_edge_state(edges_[e], EdgeState::Valid);
      }
      if (v.first_invalid >= 0) return block(map, edge_of[static_cast<std::size_t>(v.first_invalid)]);
    }
    if (level_ <= max_depth_) return SegmentState::Pending;  // out of allowance
    for (std::size_t i = 0; i < count_; ++i) {
      if (depth_[i] != kSkip) map.set_edge_state(edges_[i], EdgeState::Valid);  // and those without points
    }
    return state_ = SegmentState::Free;
  }

  SegmentState state() const noexcept { return state_; }
  EdgeId blocked_edge() const noexcept { return blocked_; }
  std::int64_t checks() const noexcept { return checks_; }  // since construction

 private:
  static constexpr std::int8_t kSkip = -1;     // Valid before the sweep
  static constexpr std::int8_t kRefused = -2;  // the local planner would refuse the segment

  template <class RoadmapT>
  SegmentState block(RoadmapT& map, std::size_t i) noexcept {
    blocked_ = edges_[i];
    map.set_edge_state(blocked_, EdgeState::Invalid);
    return state_ = SegmentState::Blocked;
  }

  Validity valid_{};
  Distance distance_{};
  std::int8_t* verified_ = nullptr;
  std::array<EdgeId, N> edges_{};
  std::array<NodeId, N> from_{}, to_{};
  std::array<std::int8_t, N> depth_{};
  std::size_t count_ = 0;
  std::size_t at_ = 0;         // edge being sampled at this level
  int level_ = 1;              // bisection level being sampled
  std::int64_t index_ = 1;     // odd numerator at that level
  int max_depth_ = 0;
  EdgeId blocked_ = kNoEdge;
  SegmentState state_ = SegmentState::Blocked;
  std::int64_t checks_ = 0;
};

}  // namespace handplan
