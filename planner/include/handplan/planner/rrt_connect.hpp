// The full-space RRT-Connect baseline (Kuffner & LaValle 2000) over the whole
// joint-range box (full_space.hpp), in the same framework as FIND PATH: the
// same query front door and smoothing (query.hpp), configuration checker and
// straight-line local planner.
//
// Two trees, rooted at the start and at the goal, take turns: the active tree
// EXTENDs from its node nearest to a uniform sample by at most rrt_step
// (normalized units) toward it; if that worked, the other tree CONNECTs —
// EXTENDs toward the new node again and again until it reaches it (solved) or
// is trapped. Then the trees swap roles. No goal bias (standard RRT-Connect).
// Each extension checks its new configuration, then the segment from its
// parent with the local planner at params.edge_resolution; while few new
// configurations are rejected (lead_in_batch), the new configuration goes
// first in the segment's first batch instead (LeadCheck), with the verdict,
// reason and contact of checking it alone. Nearest neighbours
// by brute force (Euclidean in planning coordinates), ties to the older node.
// The path is the chain start root .. meeting node .. goal root, then smoothed
// (params.smoothing). Stops and their statuses: full_space.hpp; both trees
// together hold at most the node limit.
//
// The trees live in one fixed pool (tree 0 fills it from the front, tree 1
// from the back), a parent index per node. Allocation-free and exception-free
// after construction; ~0.7 MB at the default capacity: make it static or
// allocate it once.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/full_space.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/tree_pair.hpp"

namespace handplan {

template <int MaxNodes = kRoadmapNodes>
class RrtConnectPlanner {
  static_assert(MaxNodes >= 2, "two trees need room for their roots");

 public:
  static constexpr int kMaxNodes = MaxNodes;

  Status init(const RobotModel* robot, const Scene* scene) noexcept { return checker_.init(robot, scene); }
  Status set_scene(const Scene* scene) noexcept { return checker_.set_scene(scene); }
  ConfigChecker& checker() noexcept { return checker_; }

  // Plans request.start -> request.goal; statuses as PrmPlanner::plan. A path
  // of more than kPathCapacity nodes is CapacityExhausted.
  Status plan(const PlanRequest& request, PlanResult& result) noexcept;

  // The trees of the last query (tree 0 from the start, tree 1 from the goal):
  // node i's configuration and its parent's index in the same tree (-1: root).
  int tree_size(int tree) const noexcept { return trees_.size(tree); }
  const DofVector& tree_node(int tree, int i) const noexcept { return trees_.node(tree, i); }
  int tree_parent(int tree, int i) const noexcept { return trees_.parent(tree, i); }

 private:
  enum class Extend : std::uint8_t { Trapped, Advanced, Reached, Full };
  using Local = LocalPlanner<CheckerValidity>;

  static constexpr std::size_t at(int i) noexcept { return static_cast<std::size_t>(i); }
  int node_count() const noexcept { return trees_.total(); }
  int nearest(int tree, const DofVector& q) const noexcept { return trees_.nearest(tree, q); }
  // One EXTEND of `tree` from its node `from` toward `target`. *added: the
  // node that ends there (Advanced, Reached). *stop: Cancelled or
  // BudgetExhausted when polling stopped it (then Trapped).
  Extend extend(int tree, int from, const DofVector& target, const PlanRequest& request, int limit, double resolution,
                DimensionReport& rep, int* added, Status* stop) noexcept;

