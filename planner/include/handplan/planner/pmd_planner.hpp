// FIND PATH (the paper's Section III-A) with HAND MOTION (III-B): a PRM whose
// arm configurations lie on the straight line start -> goal (spacing below Δ)
// and whose hand configurations come from the j-dimensional PMD subspace SC^j,
// j = 1 .. H, one roadmap across all j. Allocation-free after construction;
// the object is large (the roadmap): make it static or allocate it once.
// See docs/PLANNER.md for the decisions where the paper is vague.
#pragma once

#include <atomic>
#include <cmath>

#include "handplan/config/capacities.hpp"
#include "handplan/geometry/arm_box_proof.hpp"
#include "handplan/planner/hand_motion.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/nearest.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/path_sweep.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/roadmap.hpp"
#include "handplan/planner/search.hpp"
#include "handplan/planner/smoothing.hpp"

namespace handplan {

// Interval evaluations the arm-tube proof may spend per layer (arm_box_proof.hpp).
inline constexpr int kTubeProofBoxes = 256;

// The arm-tube proof of one layer: does every arm configuration of the box
// [centre - rho, centre + rho] ∩ [0,1]^n (normalized; the box holds FIND
// PATH's ball of radius rho) collide through the robot's rigid shapes, for
// any hand? Widened by a hair: the ball's draws and the normalized -> rad map
// round.
inline ArmBoxProof prove_tube_layer(const RobotModel& robot, const Scene& scene, const DofVector& centre, double rho,
                                    int max_boxes = kTubeProofBoxes) noexcept {
  constexpr double kSlack = 1e-9;
  std::array<double, kMaxArmJoints> lo{}, hi{};
  for (int i = 0; i < robot.arm_dofs; ++i) {
    const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
    lo[static_cast<std::size_t>(i)] = denormalize(d, std::fmax(0.0, centre[i] - rho - kSlack)) - kSlack;
    hi[static_cast<std::size_t>(i)] = denormalize(d, std::fmin(1.0, centre[i] + rho + kSlack)) + kSlack;
  }
  return prove_arm_box_collides(robot, scene, lo.data(), hi.data(), max_boxes);
}

template <int MaxNodes = kRoadmapNodes, int MaxEdges = kRoadmapEdges>
class PmdPlanner {
 public:
  using Map = Roadmap<MaxNodes, MaxEdges>;

  Status init(const RobotModel* robot, const Scene* scene) noexcept {
    phase_ = Phase::Idle;
    return checker_.init(robot, scene);
  }
  Status set_scene(const Scene* scene) noexcept { return checker_.set_scene(scene); }
  ConfigChecker& checker() noexcept { return checker_; }
  const Map& roadmap() const noexcept { return map_; }
  const HandMotion& hand_motion() const noexcept { return hand_motion_; }

  // The whole query at once: begin() then step() until it is done.
  Status plan(const PlanRequest& request, PlanResult& result) noexcept {
    Status st = begin(request, result);
    while (st == Status::InProgress) st = step(result, 0);
    return st;
  }

  // Incremental planning (a controller spreads a query over its cycles):
  // begin() checks the query and sets up; each step() works until about
  // `check_budget` collision checks more have been spent (0: no limit) and
  // returns InProgress, or the final status (Ok = solved). A unit of work
  // that makes no check (a node's connections in lazy mode, a search) counts
  // as one check, and a search only opens a step. One unit of work — a
  // sample, a node's connections, a search, a batch of the batched checker —
  // is never split, so a step may overrun its budget by one unit (at most
  // k_neighbors edges in paper mode; less than kBatchLanes checks in a batch).
  Status begin(const PlanRequest& request, PlanResult& result) noexcept;
  Status step(PlanResult& result, std::int64_t check_budget) noexcept;
  bool in_progress() const noexcept { return phase_ != Phase::Idle && phase_ != Phase::Done; }

 private:
  enum class Phase : std::uint8_t { Idle, TubeProof, BuildSet, Layers, Connect, Search, Smooth, Done };
  enum class SearchStage : std::uint8_t { Start, AStar, Edges };

