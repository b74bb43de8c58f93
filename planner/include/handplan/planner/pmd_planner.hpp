// FIND PATH (the paper's Section III-A) with HAND MOTION (III-B): a PRM whose
// arm configurations lie on the straight line start -> goal (spacing below Δ)
// and whose hand configurations come from the j-dimensional PMD subspace SC^j,
// j = 1 .. H, one roadmap across all j. Allocation-free after construction;
// the object is large (the roadmap): make it static or allocate it once.
//
// Each step of the paper is a cursor of its own under find_path/, with its
// state and an advance(budget) that works until the step's allowance runs
// out: the hand set S (2a, hand_set.hpp), the layers (2b, layers.hpp), the
// connection (2c, connect.hpp) and the search (2d, search.hpp); step() below
// runs them in the paper's order. Not the paper's: the arm-tube proof before
// the first sample (tube_proof.hpp) and the smoothing of the found path.
// See docs/PLANNER.md for the decisions where the paper is vague.
#pragma once

#include <atomic>
#include <cmath>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/find_path/connect.hpp"
#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/hand_set.hpp"
#include "handplan/planner/find_path/layers.hpp"
#include "handplan/planner/find_path/search.hpp"
#include "handplan/planner/find_path/step_budget.hpp"
#include "handplan/planner/find_path/tube_proof.hpp"
#include "handplan/planner/hand_motion.hpp"
#include "handplan/planner/incremental_planner.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/roadmap.hpp"
#include "handplan/planner/smoothing.hpp"

namespace handplan {

template <int MaxNodes = kRoadmapNodes, int MaxEdges = kRoadmapEdges>
class PmdPlanner : public IncrementalPlanner<PmdPlanner<MaxNodes, MaxEdges>> {
 public:
  using Map = Roadmap<MaxNodes, MaxEdges>;

  Status init(const RobotModel* robot, const Scene* scene) noexcept {
    step_ = Step::Idle;
    return checker_.init(robot, scene);
  }
  Status set_scene(const Scene* scene) noexcept { return checker_.set_scene(scene); }
  ConfigChecker& checker() noexcept { return checker_; }
  const Map& roadmap() const noexcept { return map_; }
  const HandMotion& hand_motion() const noexcept { return hand_motion_; }

  // Incremental planning (incremental_planner.hpp; plan() is the whole query
  // at once): begin() checks the query and sets up; each step() works until
  // about `check_budget` collision checks more have been spent (0: no limit)
  // and returns InProgress, or the final status (Ok = solved). A unit of work
  // that makes no check (a node's connections in lazy mode, a search) counts
  // as one check, and a search only opens a step. One unit of work — a
  // sample, a node's connections, a search, a batch of the batched checker —
  // is never split, so a step may overrun its budget by one unit (at most
  // k_neighbors edges in paper mode; less than kBatchLanes checks in a batch).
  Status begin(const PlanRequest& request, PlanResult& result) noexcept;
  Status step(PlanResult& result, std::int64_t check_budget) noexcept;
  bool in_progress() const noexcept { return step_ != Step::Idle && step_ != Step::Done; }

 private:
  // Where the query stands: FIND PATH's steps for the current j, in order.
  enum class Step : std::uint8_t { Idle, TubeProof, HandSet, Layers, Connect, Search, Smooth, Done };

  find_path::Context<Map> context(PlanResult& result) noexcept {
    return {checker_, map_, rng_, hand_motion_, rejections_, req_.params, theta_, k_max_, j_, result};
  }
  void begin_dimension(PlanResult& result) noexcept;
  Status next_dimension(PlanResult& result) noexcept;
  void summarize_dimension(PlanResult& result) noexcept;
  Status begin_smoothing(PlanResult& result) noexcept;
  Status smooth(find_path::StepBudget& budget, PlanResult& result) noexcept;
  Status finish(PlanResult& result, Status st) noexcept;

  ConfigChecker checker_;
  HandMotion hand_motion_;
  Map map_;
  Rng rng_;
  RejectionStats rejections_;
  find_path::ArmLayers theta_{};  // step 1: θ_0 .. θ_{k_max-1}
  find_path::TubeProof tube_proof_;
  find_path::HandSet hand_set_;            // 2a
  find_path::LayerSampling layers_;        // 2b
  find_path::LayerConnection connection_;  // 2c
  find_path::RoadmapSearch<Map> search_;   // 2d
  LocalPlanner<CheckerValidity> smooth_local_{CheckerValidity{nullptr}};
  ShortcutRun<static_cast<std::size_t>(kPathCapacity), CheckerValidity, EuclideanDistance> smoothing_;

