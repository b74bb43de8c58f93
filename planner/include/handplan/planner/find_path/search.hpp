// FIND PATH step 2d: search the roadmap for a path from θ_ini to θ_goal. No
// search while start and goal lie in different components (one unit); else
// A* (one unit, which only opens a step: the costliest unit without a
// check). In paper mode every edge is already checked and A*'s path is the
// path. In lazy mode the path's unchecked edges are checked in the lazy
// order of params.lazy_order — coarse to fine over the whole path
// (PathSweep, path_sweep.hpp) or edge by edge from the start side
// (EdgeWalk, edge_walk.hpp) — paused and resumed when the step's allowance
// runs out; a blocked edge is marked Invalid and A* runs again.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/edge_walk.hpp"
#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/step_budget.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/path_sweep.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/search.hpp"

namespace handplan::find_path {

template <class Map>
class RoadmapSearch {
 public:
  // A new query: no edge has a verified level yet.
  void reset() noexcept { edge_levels_.fill(0); }
  // A search of this dimension's roadmap; nothing is searched yet.
  void begin(NodeId start, NodeId goal) noexcept {
    start_ = start;
    goal_ = goal;
    stage_ = Stage::Components;
  }

  // InProgress: paused; Ok: a path, path(); NoPath: none at this j; an
  // error of the search (a full heap or path buffer).
  Status advance(StepBudget& budget, Context<Map>& ctx) noexcept {
    while (budget.allows(true, stage_ == Stage::AStar)) {
      const Status st = unit(ctx, budget.left());
      budget.charge();
      if (st != Status::InProgress) return st;
    }
    return Status::InProgress;
  }

  const DefaultNodePath& path() const noexcept { return node_path_; }

 private:
  enum class Stage : std::uint8_t { Components, AStar, LazyCheck };
  static constexpr std::size_t kPath = static_cast<std::size_t>(kPathCapacity);

  Status unit(Context<Map>& ctx, std::int64_t left) noexcept {
    Map& map = ctx.map;
    const PlannerParams& p = ctx.params;
    switch (stage_) {
      case Stage::Components:
        if (!map.same_component(start_, goal_)) return Status::NoPath;
        ctx.report().start_goal_connected = true;
        stage_ = Stage::AStar;
        return Status::InProgress;
      case Stage::AStar: {
        const SearchResult sr = search_.astar(map, start_, goal_, node_path_);
        if (sr.status != Status::Ok) return sr.status;
        if (!sr.found) return Status::NoPath;
        if (p.mode != EdgeMode::Lazy) return Status::Ok;
        const auto edge_into = [this](NodeId n) noexcept { return search_.edge_into(n); };
        if (p.lazy_order == LazyOrder::CoarseToFine) {
          sweep_.begin(CheckerValidity{&ctx.checker}, map, node_path_, edge_into, p.edge_resolution,
                       edge_levels_.data());
        } else {
          walk_.begin(CheckerValidity{&ctx.checker}, node_path_, edge_into, p.edge_resolution);
        }
        stage_ = Stage::LazyCheck;
        return Status::InProgress;
      }
      case Stage::LazyCheck: {
        const SegmentState st = p.lazy_order == LazyOrder::CoarseToFine ? sweep_.advance(map, left)
                                                                         : walk_.advance(map, left);
        if (st == SegmentState::Pending) return Status::InProgress;  // resume here
        if (st == SegmentState::Free) return Status::Ok;
        stage_ = Stage::AStar;  // blocked: search again without that edge
        return Status::InProgress;
      }
    }
    return Status::InProgress;
  }

  GraphSearch<Map::kMaxNodes> search_;
  DefaultNodePath node_path_;
  PathSweep<kPath, CheckerValidity> sweep_;
  EdgeWalk<kPath, CheckerValidity> walk_;
  std::array<std::int8_t, Map::kMaxEdges> edge_levels_{};  // per edge: bisection levels verified free (path_sweep.hpp)
  NodeId start_ = kNoNode, goal_ = kNoNode;
  Stage stage_ = Stage::Components;
};

}  // namespace handplan::find_path
