// Lazy validation of a candidate path, edge by edge: the path's edges from
// the start side, each checked in full by the straight-line local planner
// (LocalPlanner::check_segment(from, to, false): both ends are roadmap nodes,
// known valid) and marked Valid or Invalid, stopping at the first blocked
// one — the order of plain lazy A*, resumable. LazyOrder::EdgeByEdge
// of FIND PATH's search (find_path/search.hpp) and of the full-space PRM,
// the alternative to the coarse-to-fine PathSweep (path_sweep.hpp), with
// the same begin()/advance() contract, except that begin() reads no roadmap
// (the edges' states are read as the walk reaches them) and advance() returns
// after each edge it finds free and asks the caller before each edge, so that
// a budget or a cancel flag can be polled between edges. begin() takes the
// validity functor and keeps it for the advance() calls of that path, so a
// walk is default-constructed and belongs to no checker. Nothing allocates.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/roadmap.hpp"

namespace handplan {

template <std::size_t N, class Validity, class Distance = EuclideanDistance>
class EdgeWalk {
 public:
  // Sets up the walk along `path`, checked with `valid`: edge_into(node) is
  // the roadmap edge by which the path reaches `node` (GraphSearch::edge_into).
  // Nothing is checked yet. `path` must outlive the walk.
  template <class EdgeInto>
  void begin(Validity valid, const NodePath<N>& path, EdgeInto edge_into, double resolution) noexcept {
    path_ = &path;
    count_ = path.size() > 1 ? path.size() - 1 : 0;
    for (std::size_t i = 0; i < count_; ++i) edges_[i] = edge_into(path[i + 1]);
    local_ = Local(valid, resolution);
    at_ = 0;
    in_edge_ = false;
    blocked_ = kNoEdge;
    state_ = SegmentState::Pending;
  }

  // Checks the next edge not yet Valid, with at most max_checks more checks
  // (0: no limit). Pending: paused inside the edge (out of allowance), or the
  // edge is free and marked Valid — call again for the next — or
  // before_edge() said no. Free: every edge of the path is Valid. Blocked:
  // blocked_edge() is marked Invalid. before_edge() -> bool is asked before
  // an edge's first check (a caller's poll of its budget and cancel flag):
  // false leaves the edge unchecked.
  template <class RoadmapT, class BeforeEdge = bool (*)()>
  SegmentState advance(RoadmapT& map, std::int64_t max_checks,
                       BeforeEdge before_edge = []() noexcept { return true; }) noexcept {
    if (state_ != SegmentState::Pending) return state_;
    for (; at_ < count_; ++at_) {
      const EdgeId e = edges_[at_];
      if (map.edge_state(e) == EdgeState::Valid) continue;
      if (!in_edge_) {
        if (!before_edge()) return SegmentState::Pending;
        local_.begin_segment(progress_, map.config((*path_)[at_]), map.config((*path_)[at_ + 1]), false);
        in_edge_ = true;
      }
      const SegmentState st = local_.advance_segment(progress_, max_checks);
      if (st == SegmentState::Pending) return SegmentState::Pending;  // out of allowance: resume here
      in_edge_ = false;
      map.set_edge_state(e, st == SegmentState::Free ? EdgeState::Valid : EdgeState::Invalid);
      if (st != SegmentState::Free) {
        blocked_ = e;
        return state_ = SegmentState::Blocked;
      }
      ++at_;
      return SegmentState::Pending;  // one edge per call
    }
    return state_ = SegmentState::Free;
  }

  SegmentState state() const noexcept { return state_; }
  EdgeId blocked_edge() const noexcept { return blocked_; }

 private:
  using Local = LocalPlanner<Validity, Distance>;

  Local local_{Validity{}};  // the straight-line check of one edge at a time
  const NodePath<N>* path_ = nullptr;
  std::array<EdgeId, N> edges_{};  // edges_[i] joins path node i to node i + 1
  std::size_t count_ = 0;
  std::size_t at_ = 0;        // the path edge being checked
  bool in_edge_ = false;      // progress_ holds its check in progress
  SegmentProgress progress_;
  EdgeId blocked_ = kNoEdge;
  SegmentState state_ = SegmentState::Blocked;
};

}  // namespace handplan