  struct SetEntry {
    PmdVector glove;
    std::int8_t hand_self = -1;  // cached self-collision verdict of this hand: -1 unknown, 0 colliding, 1 free
  };

  bool cancelled() const noexcept { return req_.cancel != nullptr && req_.cancel->load(std::memory_order_relaxed); }
  // Does the per-layer trial budget stop trials at this j (docs/PLANNER.md)?
  bool budget_applies() const noexcept {
    const PlannerParams& p = req_.params;
    return p.layer_trial_budget > 0 && (p.layer_trial_budget_dims == 0 || j_ <= p.layer_trial_budget_dims);
  }
  bool over_total_budget() const noexcept {
    return req_.params.max_checks > 0 && checker_.checks() >= req_.params.max_checks;
  }
  void compose(const DofVector& arm, const PmdVector& glove, DofVector& x) const noexcept {
    const int a = checker_.space().arm_dims();
    x.resize(a + glove.size());
    x.head(a) = arm.head(a);
    x.segment(a, glove.size()) = glove;
  }
  // HAND MOTION steps 5-7: s uniform in [0,1)^j -> e = SC^j (2s - 1) + e_mid^j -> glove.
  // A hand outside its joint ranges is left to the checker (counted as joint_range).
  void draw_hand(int j, PmdVector& glove) noexcept {
    PmdVector s(j), e;
    for (int i = 0; i < j; ++i) s[i] = rng_.uniform();
    hand_motion_point(hand_motion_, j, s, e);
    hand_motion_glove_of(hand_motion_, e, glove);
  }
  void draw_arm_near(const DofVector& center, double rho, DofVector& arm) noexcept;
  bool check(const DofVector& x, DimensionReport& rep, int hand_self_known, Contact* contact_out) noexcept;
  Status finish(PlanResult& result, Status st) noexcept;
  void start_dimension(PlanResult& result) noexcept;
  // One unit of each phase.
  Status tube_proof_unit(PlanResult& result) noexcept;
  Status build_set_unit(PlanResult& result) noexcept;
  Status layer_unit(PlanResult& result) noexcept;
  Status connect_unit(PlanResult& result) noexcept;
  // The units that check segments take the step's remaining check allowance
  // (`left`, 0 = no limit) and pause inside a segment when it runs out.
  Status search_unit(PlanResult& result, std::int64_t left) noexcept;
  Status search_found(PlanResult& result) noexcept;
  Status search_failed(PlanResult& result) noexcept;
  Status smooth_unit(PlanResult& result, std::int64_t left) noexcept;

  ConfigChecker checker_;
  HandMotion hand_motion_;
  Map map_;
  GraphSearch<MaxNodes> search_;
  Rng rng_;
  std::array<DofVector, kMaxLayers> layers_{};
  std::array<SetEntry, kMaxHandSet> set_{};
  RejectionStats rejections_;
  DefaultNodePath node_path_;