  ConfigChecker checker_;
  Rng rng_;
  RejectionStats rejections_;
  TreePair<MaxNodes> trees_;
};

// ---- implementation ---------------------------------------------------------------

template <int MaxNodes>
typename RrtConnectPlanner<MaxNodes>::Extend RrtConnectPlanner<MaxNodes>::extend(
    int tree, int from, const DofVector& target, const PlanRequest& request, int limit, double resolution,
    DimensionReport& rep, int* added, Status* stop) noexcept {
  const DofVector& q_from = trees_.node(tree, from);
  const DofVector delta = target - q_from;
  const double d = delta.norm();
  if (d == 0.0) {  // already there
    *added = from;
    return Extend::Reached;
  }
  if (node_count() >= limit) return Extend::Full;
  *stop = poll_stop(checker_, request);
  if (*stop != Status::Ok) return Extend::Trapped;
  const double step = request.params.rrt_step;
  const bool reaches = d <= step;
  // Reaching copies the target exactly, so meeting trees share the configuration bit for bit.
  const DofVector x = reaches ? target : DofVector(q_from + (step / d) * delta);
  if (!lead_in_batch(rep)) {
    if (!check_counted(checker_, x, rep, rejections_)) return Extend::Trapped;
    if (!Local(CheckerValidity{&checker_}, resolution).check_segment(q_from, x, false)) return Extend::Trapped;
  } else {
    // x first in its segment's first batch, decided as a check of x alone.
    LeadCheck lead;
    lead.pending = true;
    const bool free = Local(CheckerValidity{&checker_, &lead}, resolution).check_segment(q_from, x, true);
    if (!lead.decided) {  // blocked before any check (a segment too long to sample)
      check_counted(checker_, x, rep, rejections_);
      return Extend::Trapped;
    }
    count_sample(lead.valid, lead.why, lead.contact, rep, rejections_);
    if (!lead.valid || !free) return Extend::Trapped;
  }
  *added = trees_.add(tree, x, from);
  return reaches ? Extend::Reached : Extend::Advanced;
}

template <int MaxNodes>
Status RrtConnectPlanner<MaxNodes>::plan(const PlanRequest& request, PlanResult& result) noexcept {
  result.reset();
  const PlannerParams& p = request.params;
  if (check_full_space_params(p, MaxNodes, checker_.space().robot()) != Status::Ok || !(p.rrt_step > 0.0) || !std::isfinite(p.rrt_step)) {
    return result.status = Status::InvalidArgument;
  }
  const int limit = full_space_node_limit(p, MaxNodes);
  if (limit < 2) return result.status = Status::InvalidArgument;
  trees_.clear();
  DofVector x_start, x_goal;
  Status st = begin_full_space_run(checker_, rejections_, rng_, request, result, x_start, x_goal);
  if (st != Status::Ok) return result.status = st;
  DimensionReport& rep = result.per_dim[0];
  trees_.reset(x_start, x_goal);

  const int dims = checker_.space().dims();
  const std::int64_t max_iterations = static_cast<std::int64_t>(p.max_trials) * limit;
  std::array<int, 2> meet{-1, -1};  // the meeting node in each tree
  bool found = false;
  int a = 0;  // the tree that extends toward the sample this iteration
  DofVector x_rand;
  for (std::int64_t iteration = 0; st == Status::Ok && !found; ++iteration, a = 1 - a) {
    if (iteration >= max_iterations) {
      st = Status::NoPath;
      break;
    }
    st = poll_stop(checker_, request);
    if (st != Status::Ok) break;
    sample_full_space(rng_, dims, x_rand);
    int new_a = -1;
    const Extend ea = extend(a, nearest(a, x_rand), x_rand, request, limit, p.edge_resolution, rep, &new_a, &st);
    if (ea == Extend::Full) st = node_limit_status(limit, MaxNodes);
    if (st != Status::Ok || ea == Extend::Trapped) continue;
    // CONNECT: the other tree extends toward the new node until it gets there or is trapped.
    const int b = 1 - a;
    const DofVector& target = trees_.node(a, new_a);
    int from = nearest(b, target);  // afterwards the node just added is always the nearest
    for (;;) {
      int new_b = -1;
      const Extend eb = extend(b, from, target, request, limit, p.edge_resolution, rep, &new_b, &st);
      if (eb == Extend::Full) st = node_limit_status(limit, MaxNodes);
      if (st != Status::Ok || eb == Extend::Trapped) break;
      if (eb == Extend::Reached) {
        found = true;
        meet[at(a)] = new_a;
        meet[at(b)] = new_b;
        break;
      }
      from = new_b;
    }
  }

  result.nodes = node_count();
  result.edges = node_count() - 2;  // one per non-root node
  rep.nodes_added = result.nodes - 2;
  rep.edges_added = result.edges;
  rep.components = found ? 1 : 2;
  rep.start_goal_connected = found;
  summarize_rejections(rejections_, rep);
  if (found) {
    // start .. meet[0] from tree 0, then tree 1 from meet[1]'s parent to the
    // goal (meet[1] has meet[0]'s configuration).
    if (trees_.write_path(meet[0], meet[1], result.path)) {
      result.solved = true;
      finish_path(checker_, p, rng_, result);
    } else {
      st = Status::CapacityExhausted;  // longer than kPathCapacity
    }
  }
  result.status = st;
  result.collision_checks = checker_.checks();
  return result.status;
}

// Instantiated once in the core library (planner/src/baselines.cpp).
extern template class RrtConnectPlanner<kRoadmapNodes>;

}  // namespace handplan
