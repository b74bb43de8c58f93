// The full-space PRM baseline: a classic PRM over the whole joint-range box
// (full_space.hpp), in the same framework as FIND PATH — the same query front
// door and smoothing (query.hpp), configuration checker, straight-line local
// planner, roadmap, k-nearest and graph search — so that the comparison
// measures the sampling space and nothing else.
//
// Start and goal are the first two nodes, the goal connected to the start at
// once (a free straight line is found by the first search). Then: draw a
// uniform sample, keep it as a node if it is valid, connect it to its
// k_neighbors nearest earlier nodes within prm_radius (0: no radius) —
//   EdgeMode::Paper  every edge checked by the local planner as it is added,
//                    only free ones kept;
//   EdgeMode::Lazy   edges added unchecked; those along candidate paths are
//                    checked one candidate at a time, coarse to fine over the
//                    path (path_sweep.hpp, as FIND PATH) or edge by edge
//                    (edge_walk.hpp, as FIND PATH) per params.lazy_order.
// Every prm_batch nodes, when start and goal share a component, search. The
// samples are drawn and checked a batch at a time under the batched check
// (SampleBatch, full_space.hpp): the same samples and verdicts, in order.
// Stops: solved; node limit, sample limit or a full edge buffer (after one
// last search); check budget; cancel. full_space.hpp gives the statuses.
//
// Allocation-free and exception-free after construction. The object is large
// (a roadmap and a search workspace: ~2 MB at the default capacities): make it
// static or allocate it once.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/edge_walk.hpp"
#include "handplan/planner/full_space.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/nearest.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/path.hpp"
#include "handplan/planner/path_sweep.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/roadmap.hpp"
#include "handplan/planner/search.hpp"

namespace handplan {

template <int MaxNodes = kRoadmapNodes, int MaxEdges = kRoadmapEdges>
class PrmPlanner {
  static_assert(MaxNodes >= 2, "the roadmap needs room for start and goal");

 public:
  using Map = Roadmap<MaxNodes, MaxEdges>;

  Status init(const RobotModel* robot, const Scene* scene) noexcept { return checker_.init(robot, scene); }
  Status set_scene(const Scene* scene) noexcept { return checker_.set_scene(scene); }
  ConfigChecker& checker() noexcept { return checker_; }
  // The roadmap of the last query: node 0 is the start, node 1 the goal.
  const Map& roadmap() const noexcept { return map_; }

  // Plans request.start -> request.goal. The status is also in result.status:
  // Ok (solved, result.path from start to goal in planning coordinates,
  // smoothed if params.smoothing), an outcome (NoPath, BudgetExhausted,
  // Cancelled), an error of the query (prepare_query) or InvalidArgument for
  // bad parameters, CapacityExhausted (see full_space.hpp).
  Status plan(const PlanRequest& request, PlanResult& result) noexcept;

 private:
  using Local = LocalPlanner<CheckerValidity>;
  // The sweep's validity: polls the budget and the cancel flag before each
  // check or batch (a refusal then ends the run; the edge it marked is not
  // really invalid).
  struct PollingValidity {
    ConfigChecker* checker = nullptr;
    const PlanRequest* request = nullptr;
    Status* stop = nullptr;
    bool operator()(const DofVector& x) const noexcept {
      *stop = poll_stop(*checker, *request);
      return *stop == Status::Ok && checker->valid(x);
    }
    // A batch of the sweep's points (raked over the path's edges), polled once:
    // a refusal reads as its first point invalid, evaluated none.
    BatchVerdict batch(const DofVector* xs, int n) const noexcept {
      *stop = poll_stop(*checker, *request);
      if (*stop != Status::Ok) return BatchVerdict{0, 0, true};
      return checker->valid_batch(xs, n);
    }
  };

  // Edges from node n to its nearest earlier nodes.
  Status connect_node(NodeId n, const PlanRequest& request, Local& local, DimensionReport& rep) noexcept;
  // A search when start and goal share a component; *found says whether
  // node_path_ now holds a (verified) path.
  Status search(NodeId start, NodeId goal, const PlanRequest& request, bool* found) noexcept;