  // ---- the state of the query in progress ----
  PlanRequest req_;
  Phase phase_ = Phase::Idle;
  NodeId start_node_ = kNoNode, goal_node_ = kNoNode;
  int k_max_ = 0;
  int j_ = 0;                 // current dimension
  int set_size_ = 0;
  int set_side_ = 0, set_found_ = 0;                   // BuildSet
  std::int64_t set_tries_ = 0;                         // up to T * N/2: beyond an int
  int layer_k_ = 0, layer_s_ = 0, layer_trial_ = -1;    // Layers: trial -1 = the S sample itself
  int layer_nodes_ = 0;
  int layer_failed_run_ = 0;  // resampling trials failed in a row at this layer
  int proof_k_ = 1;           // TubeProof: the next inner layer to prove blocked
  NodeId first_new_ = 0, connect_next_ = 0;            // Connect
  SearchStage search_stage_ = SearchStage::Start;      // Search
  std::size_t search_edge_ = 1;                        // EdgeByEdge: the path's edge being checked
  bool edge_started_ = false;
  SegmentProgress edge_progress_;
  PathSweep<static_cast<std::size_t>(kPathCapacity), CheckerValidity> sweep_{CheckerValidity{nullptr}};  // CoarseToFine
  std::array<std::int8_t, MaxEdges> edge_levels_{};    // per edge: bisection levels verified free (path_sweep.hpp)
  LocalPlanner<CheckerValidity> smooth_local_{CheckerValidity{nullptr}};  // Smooth
  ShortcutRun<static_cast<std::size_t>(kPathCapacity), CheckerValidity, EuclideanDistance> smoothing_;
};

// ---- implementation ---------------------------------------------------------------

template <int MaxNodes, int MaxEdges>
void PmdPlanner<MaxNodes, MaxEdges>::draw_arm_near(const DofVector& center, double rho, DofVector& arm) noexcept {
  const int n = checker_.space().arm_dims();
  arm = center;
  if (rho <= 0.0 || n == 0) return;
  for (int attempt = 0; attempt < 16; ++attempt) {
    // Uniform in the n-ball: a direction by rejection from the cube, radius rho * u^(1/n).
    DofVector dir(n);
    double norm_sq = 0.0;
    do {
      for (int i = 0; i < n; ++i) dir[i] = rng_.uniform(-1.0, 1.0);
      norm_sq = dir.squaredNorm();
    } while (norm_sq > 1.0 || norm_sq < 1e-12);
    const double radius = rho * std::pow(rng_.uniform(), 1.0 / n);
    bool inside = true;
    for (int i = 0; i < n; ++i) {
      arm[i] = center[i] + radius * dir[i] / std::sqrt(norm_sq);
      inside = inside && arm[i] >= 0.0 && arm[i] <= 1.0;
    }
    if (inside) return;
  }
  arm = center;  // the centre is on the line, inside the box
}

template <int MaxNodes, int MaxEdges>
bool PmdPlanner<MaxNodes, MaxEdges>::check(const DofVector& x, DimensionReport& rep, int hand_self_known,
                                           Contact* contact_out) noexcept {
  Rejection why = Rejection::None;
  Contact contact;
  ++rep.samples;
  const bool ok = checker_.valid(x, &why, &contact, hand_self_known);
  if (!ok) {
    rep.rejected[static_cast<std::size_t>(why)] += 1;
    rejections_.note(why, contact);
  }
  if (contact_out != nullptr) *contact_out = contact;
  return ok;
}

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::begin(const PlanRequest& request, PlanResult& result) noexcept {
  result.reset();
  phase_ = Phase::Idle;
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
  edge_levels_.fill(0);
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

  const PlanningSpace& space = checker_.space();
  const int a = space.arm_dims();
  const int h = space.hand_dims();
  HandMotionOptions hm_options;
  hm_options.ordering = p.ordering;
  st = prepare_hand_motion(space.robot().pmd, x_start.segment(a, h), x_goal.segment(a, h), hm_options, hand_motion_);
  if (st != Status::Ok) return result.status = st;
  result.box_grown = hand_motion_.box_grown;

  // FIND PATH step 1: arm configurations on the line, spacing strictly below Δ, both ends included.
  const DofVector arm_start = x_start.head(a);
  const DofVector arm_goal = x_goal.head(a);
  const double k_real = std::floor((arm_goal - arm_start).norm() / p.delta) + 2.0;
  if (k_real > kMaxLayers) return result.status = Status::CapacityExhausted;
  k_max_ = static_cast<int>(k_real);
  result.k_max = k_max_;
  for (int k = 0; k < k_max_; ++k) {
    layers_[static_cast<std::size_t>(k)] = arm_start + (arm_goal - arm_start) * (static_cast<double>(k) / (k_max_ - 1));
  }
  // Start and goal are nodes, in the first and the last layer.
  if (map_.add_node(x_start, 0, 0, &start_node_) != Status::Ok ||
      map_.add_node(x_goal, k_max_ - 1, 0, &goal_node_) != Status::Ok) {
    return result.status = Status::CapacityExhausted;
  }
  j_ = 1;
  start_dimension(result);
  // Before any sample: is the arm's tube blocked at some inner layer?
  proof_k_ = 1;
  phase_ = Phase::TubeProof;
  return result.status = Status::InProgress;
}

template <int MaxNodes, int MaxEdges>
void PmdPlanner<MaxNodes, MaxEdges>::start_dimension(PlanResult& result) noexcept {
  result.dims_tried = j_;
  result.per_dim[static_cast<std::size_t>(j_ - 1)].j = j_;
  set_size_ = 0;
  set_side_ = 0;
  set_found_ = 0;
  set_tries_ = 0;
  phase_ = Phase::BuildSet;
}

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::step(PlanResult& result, std::int64_t check_budget) noexcept {
  if (phase_ == Phase::Idle || phase_ == Phase::Done) return result.status;
  // The step's work, in checks: a unit that makes none (connecting a node in
  // lazy mode, a search) counts as one, so that a step does at most
  // `check_budget` units; and a graph search, the costliest unit without a
  // check (~0.1 ms on scenario 2's roadmap), only opens a step.
  std::int64_t spent = 0;
  while (phase_ != Phase::Done) {
    // A found path is always returned: cancellation and the total budget apply
    // until then; the smoothing stops itself when the budget is spent
    // (ShortcutOptions::max_checks) or after smoothing_attempts.
    if (phase_ != Phase::Smooth && cancelled()) return finish(result, Status::Cancelled);
    if (phase_ != Phase::Smooth && over_total_budget()) return finish(result, Status::BudgetExhausted);
    if (check_budget > 0 && (spent >= check_budget || (spent > 0 && phase_ == Phase::Search &&
                                                       search_stage_ == SearchStage::AStar))) {
      return result.status = Status::InProgress;
    }
    const std::int64_t left = check_budget > 0 ? check_budget - spent : 0;
    const std::int64_t checks_before = checker_.checks();
    Status st = Status::Ok;
    switch (phase_) {
      case Phase::TubeProof: st = tube_proof_unit(result); break;
      case Phase::BuildSet: st = build_set_unit(result); break;
      case Phase::Layers: st = layer_unit(result); break;
      case Phase::Connect: st = connect_unit(result); break;
      case Phase::Search: st = search_unit(result, left); break;
      case Phase::Smooth: st = smooth_unit(result, left); break;
      case Phase::Idle:
      case Phase::Done: break;
    }
    if (st != Status::Ok) return finish(result, st);
    const std::int64_t checks = checker_.checks() - checks_before;
    spent += checks > 0 ? checks : 1;
  }
  return finish(result, Status::Ok);  // solved, or every dimension tried
}

// Not the paper's: a proof that the query cannot succeed. Every roadmap edge
// joins layers k-1, k, k+1, so every path has a node in every layer, and a
// node of layer k has its arm within ρ of θ_k (on the line, or a trial's draw
// from that ball, inside [0,1]^n). If every arm configuration of the box
// [θ_k - ρ, θ_k + ρ] ∩ [0,1]^n (which holds the ball) collides through the
// robot's rigid shapes, for any hand, no node can exist there at any j: the
// arm must leave the line (docs/PLANNER.md, "The arm-tube proof"). One inner
// layer per unit; no check, no random draw, so plans are unchanged.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::tube_proof_unit(PlanResult& result) noexcept {
  if (proof_k_ >= k_max_ - 1) {
    phase_ = Phase::BuildSet;
    return Status::Ok;
  }
  const int k = proof_k_++;
  const ArmBoxProof proof = prove_tube_layer(checker_.space().robot(), checker_.world().scene(),
                                             layers_[static_cast<std::size_t>(k)], req_.params.rho);
  if (!proof.proven) return Status::Ok;
  result.blocked_layer = k;
  result.blocked_contact = Contact{ContactKind::Scene, proof.shape, proof.obstacle};
  return Status::ArmTubeBlocked;
}