  // ---- the state of the query in progress ----
  PlanRequest req_;
  Step step_ = Step::Idle;
  NodeId start_node_ = kNoNode, goal_node_ = kNoNode;
  int k_max_ = 0;
  int j_ = 0;  // the dimension being tried
};

// ---- implementation ---------------------------------------------------------------

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::begin(const PlanRequest& request, PlanResult& result) noexcept {
  result.reset();
  step_ = Step::Idle;
  req_ = request;
  const PlannerParams& p = req_.params;
  if (!(p.delta > 0.0) || p.n_per_dim <= 0 || p.n_per_dim % 2 != 0 || p.max_trials <= 0 || p.rho < 0.0 || p.smoothing_attempts < 0 ||
      p.layer_trial_budget < 0 || p.layer_trial_budget_dims < 0 || p.k_neighbors <= 0 || p.k_neighbors >= kNearestCapacity ||
      !edge_resolution_allowed(p.edge_resolution, checker_.space().robot())) {
    return result.status = Status::InvalidArgument;
  }
  // FIND PATH samples the hand's PMD space: an arm-only robot has none.
  if (checker_.space().hand_dims() == 0) return result.status = Status::InvalidArgument;
  checker_.use(p.checker);
  checker_.reset_counters();
  rejections_.clear();
  rng_.reseed(p.seed);
  map_.clear();
  search_.reset();
  // Every query sets the cap, 0 meaning the compiled capacity: a planner reused
  // after a capped query must not keep that query's cap.
  if (map_.set_max_nodes(p.max_nodes > 0 ? p.max_nodes : MaxNodes) != Status::Ok) {
    return result.status = Status::InvalidArgument;
  }

  DofVector x_start, x_goal;
  int bad = -1;
  Contact contact;
  Status st = prepare_query(checker_, req_, x_start, x_goal, &bad, &contact);
  if (st != Status::Ok) return result.status = st;

  st = prepare_query_hand_motion(checker_.space(), x_start, x_goal, p, hand_motion_, result);
  if (st != Status::Ok) return result.status = st;

  // FIND PATH step 1: arm configurations on the line, spacing strictly below Δ, both ends included.
  const int a = checker_.space().arm_dims();
  const DofVector arm_start = x_start.head(a);
  const DofVector arm_goal = x_goal.head(a);
  const double k_real = std::floor((arm_goal - arm_start).norm() / p.delta) + 2.0;
  if (k_real > kMaxLayers) return result.status = Status::CapacityExhausted;
  k_max_ = static_cast<int>(k_real);
  result.k_max = k_max_;
  for (int k = 0; k < k_max_; ++k) {
    theta_[static_cast<std::size_t>(k)] = arm_start + (arm_goal - arm_start) * (static_cast<double>(k) / (k_max_ - 1));
  }
  // Start and goal are nodes, in the first and the last layer.
  if (map_.add_node(x_start, 0, 0, &start_node_) != Status::Ok ||
      map_.add_node(x_goal, k_max_ - 1, 0, &goal_node_) != Status::Ok) {
    return result.status = Status::CapacityExhausted;
  }
  j_ = 1;
  begin_dimension(result);
  // Before any sample: is the arm's tube blocked at some inner layer?
  tube_proof_.begin();
  step_ = Step::TubeProof;
  return result.status = Status::InProgress;
}

// FIND PATH step 2, one j after the other: 2a -> 2b -> 2c -> 2d, then j + 1
// on the same roadmap, until a path is found or j = H.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::step(PlanResult& result, std::int64_t check_budget) noexcept {
  if (step_ == Step::Idle || step_ == Step::Done) return result.status;
  find_path::StepBudget budget(checker_, req_, check_budget);
  for (;;) {
    find_path::Context<Map> ctx = context(result);
    Status st = Status::Ok;
    switch (step_) {
      case Step::TubeProof:  // not the paper's: no path can pass a blocked layer
        st = tube_proof_.advance(budget, ctx);
        if (st == Status::Ok) step_ = Step::HandSet;
        break;
      case Step::HandSet:  // 2a: S, N hand configurations of SC^j
        st = hand_set_.advance(budget, ctx);
        if (st == Status::Ok) {
          ctx.report().set_size = hand_set_.size();
          layers_.begin();
          // The first dimension also connects start and goal themselves: left to
          // the new nodes' choices alone, either could stay isolated.
          connection_.begin(j_ == 1 ? 0 : map_.node_count());
          step_ = Step::Layers;
        }
        break;
      case Step::Layers:  // 2b: the nodes of every layer θ_k
        st = layers_.advance(budget, ctx, hand_set_);
        if (st == Status::Ok) step_ = Step::Connect;
        break;
      case Step::Connect:  // 2c: the new nodes' edges
        st = connection_.advance(budget, ctx);
        if (st == Status::Ok) {
          summarize_dimension(result);
          search_.begin(start_node_, goal_node_);
          step_ = Step::Search;
        }
        break;
      case Step::Search:  // 2d: a path, or the next j
        st = search_.advance(budget, ctx);
        if (st == Status::Ok) st = begin_smoothing(result);
        if (st == Status::NoPath) st = next_dimension(result);
        break;
      case Step::Smooth:  // not the paper's: shortcuts on the found path
        st = smooth(budget, result);
        break;
      case Step::Idle:
      case Step::Done: break;
    }
    if (st == Status::InProgress) {
      if (budget.stop() != Status::Ok) return finish(result, budget.stop());  // cancelled, or the total budget spent
      return result.status = Status::InProgress;  // this step's allowance spent
    }
    if (st != Status::Ok) return finish(result, st);
    if (step_ == Step::Done) return finish(result, Status::Ok);  // solved, or every dimension tried
  }
}