  ConfigChecker checker_;
  Map map_;
  GraphSearch<MaxNodes> search_;
  Rng rng_;
  SampleBatch samples_;
  RejectionStats rejections_;
  DefaultNeighborList near_;
  DefaultNodePath node_path_;
  PathSweep<static_cast<std::size_t>(kPathCapacity), PollingValidity> sweep_;
  EdgeWalk<static_cast<std::size_t>(kPathCapacity), CheckerValidity> walk_;
  std::array<std::int8_t, MaxEdges> edge_levels_{};  // per edge: bisection levels verified free (path_sweep.hpp)
};

// ---- implementation ---------------------------------------------------------------

template <int MaxNodes, int MaxEdges>
Status PrmPlanner<MaxNodes, MaxEdges>::connect_node(NodeId n, const PlanRequest& request, Local& local,
                                                    DimensionReport& rep) noexcept {
  const PlannerParams& p = request.params;
  const double radius = p.prm_radius > 0.0 ? p.prm_radius : std::numeric_limits<double>::infinity();
  const auto others = [n](NodeId m) noexcept { return m != n; };
  Status st = k_nearest(map_, map_.config(n), static_cast<std::size_t>(p.k_neighbors), near_, others, radius);
  if (st != Status::Ok) return st;
  for (const Neighbor& nb : near_) {
    EdgeState state = EdgeState::Unchecked;
    if (p.mode == EdgeMode::Paper) {
      st = poll_stop(checker_, request);
      if (st != Status::Ok) return st;
      // Both ends are nodes, hence valid: only the interior is checked.
      if (!local.check_segment(map_.config(n), map_.config(nb.id), false)) continue;
      state = EdgeState::Valid;
    }
    st = map_.add_edge(n, nb.id, nb.distance, state);
    if (st != Status::Ok) return st;
    ++rep.edges_added;
  }
  return Status::Ok;
}

template <int MaxNodes, int MaxEdges>
Status PrmPlanner<MaxNodes, MaxEdges>::search(NodeId start, NodeId goal, const PlanRequest& request,
                                              bool* found) noexcept {
  *found = false;
  if (!map_.same_component(start, goal)) return Status::Ok;
  if (request.params.mode == EdgeMode::Paper) {
    const SearchResult r = search_.astar(map_, start, goal, node_path_);
    *found = r.status == Status::Ok && r.found;
    return r.status;
  }
  Status stop = Status::Ok;
  if (request.params.lazy_order == LazyOrder::CoarseToFine) {
    const PollingValidity polling{&checker_, &request, &stop};
    for (;;) {
      const SearchResult r = search_.astar(map_, start, goal, node_path_);
      if (r.status != Status::Ok) return r.status;
      if (!r.found) break;  // no candidate left
      sweep_.begin(polling, map_, node_path_, [this](NodeId n) noexcept { return search_.edge_into(n); },
                   request.params.edge_resolution, edge_levels_.data());
      const SegmentState swept = sweep_.advance(map_, 0);
      if (stop != Status::Ok) return stop;
      if (swept == SegmentState::Free) {
        *found = true;
        return Status::Ok;
      }
    }
    map_.rebuild_components();
    return Status::Ok;
  }
  // Edge by edge (edge_walk.hpp, FIND PATH's walk): the budget and the cancel
  // flag are polled before every edge, so that the search does not run on after a stop.
  const auto poll = [&]() noexcept {
    stop = poll_stop(checker_, request);
    return stop == Status::Ok;
  };
  for (;;) {
    const SearchResult r = search_.astar(map_, start, goal, node_path_);
    if (r.status != Status::Ok) return r.status;
    if (!r.found) break;  // no candidate left
    walk_.begin(CheckerValidity{&checker_}, node_path_, [this](NodeId n) noexcept { return search_.edge_into(n); },
                request.params.edge_resolution);
    SegmentState walked = SegmentState::Pending;
    while (walked == SegmentState::Pending && stop == Status::Ok) walked = walk_.advance(map_, 0, poll);
    if (stop != Status::Ok) return stop;
    if (walked == SegmentState::Free) {
      *found = true;
      return Status::Ok;
    }
  }
  // Invalidated edges may have split the component: recompute, so that the
  // next batch searches only when a path may exist.
  map_.rebuild_components();
  return Status::Ok;
}

template <int MaxNodes, int MaxEdges>
Status PrmPlanner<MaxNodes, MaxEdges>::plan(const PlanRequest& request, PlanResult& result) noexcept {
  result.reset();
  const PlannerParams& p = request.params;
  if (check_full_space_params(p, MaxNodes, checker_.space().robot()) != Status::Ok || p.k_neighbors <= 0 ||
      p.k_neighbors > kNearestCapacity || !(p.prm_radius >= 0.0) || p.prm_batch <= 0) {
    return result.status = Status::InvalidArgument;
  }
  const int limit = full_space_node_limit(p, MaxNodes);
  if (limit < 2) return result.status = Status::InvalidArgument;
  map_.clear();
  map_.set_max_nodes(limit);  // 2..MaxNodes on an empty roadmap: cannot fail
  edge_levels_.fill(0);
  samples_.reset();
  DofVector x_start, x_goal;
  Status st = begin_full_space_run(checker_, rejections_, rng_, request, result, x_start, x_goal);
  if (st != Status::Ok) return result.status = st;
  DimensionReport& rep = result.per_dim[0];
  Local local(CheckerValidity{&checker_}, p.edge_resolution);

  NodeId start = kNoNode;
  NodeId goal = kNoNode;
  map_.add_node(x_start, 0, 0, &start);  // limit >= 2: both fit
  map_.add_node(x_goal, 0, 0, &goal);
  bool found = false;
  st = connect_node(goal, request, local, rep);
  if (st == Status::Ok) st = search(start, goal, request, &found);

  const int dims = checker_.space().dims();
  const std::int64_t max_samples = static_cast<std::int64_t>(p.max_trials) * limit;
  int since_search = 0;
  DofVector x;
  while (st == Status::Ok && !found) {
    // Limits that end the sampling; the nodes since the last search still get one.
    Status end = Status::Ok;
    if (map_.nodes_full()) {
      end = node_limit_status(limit, MaxNodes);
    } else if (rep.samples >= max_samples) {
      end = Status::NoPath;
    }
    if (end != Status::Ok) {
      if (since_search > 0) st = search(start, goal, request, &found);
      if (st == Status::Ok && !found) st = end;
      break;
    }
    st = poll_stop(checker_, request);
    if (st != Status::Ok) break;

    // The batched check draws a batch of samples at once, up to the sample limit.
    const std::int64_t left = max_samples - rep.samples;
    const int lanes = checker_.kind() == CheckerKind::Batched ? (left < kBatchLanes ? static_cast<int>(left) : kBatchLanes) : 1;
    if (!samples_.next(checker_, rng_, dims, lanes, x, rep, rejections_)) continue;
    NodeId n = kNoNode;
    map_.add_node(x, 0, 1, &n);  // not full: checked above
    ++rep.nodes_added;
    ++since_search;
    st = connect_node(n, request, local, rep);
    if (st == Status::CapacityExhausted) {  // the edge buffer is full
      st = search(start, goal, request, &found);
      if (st == Status::Ok && !found) st = Status::CapacityExhausted;
      break;
    }
    if (st == Status::Ok && since_search >= p.prm_batch) {
      since_search = 0;
      st = search(start, goal, request, &found);
    }
  }

  samples_.rewind(rng_);
  result.nodes = map_.node_count();
  result.edges = map_.edge_count();
  rep.components = map_.component_count();
  rep.start_goal_connected = found || map_.same_component(start, goal);
  summarize_rejections(rejections_, rep);
  if (found) {
    st = waypoints_from_nodes(map_, node_path_, result.path);
    if (st == Status::Ok) {
      result.solved = true;
      finish_path(checker_, p, rng_, result);
    }
  }
  result.status = st;
  result.collision_checks = checker_.checks();
  return result.status;
}

// Instantiated once in the core library (planner/src/baselines.cpp).
extern template class PrmPlanner<kRoadmapNodes, kRoadmapEdges>;

}  // namespace handplan