// FIND PATH 2a: S, N = n_per_dim * j hand configurations of SC^j, half collision-free
// with the arm at the start, half at the goal; at most T * N/2 tries per half.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::build_set_unit(PlanResult& result) noexcept {
  const PlannerParams& p = req_.params;
  DimensionReport& rep = result.per_dim[static_cast<std::size_t>(j_ - 1)];
  const int half = p.n_per_dim * j_ / 2;
  if (2 * half > kMaxHandSet) return Status::CapacityExhausted;
  if (set_found_ >= half || set_tries_ >= static_cast<std::int64_t>(p.max_trials) * half) {
    if (++set_side_ == 2) {
      rep.set_size = set_size_;
      layer_k_ = 0;
      layer_s_ = 0;
      layer_trial_ = -1;
      layer_nodes_ = 0;
      layer_failed_run_ = 0;
      // The first dimension also connects start and goal themselves: left to
      // the new nodes' choices alone, either could stay isolated.
      first_new_ = j_ == 1 ? 0 : map_.node_count();
      phase_ = Phase::Layers;
    }
    set_found_ = 0;
    set_tries_ = 0;
    return Status::Ok;
  }
  ++set_tries_;
  const DofVector& arm = layers_[static_cast<std::size_t>(set_side_ == 0 ? 0 : k_max_ - 1)];
  SetEntry e;
  draw_hand(j_, e.glove);
  DofVector x;
  compose(arm, e.glove, x);
  if (check(x, rep, -1, nullptr)) {
    e.hand_self = 1;
    set_[static_cast<std::size_t>(set_size_++)] = e;
    ++set_found_;
  }
  return Status::Ok;
}