template <int MaxNodes, int MaxEdges>
void PmdPlanner<MaxNodes, MaxEdges>::begin_dimension(PlanResult& result) noexcept {
  result.dims_tried = j_;
  result.per_dim[static_cast<std::size_t>(j_ - 1)].j = j_;
  hand_set_.begin();
  step_ = Step::HandSet;
}

// No path at this j: the next one on the same roadmap, or the end (NoPath).
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::next_dimension(PlanResult& result) noexcept {
  const int last = req_.params.max_dimension > 0 && req_.params.max_dimension < checker_.space().hand_dims()
                       ? req_.params.max_dimension
                       : checker_.space().hand_dims();
  if (j_ >= last) {
    step_ = Step::Done;
    return Status::Ok;
  }
  ++j_;
  begin_dimension(result);
  return Status::Ok;
}

// This dimension's roadmap in its report: components, most frequent colliding pairs.
template <int MaxNodes, int MaxEdges>
void PmdPlanner<MaxNodes, MaxEdges>::summarize_dimension(PlanResult& result) noexcept {
  DimensionReport& rep = result.per_dim[static_cast<std::size_t>(j_ - 1)];
  rep.components = map_.component_count();
  rep.top_scene_pair = rejections_.most_frequent(ContactKind::Scene, &rep.top_scene_count);
  rep.top_self_pair = rejections_.most_frequent(ContactKind::Self, &rep.top_self_count);
  rejections_.clear();
}

// The found path, to be smoothed (query.hpp's finish_path, resumable).
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::begin_smoothing(PlanResult& result) noexcept {
  const Status st = waypoints_from_nodes(map_, search_.path(), result.path);
  if (st != Status::Ok) return st;
  result.solved = true;
  result.dimension = j_;
  const PlannerParams& p = req_.params;
  smooth_local_ = LocalPlanner<CheckerValidity>(CheckerValidity{&checker_}, p.edge_resolution);
  ShortcutOptions options;
  options.max_attempts = p.smoothing && result.path.size() > 2 ? p.smoothing_attempts : 0;
  options.max_checks = smoothing_check_budget(checker_, p, &options.max_attempts);
  smoothing_.begin(result.path, smooth_local_, rng_, options);
  step_ = Step::Smooth;
  return Status::Ok;
}

// A found path is always returned: the cancel flag and the total budget do
// not stop the smoothing, which stops itself when the budget is spent
// (ShortcutOptions::max_checks) or after smoothing_attempts.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::smooth(find_path::StepBudget& budget, PlanResult& result) noexcept {
  while (budget.allows(false)) {
    const bool more = smoothing_.advance(budget.left()) == Status::InProgress;
    budget.charge();
    if (more) continue;
    result.smoothed = smoothing_.result().status == Status::Ok && smoothing_.result().shortcuts > 0;
    measure_path(checker_, result);
    step_ = Step::Done;
    return Status::Ok;
  }
  return Status::InProgress;
}

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::finish(PlanResult& result, Status st) noexcept {
  step_ = Step::Done;
  result.nodes = map_.node_count();
  result.edges = map_.edge_count();
  if (st == Status::Ok && result.solved) {
    result.status = Status::Ok;  // smoothed and measured by smooth()
  } else {
    result.solved = false;
    result.status = st == Status::Ok ? Status::NoPath : st;
  }
  result.collision_checks = checker_.checks();
  return result.status;
}

}  // namespace handplan