// FIND PATH 2b: with the arm at θ_k, each hand of S; where it collides, a random
// hand of SC^j with an arm within ρ of θ_k, up to T trials. One check per unit.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::layer_unit(PlanResult& result) noexcept {
  const PlannerParams& p = req_.params;
  DimensionReport& rep = result.per_dim[static_cast<std::size_t>(j_ - 1)];
  if (layer_k_ >= k_max_) {
    connect_next_ = first_new_;
    phase_ = Phase::Connect;
    return Status::Ok;
  }
  auto next_sample = [&]() {
    layer_trial_ = -1;
    if (++layer_s_ < set_size_) return;
    ++layer_k_;
    layer_s_ = 0;
    layer_nodes_ = 0;
    layer_failed_run_ = 0;
  };
  if (set_size_ == 0) {
    layer_k_ = k_max_;
    return Status::Ok;
  }
  const DofVector& arm = layers_[static_cast<std::size_t>(layer_k_)];
  SetEntry& entry = set_[static_cast<std::size_t>(layer_s_)];
  DofVector x;
  Contact c;
  bool ok = false;
  if (layer_trial_ < 0) {
    compose(arm, entry.glove, x);
    ok = check(x, rep, entry.hand_self, &c);
    const RobotModel& robot = checker_.space().robot();
    if (!ok && c.kind == ContactKind::Self && robot.shapes[static_cast<std::size_t>(c.a)].hand &&
        robot.shapes[static_cast<std::size_t>(c.b)].hand) {
      entry.hand_self = 0;  // cache: this hand collides with itself whatever the arm does
    }
  } else {
    // A trial: ok resets the layer's run of failures, a failure extends it.
    DofVector arm_near;
    draw_arm_near(arm, p.rho, arm_near);
    PmdVector glove;
    draw_hand(j_, glove);
    compose(arm_near, glove, x);
    ok = check(x, rep, -1, &c);
    layer_failed_run_ = ok ? 0 : layer_failed_run_ + 1;
  }
  if (ok) {
    if (map_.add_node(x, layer_k_, j_) != Status::Ok) return Status::CapacityExhausted;
    ++layer_nodes_;
    ++rep.nodes_added;
    result.nodes_per_layer[static_cast<std::size_t>(layer_k_)] += 1;
    next_sample();
  } else if (++layer_trial_ >= p.max_trials || (budget_applies() && layer_failed_run_ >= p.layer_trial_budget)) {
    // T trials for this hand of S, or the layer's trial budget is spent: once
    // `layer_trial_budget` trials in a row have failed here (at j within
    // `layer_trial_budget_dims`), the layer's remaining hands of S get none
    // (docs/PLANNER.md; a budget of 0 = the paper's T each).
    next_sample();
  }
  return Status::Ok;
}

// FIND PATH 2c: each new node to its nearest (at most K) in layers k-1, k, k+1.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::connect_unit(PlanResult& result) noexcept {
  const PlannerParams& p = req_.params;
  DimensionReport& rep = result.per_dim[static_cast<std::size_t>(j_ - 1)];
  if (connect_next_ >= map_.node_count()) {
    rep.components = map_.component_count();
    rep.top_scene_pair = rejections_.most_frequent(ContactKind::Scene, &rep.top_scene_count);
    rep.top_self_pair = rejections_.most_frequent(ContactKind::Self, &rep.top_self_count);
    rejections_.clear();
    phase_ = Phase::Search;
    search_stage_ = SearchStage::Start;
    return Status::Ok;
  }
  const NodeId n = connect_next_++;
  LocalPlanner<CheckerValidity> local(CheckerValidity{&checker_}, p.edge_resolution);
  const std::int32_t layer = map_.layer(n);
  // At most K edges per node, split over the neighbouring layers so that every
  // layer links to the next one: K/2 - K/4 nearest in each of k-1 and k+1, the
  // rest in layer k (docs/PLANNER.md). Without the split, a layer whose nodes
  // are closer to each other than to the next layer can cut the roadmap.
  const int k_total = p.k_neighbors;
  const int k_side = (k_total + 2) / 3;
  const std::int32_t windows[3] = {layer - 1, layer + 1, layer};
  const int quota[3] = {k_side, k_side, k_total - 2 * k_side};
  NeighborList<static_cast<std::size_t>(kNearestCapacity)> near;
  for (int w = 0; w < 3; ++w) {
    if (quota[w] <= 0) continue;
    const LayerWindow<Map> window{&map_, windows[w], windows[w]};
    near.clear();
    const Status st = k_nearest(map_, map_.config(n), static_cast<std::size_t>(quota[w] + 1), near, window);
    if (st != Status::Ok) return st;
    int linked = 0;
    for (const Neighbor& nb : near) {
      if (nb.id == n || linked == quota[w]) continue;
      ++linked;
      if (map_.find_edge(n, nb.id) != kNoEdge) continue;
      EdgeState state = EdgeState::Unchecked;
      if (p.mode == EdgeMode::Paper) {
        // The straight-line local planner; both ends are nodes, known valid.
        if (!local.check_segment(map_.config(n), map_.config(nb.id), false)) continue;
        state = EdgeState::Valid;
      }
      const Status added = map_.connect(n, nb.id, state);
      if (added != Status::Ok) return added;
      ++rep.edges_added;
    }
  }
  return Status::Ok;
}

// FIND PATH 2d: search; on failure go on with j + 1 (one roadmap across all j).
// Lazy mode: A*, then the path's unchecked edges, coarse to fine over the
// whole path (path_sweep.hpp; or each edge in full from the start side, the
// order of GraphSearch::lazy_astar, with lazy_order = EdgeByEdge), paused and
// resumed when the step's allowance runs out; the blocked edge found is marked
// invalid and A* runs again.
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::search_unit(PlanResult& result, std::int64_t left) noexcept {
  const PlannerParams& p = req_.params;
  DimensionReport& rep = result.per_dim[static_cast<std::size_t>(j_ - 1)];
  switch (search_stage_) {
    case SearchStage::Start:
      if (!map_.same_component(start_node_, goal_node_)) return search_failed(result);
      rep.start_goal_connected = true;
      search_stage_ = SearchStage::AStar;
      return Status::Ok;
    case SearchStage::AStar: {
      const SearchResult sr = search_.astar(map_, start_node_, goal_node_, node_path_);
      if (sr.status != Status::Ok) return sr.status;
      if (!sr.found) return search_failed(result);
      if (p.mode != EdgeMode::Lazy) return search_found(result);
      search_edge_ = 1;
      edge_started_ = false;
      if (p.lazy_order == LazyOrder::CoarseToFine) {
        sweep_.set_validity(CheckerValidity{&checker_});
        sweep_.begin(map_, node_path_, [this](NodeId n) noexcept { return search_.edge_into(n); }, p.edge_resolution,
                     edge_levels_.data());
      }
      search_stage_ = SearchStage::Edges;
      return Status::Ok;
    }
    case SearchStage::Edges:
      if (p.lazy_order == LazyOrder::CoarseToFine) {
        const SegmentState st = sweep_.advance(map_, left);
        if (st == SegmentState::Pending) return Status::Ok;  // out of allowance: resume here
        if (st == SegmentState::Blocked) {
          search_stage_ = SearchStage::AStar;
          return Status::Ok;
        }
        return search_found(result);
      }
      for (; search_edge_ < node_path_.size(); ++search_edge_) {
        const EdgeId e = search_.edge_into(node_path_[search_edge_]);
        if (map_.edge_state(e) == EdgeState::Valid) continue;
        LocalPlanner<CheckerValidity> local(CheckerValidity{&checker_}, p.edge_resolution);
        if (!edge_started_) {
          // Both ends are nodes, known valid.
          local.begin_segment(edge_progress_, map_.config(node_path_[search_edge_ - 1]),
                              map_.config(node_path_[search_edge_]), false);
          edge_started_ = true;
        }
        const SegmentState st = local.advance_segment(edge_progress_, left);
        if (st == SegmentState::Pending) return Status::Ok;  // out of allowance: resume here
        edge_started_ = false;
        map_.set_edge_state(e, st == SegmentState::Free ? EdgeState::Valid : EdgeState::Invalid);
        if (st != SegmentState::Free) search_stage_ = SearchStage::AStar;
        return Status::Ok;
      }
      return search_found(result);
  }
  return Status::Ok;
}

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::search_found(PlanResult& result) noexcept {
  const Status st = waypoints_from_nodes(map_, node_path_, result.path);
  if (st != Status::Ok) return st;
  result.solved = true;
  result.dimension = j_;
  const PlannerParams& p = req_.params;
  smooth_local_ = LocalPlanner<CheckerValidity>(CheckerValidity{&checker_}, p.edge_resolution);
  ShortcutOptions options;
  options.max_attempts = p.smoothing && result.path.size() > 2 ? p.smoothing_attempts : 0;
  options.max_checks = smoothing_check_budget(checker_, p, &options.max_attempts);
  smoothing_.begin(result.path, smooth_local_, rng_, options);
  phase_ = Phase::Smooth;
  return Status::Ok;
}

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::search_failed(PlanResult& result) noexcept {
  const int last = req_.params.max_dimension > 0 && req_.params.max_dimension < checker_.space().hand_dims()
                       ? req_.params.max_dimension
                       : checker_.space().hand_dims();
  if (j_ >= last) {
    phase_ = Phase::Done;
    return Status::Ok;
  }
  ++j_;
  start_dimension(result);
  return Status::Ok;
}

// Shortcut smoothing of the found path (query.hpp's finish_path, resumable).
template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::smooth_unit(PlanResult& result, std::int64_t left) noexcept {
  if (smoothing_.advance(left) == Status::InProgress) return Status::Ok;
  result.smoothed = smoothing_.result().status == Status::Ok && smoothing_.result().shortcuts > 0;
  measure_path(checker_, result);
  phase_ = Phase::Done;
  return Status::Ok;
}

template <int MaxNodes, int MaxEdges>
Status PmdPlanner<MaxNodes, MaxEdges>::finish(PlanResult& result, Status st) noexcept {
  phase_ = Phase::Done;
  result.nodes = map_.node_count();
  result.edges = map_.edge_count();
  if (st == Status::Ok && result.solved) {
    result.status = Status::Ok;  // smoothed and measured by smooth_unit
  } else {
    result.solved = false;
    result.status = st == Status::Ok ? Status::NoPath : st;
  }
  result.collision_checks = checker_.checks();
  return result.status;
}

}  // namespace handplan
