// pmd-connect: a bidirectional RRT-Connect search (as rrt_connect.hpp) whose
// hand lives in the PMD subspace SC^j of HAND MOTION (hand_motion.hpp) and
// whose arm samples its whole normalized range: the paper's subspace without
// FIND PATH's arm tube. docs/PLANNER.md ("pmd-connect") has the decisions and
// their measurements.
//
// Samples. Stage j < H: the arm uniform in [0,1]^a, the hand s uniform in
// [0,1]^j mapped by HAND MOTION (s -> e -> glove), redrawn while its 13 DOF
// leave their ranges. Stage H: the arm as before, the hand uniform over the
// whole glove cube [0,1]^H, as the full-space RRT-Connect samples it (W^H does
// not cover the glove cube, so this and not SC^H makes the last stage
// probabilistically complete). Nodes are stored in planning coordinates (arm +
// H glove), so the straight lines, the checker and the smoothing are the other
// planners'. SC^j is a parallelotope through start and goal; a straight
// segment between two of its points stays in it, and SC^j ⊂ SC^(j+1), so the
// trees of one stage are trees of the next and every shortcut of a path found
// at stage j keeps its hand in SC^j.
//
// Raising j (`planner.connect_stall` = B): the trees' gap (how far a
// CONNECT ends short of its target, the smallest so far) is RRT-Connect's own
// measure of progress. An iteration in which an extension was trapped by a
// hand-caused collision (a shape moved by a hand DOF, a hand self-collision, a
// hand DOF out of range) is a stalled one unless the gap shrinks by
// kConnectGapShrink; an arm-caused collision (the arm's links and the palm,
// which only arm DOFs move) does not count, since the arm already samples its
// whole range and a larger hand subspace cannot help it. Stage j ends after
// B * j * L / rrt_step stalled iterations since the gap last shrank (L the
// straight start-goal distance: the query's length in extension steps).
// Trying the straight start -> goal segment first costs a few checks when
// it is blocked (bisection order) and is the whole plan when it is free.
//
// Incremental like FIND PATH: begin() checks the query, step(budget) works
// until about `budget` checks more are spent; one unit is a sample, one new
// configuration's check, a piece of a segment check (paused and resumed at the
// step's allowance; the first piece holds the new configuration when it goes
// in the segment's first batch, docs/PLANNER.md "Extensions"), one smoothing
// attempt's checks; a unit without a check counts as one. plan() = begin() +
// step(0). Limits as the full-space baselines (full_space.hpp): node limit,
// max_trials * node-limit iterations (NoPath), max_checks
// (BudgetExhausted), cancel (Cancelled); a found path is
// always smoothed and returned. Allocation-free and exception-free after
// construction; ~1.5 MB at the default capacity (kConnectNodes, about FIND
// PATH's roadmap): make it static or allocate it once.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/full_space.hpp"
#include "handplan/planner/hand_motion.hpp"
#include "handplan/planner/incremental_planner.hpp"
#include "handplan/planner/local_planner.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/tree_pair.hpp"
#include "handplan/planner/smoothing.hpp"

namespace handplan {

// Draws of s per hand sample before the last one is used as it is (the
// checker then rejects it as joint_range): SC^j leaves the hand's ranges for
// about 14-48% of s, so 64 draws all failing has probability below 1e-20.
inline constexpr int kConnectHandDraws = 64;

// What a trapped extension's failed check was caused by (docs/PLANNER.md):
// the new configuration's check, by the shape that hit; or its segment.
enum class FailureCause : std::uint8_t { Hand, Arm, Segment };
inline constexpr int kFailureCauses = 3;
// The trees' gap counts as shrunk when it falls below (1 - this) times its best.
inline constexpr double kConnectGapShrink = 0.05;

template <int MaxNodes = kConnectNodes>
class PmdConnectPlanner : public IncrementalPlanner<PmdConnectPlanner<MaxNodes>> {
  static_assert(MaxNodes >= 2, "two trees need room for their roots");

 public:
  static constexpr int kMaxNodes = MaxNodes;

  Status init(const RobotModel* robot, const Scene* scene) noexcept {
    phase_ = Phase::Idle;
    const Status st = checker_.init(robot, scene);
    if (st == Status::Ok) mark_hand_shapes();
    return st;
  }
  Status set_scene(const Scene* scene) noexcept { return checker_.set_scene(scene); }
  ConfigChecker& checker() noexcept { return checker_; }
  const HandMotion& hand_motion() const noexcept { return hand_motion_; }

  // Incremental as FIND PATH (incremental_planner.hpp; plan() is the whole
  // query at once).
  Status begin(const PlanRequest& request, PlanResult& result) noexcept;
  Status step(PlanResult& result, std::int64_t check_budget) noexcept;
  bool in_progress() const noexcept { return phase_ != Phase::Idle && phase_ != Phase::Done; }

  // The trees of the last query (tree 0 from the start, tree 1 from the goal):
  // node i's configuration, its parent's index in the same tree (-1: root)
  // and the stage j it was added at (0: a root).
  int tree_size(int tree) const noexcept { return trees_.size(tree); }
  const DofVector& tree_node(int tree, int i) const noexcept { return trees_.node(tree, i); }
  int tree_parent(int tree, int i) const noexcept { return trees_.parent(tree, i); }
  int tree_stage(int tree, int i) const noexcept { return stage_[slot(tree, i)]; }
  // Trapped extensions of stage j (1..H) by cause, over the last query.
  std::int64_t failures(int j, FailureCause cause) const noexcept {
    return failures_[static_cast<std::size_t>(j - 1)][static_cast<std::size_t>(cause)];
  }
  // Stage j's top: the last stage (H, or max_dimension when smaller).
  int top_stage() const noexcept { return top_; }
  // Stage j's iterations, and the most stalled iterations in a row it had
  // (stalled: see the top of this file) before its gap shrank or it ended.
  std::int64_t stage_iterations(int j) const noexcept { return stage_iterations_[static_cast<std::size_t>(j - 1)]; }
  std::int64_t longest_stall(int j) const noexcept { return longest_stall_[static_cast<std::size_t>(j - 1)]; }

 private:
  enum class Phase : std::uint8_t { Idle, Direct, Sample, Extend, Smooth, Done };
  enum class Outcome : std::uint8_t { Pending, Trapped, Advanced, Reached };
  using Local = LocalPlanner<CheckerValidity>;

  // One EXTEND in progress: tree `tree` from its node `from` toward `target`.
  struct Extension {
    int tree = 0;
    int from = 0;
    bool connecting = false;  // the CONNECT of the other tree (false: the EXTEND toward the sample)
    bool started = false;     // x is set and its segment begun
    bool reaches = false;
    bool lead_counted = false;  // x's verdict is in the report
    DofVector x;              // the new configuration
    SegmentProgress segment;  // from -> x, x first
    LeadCheck lead;           // x's verdict, from the segment's first batch
  };

  static constexpr std::size_t at(int i) noexcept { return static_cast<std::size_t>(i); }
  static constexpr std::size_t slot(int tree, int i) noexcept { return TreePair<MaxNodes>::slot(tree, i); }
  int node_count() const noexcept { return trees_.total(); }
  bool cancelled() const noexcept { return req_.cancel != nullptr && req_.cancel->load(std::memory_order_relaxed); }
  bool over_total_budget() const noexcept {
    return req_.params.max_checks > 0 && checker_.checks() >= req_.params.max_checks;
  }
  DimensionReport& report(PlanResult& result) noexcept { return result.per_dim[static_cast<std::size_t>(j_ - 1)]; }

  void mark_hand_shapes() noexcept;
  int nearest(int tree, const DofVector& q) const noexcept { return trees_.nearest(tree, q); }
  void sample(DofVector& x) noexcept;
  void begin_extension(int tree, int from, bool connecting) noexcept;
  Outcome extension_unit(PlanResult& result, std::int64_t left, Status* stop) noexcept;
  // x's verdict into the report; false when x is invalid (the extension is trapped).
  bool count_end(PlanResult& result, bool valid, Rejection why, const Contact& contact) noexcept;
  // x checked on its own, into the report; false when x is invalid.
  bool check_end(PlanResult& result) noexcept;
  void note_failure(FailureCause cause) noexcept;
  void end_iteration(PlanResult& result) noexcept;
  Status direct_unit(PlanResult& result, std::int64_t left) noexcept;
  Status sample_unit(PlanResult& result) noexcept;
  Status extend_unit(PlanResult& result, std::int64_t left) noexcept;
  Status found(PlanResult& result) noexcept;
  Status smooth_unit(PlanResult& result, std::int64_t left) noexcept;
  Status finish(PlanResult& result, Status st) noexcept;

  ConfigChecker checker_;
  HandMotion hand_motion_;
  Rng rng_;
  RejectionStats rejections_;
  std::array<bool, kMaxRobotShapes> hand_shape_{};  // moved by some hand DOF
  TreePair<MaxNodes> trees_;
  std::array<std::int8_t, MaxNodes> stage_{};
  std::array<std::array<std::int64_t, kFailureCauses>, kMaxPmdDims> failures_{};
  std::array<std::int64_t, kMaxPmdDims> longest_stall_{}, stage_iterations_{};
  double best_gap_ = 0.0;            // the closest a CONNECT has ended to its target
  std::int64_t stalled_ = 0;         // stalled iterations since best_gap_ last shrank
  bool hand_trapped_ = false;        // this iteration: an extension trapped by the hand
  double steps_ = 1.0;               // the query's length in extension steps, L / rrt_step

  // ---- the query in progress ----
  PlanRequest req_;
  Phase phase_ = Phase::Idle;
  int limit_ = 0;                    // node limit
  int j_ = 1;                        // current stage
  int top_ = 1;                      // last stage
  std::int64_t iteration_ = 0, max_iterations_ = 0;
  int a_ = 0;                        // the tree that extends toward the sample this iteration
  int new_a_ = -1;                   // its new node, the CONNECT's target
  std::array<int, 2> meet_{{-1, -1}};
  Extension ext_;
  DofVector x_start_, x_goal_, target_;
  SegmentProgress direct_;
  Local smooth_local_{CheckerValidity{nullptr}};
  ShortcutRun<static_cast<std::size_t>(kPathCapacity), CheckerValidity, EuclideanDistance> smoothing_;
};

// ---- implementation ---------------------------------------------------------------

template <int MaxNodes>
void PmdConnectPlanner<MaxNodes>::mark_hand_shapes() noexcept {
  const RobotModel& robot = checker_.space().robot();
  hand_shape_.fill(false);
  for (int s = 0; s < robot.shape_count; ++s) {
    bool moved_by_hand = false;
    for (int f = robot.shapes[at(s)].frame, guard = 0; f >= 0 && guard < kMaxFrames;
         f = robot.frames[at(f)].parent, ++guard) {
      moved_by_hand = moved_by_hand || robot.frames[at(f)].dof >= robot.arm_dofs;
    }
    hand_shape_[at(s)] = moved_by_hand;
  }
}

// The arm uniform in [0,1]^a; the hand from SC^j (j < top, or top < H) or the glove cube (j = H).
template <int MaxNodes>
void PmdConnectPlanner<MaxNodes>::sample(DofVector& x) noexcept {
  const PlanningSpace& space = checker_.space();
  const int a = space.arm_dims();
  const int h = space.hand_dims();
  x.resize(a + h);
  for (int i = 0; i < a; ++i) x[i] = rng_.uniform();
  const int j = j_;
  if (j >= h) {
    for (int i = 0; i < h; ++i) x[a + i] = rng_.uniform();
    return;
  }
  PmdVector s(j), e, glove;
  HandVector hand;
  for (int draw = 0; draw < kConnectHandDraws; ++draw) {
    for (int i = 0; i < j; ++i) s[i] = rng_.uniform();
    hand_motion_point(hand_motion_, j, s, e);
    hand_motion_glove_of(hand_motion_, e, glove);
    hand_from_glove(hand_motion_.frame, glove, hand);
    bool inside = true;
    for (int d = 0; d < kHandDofs; ++d) inside = inside && hand[d] >= 0.0 && hand[d] <= 1.0;
    if (inside) break;
  }
  x.segment(a, h) = glove;
}

template <int MaxNodes>
void PmdConnectPlanner<MaxNodes>::begin_extension(int tree, int from, bool connecting) noexcept {
  ext_.tree = tree;
  ext_.from = from;
  ext_.connecting = connecting;
  ext_.started = false;
  phase_ = Phase::Extend;
}

template <int MaxNodes>
bool PmdConnectPlanner<MaxNodes>::count_end(PlanResult& result, bool valid, Rejection why,
                                            const Contact& contact) noexcept {
  count_sample(valid, why, contact, report(result), rejections_);
  if (valid) return true;
  bool hand = why == Rejection::JointRange || why == Rejection::HandSelf;
  if (contact.a >= 0) hand = hand || hand_shape_[at(contact.a)];
  if (why == Rejection::ArmSelf && contact.b >= 0) hand = hand || hand_shape_[at(contact.b)];
  note_failure(hand ? FailureCause::Hand : FailureCause::Arm);
  return false;
}

template <int MaxNodes>
bool PmdConnectPlanner<MaxNodes>::check_end(PlanResult& result) noexcept {
  Rejection why = Rejection::None;
  Contact contact;
  const bool valid = checker_.valid(ext_.x, &why, &contact);
  return count_end(result, valid, why, contact);
}

template <int MaxNodes>
void PmdConnectPlanner<MaxNodes>::note_failure(FailureCause cause) noexcept {
  failures_[static_cast<std::size_t>(j_ - 1)][static_cast<std::size_t>(cause)] += 1;
  hand_trapped_ = hand_trapped_ || cause == FailureCause::Hand;
}

// The iteration's accounting, and the rule that raises j (the top of this file).
template <int MaxNodes>
void PmdConnectPlanner<MaxNodes>::end_iteration(PlanResult& result) noexcept {
  if (hand_trapped_) ++stalled_;
  hand_trapped_ = false;
  std::int64_t& longest = longest_stall_[static_cast<std::size_t>(j_ - 1)];
  longest = stalled_ > longest ? stalled_ : longest;
  const double budget = static_cast<double>(req_.params.connect_stall) * j_ * steps_;
  if (j_ >= top_ || static_cast<double>(stalled_) < budget) return;
  // The next, larger subspace; the trees carry over (SC^j ⊂ SC^(j+1)).
  DimensionReport& done = report(result);
  done.components = 2;
  summarize_rejections(rejections_, done);
  rejections_.clear();
  ++j_;
  stalled_ = 0;
  result.dims_tried = j_;
  report(result).j = j_;
}

// One unit of an EXTEND: the new configuration x's check, or a piece of the
// segment check from `from` to x; while few new configurations are rejected
// (lead_in_batch), x goes first in the segment's first batch instead
// (LeadCheck: x's verdict is the one of checking it alone). Pending while
// the segment is unfinished.
template <int MaxNodes>
typename PmdConnectPlanner<MaxNodes>::Outcome PmdConnectPlanner<MaxNodes>::extension_unit(
    PlanResult& result, std::int64_t left, Status* stop) noexcept {
  const int tree = ext_.tree;
  const DofVector& q_from = trees_.node(tree, ext_.from);
  const DofVector& target = ext_.connecting ? trees_.node(1 - tree, new_a_) : target_;
  Local local(CheckerValidity{&checker_, &ext_.lead}, req_.params.edge_resolution);
  if (!ext_.started) {
    const DofVector delta = target - q_from;
    const double d = delta.norm();
    if (d == 0.0) return Outcome::Reached;  // already there (ext_.from is the node)
    if (node_count() >= limit_) {
      *stop = node_limit_status(limit_, MaxNodes);
      return Outcome::Trapped;
    }
    const double step = req_.params.rrt_step;
    ext_.reaches = d <= step;
    // Reaching copies the target exactly, so meeting trees share the configuration bit for bit.
    ext_.x = ext_.reaches ? target : DofVector(q_from + (step / d) * delta);
    ext_.lead = LeadCheck{};
    ext_.started = true;
    ext_.lead_counted = !lead_in_batch(report(result));
    if (ext_.lead_counted) {  // x on its own first
      if (!check_end(result)) return Outcome::Trapped;
      local.begin_segment(ext_.segment, q_from, ext_.x, false);
      return Outcome::Pending;
    }
    ext_.lead.pending = true;
    local.begin_segment(ext_.segment, q_from, ext_.x, true);
  }
  const SegmentState st = local.advance_segment(ext_.segment, left);
  if (ext_.lead.decided && !ext_.lead_counted) {
    ext_.lead_counted = true;
    if (!count_end(result, ext_.lead.valid, ext_.lead.why, ext_.lead.contact)) return Outcome::Trapped;
  }
  if (st == SegmentState::Pending) return Outcome::Pending;
  if (st == SegmentState::Blocked) {
    // Blocked before any check (a segment too long to sample): x on its own.
    if (!ext_.lead_counted && !check_end(result)) return Outcome::Trapped;
    note_failure(FailureCause::Segment);
    return Outcome::Trapped;
  }
  const int i = trees_.add(tree, ext_.x, ext_.from);
  stage_[slot(tree, i)] = static_cast<std::int8_t>(j_);
  ext_.from = i;  // the node that ends there
  report(result).nodes_added += 1;
  report(result).edges_added += 1;
  return ext_.reaches ? Outcome::Reached : Outcome::Advanced;
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::begin(const PlanRequest& request, PlanResult& result) noexcept {
  result.reset();
  phase_ = Phase::Idle;
  req_ = request;
  const PlannerParams& p = req_.params;
  if (check_full_space_params(p, MaxNodes, checker_.space().robot()) != Status::Ok || !(p.rrt_step > 0.0) || !std::isfinite(p.rrt_step) ||
      p.connect_stall <= 0 || p.max_dimension < 0 || !(p.connect_shortcut_gain >= 0.0) ||
      !std::isfinite(p.connect_shortcut_gain)) {
    return result.status = Status::InvalidArgument;
  }
  limit_ = full_space_node_limit(p, MaxNodes);
  if (limit_ < 2) return result.status = Status::InvalidArgument;
  // The hand lives in the PMD subspaces: an arm-only robot has none.
  if (checker_.space().hand_dims() == 0) return result.status = Status::InvalidArgument;
  trees_.clear();
  for (auto& f : failures_) f.fill(0);
  longest_stall_.fill(0);
  stage_iterations_.fill(0);
  Status st = begin_full_space_run(checker_, rejections_, rng_, request, result, x_start_, x_goal_);
  if (st != Status::Ok) return result.status = st;
  st = prepare_query_hand_motion(checker_.space(), x_start_, x_goal_, p, hand_motion_, result);
  if (st != Status::Ok) return result.status = st;
  const int h = checker_.space().hand_dims();
  top_ = p.max_dimension > 0 && p.max_dimension < h ? p.max_dimension : h;
  j_ = 1;
  result.dims_tried = 1;
  result.per_dim[0].j = 1;
  trees_.reset(x_start_, x_goal_);
  stage_[slot(0, 0)] = 0;
  stage_[slot(1, 0)] = 0;
  iteration_ = 0;
  best_gap_ = (x_goal_ - x_start_).norm();
  steps_ = std::fmax(1.0, best_gap_ / p.rrt_step);
  stalled_ = 0;
  hand_trapped_ = false;
  max_iterations_ = static_cast<std::int64_t>(p.max_trials) * limit_;
  a_ = 0;
  meet_ = {-1, -1};
  // The straight segment first: start and goal are known valid.
  Local local(CheckerValidity{&checker_}, p.edge_resolution);
  local.begin_segment(direct_, x_start_, x_goal_, false);
  phase_ = Phase::Direct;
  return result.status = Status::InProgress;
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::step(PlanResult& result, std::int64_t check_budget) noexcept {
  if (phase_ == Phase::Idle || phase_ == Phase::Done) return result.status;
  std::int64_t spent = 0;
  while (phase_ != Phase::Done) {
    if (phase_ != Phase::Smooth && cancelled()) return finish(result, Status::Cancelled);
    if (phase_ != Phase::Smooth && over_total_budget()) return finish(result, Status::BudgetExhausted);
    if (check_budget > 0 && spent >= check_budget) return result.status = Status::InProgress;
    const std::int64_t left = check_budget > 0 ? check_budget - spent : 0;
    const std::int64_t checks_before = checker_.checks();
    Status st = Status::Ok;
    switch (phase_) {
      case Phase::Direct: st = direct_unit(result, left); break;
      case Phase::Sample: st = sample_unit(result); break;
      case Phase::Extend: st = extend_unit(result, left); break;
      case Phase::Smooth: st = smooth_unit(result, left); break;
      case Phase::Idle:
      case Phase::Done: break;
    }
    if (st != Status::Ok) return finish(result, st);
    const std::int64_t checks = checker_.checks() - checks_before;
    spent += checks > 0 ? checks : 1;
  }
  return finish(result, Status::Ok);
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::direct_unit(PlanResult& result, std::int64_t left) noexcept {
  Local local(CheckerValidity{&checker_}, req_.params.edge_resolution);
  const SegmentState st = local.advance_segment(direct_, left);
  if (st == SegmentState::Pending) return Status::Ok;
  if (st == SegmentState::Blocked) {
    phase_ = Phase::Sample;
    return Status::Ok;
  }
  // The straight motion is free: it lies in SC^1 (start and goal do).
  result.path.clear();
  result.path.push_back(x_start_);
  result.path.push_back(x_goal_);
  result.solved = true;
  result.dimension = 1;
  report(result).start_goal_connected = true;
  report(result).components = 1;
  return found(result);
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::sample_unit(PlanResult& /*result*/) noexcept {
  if (iteration_ >= max_iterations_) return Status::NoPath;
  ++iteration_;
  ++stage_iterations_[static_cast<std::size_t>(j_ - 1)];
  sample(target_);
  begin_extension(a_, nearest(a_, target_), false);
  return Status::Ok;
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::extend_unit(PlanResult& result, std::int64_t left) noexcept {
  Status stop = Status::Ok;
  const Outcome out = extension_unit(result, left, &stop);
  if (stop != Status::Ok) return stop;
  if (out == Outcome::Pending) return Status::Ok;
  if (!ext_.connecting) {
    if (out == Outcome::Trapped) {
      end_iteration(result);
      a_ = 1 - a_;
      phase_ = Phase::Sample;
      return Status::Ok;
    }
    // CONNECT: the other tree extends toward the new node until it gets there or is trapped.
    new_a_ = ext_.from;
    const int b = 1 - a_;
    begin_extension(b, nearest(b, trees_.node(a_, new_a_)), true);
    return Status::Ok;
  }
  if (out == Outcome::Advanced) {
    begin_extension(ext_.tree, ext_.from, true);
    return Status::Ok;
  }
  if (out == Outcome::Trapped) {
    const double gap = (trees_.node(ext_.tree, ext_.from) - trees_.node(a_, new_a_)).norm();
    if (gap < best_gap_ * (1.0 - kConnectGapShrink)) {
      best_gap_ = gap;
      stalled_ = 0;
      hand_trapped_ = false;
    }
    end_iteration(result);
    a_ = 1 - a_;
    phase_ = Phase::Sample;
    return Status::Ok;
  }
  // Reached: the trees meet.
  meet_[at(a_)] = new_a_;
  meet_[at(1 - a_)] = ext_.from;
  // start .. meet_[0] along tree 0, then tree 1 to the goal.
  if (!trees_.write_path(meet_[0], meet_[1], result.path)) return Status::CapacityExhausted;  // longer than kPathCapacity
  result.solved = true;
  result.dimension = j_;
  report(result).start_goal_connected = true;
  report(result).components = 1;
  return found(result);
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::found(PlanResult& result) noexcept {
  const PlannerParams& p = req_.params;
  // A CONNECT's nodes lie on one straight line: one segment, one stop when executed.
  merge_collinear_waypoints(result.path);
  smooth_local_ = Local(CheckerValidity{&checker_}, p.edge_resolution);
  ShortcutOptions options;
  options.max_attempts = p.smoothing && result.path.size() > 2 ? p.smoothing_attempts : 0;
  // Only shortcuts that save planner.connect_shortcut_gain of the length are
  // checked: the paths are nearly straight, smaller ones cost more checks than
  // they save (docs/PLANNER.md).
  options.min_improvement = p.connect_shortcut_gain * path_length(result.path);
  smoothing_.begin(result.path, smooth_local_, rng_, options);
  phase_ = Phase::Smooth;
  return Status::Ok;
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::smooth_unit(PlanResult& result, std::int64_t left) noexcept {
  if (smoothing_.advance(left) == Status::InProgress) return Status::Ok;
  result.smoothed = smoothing_.result().status == Status::Ok && smoothing_.result().shortcuts > 0;
  measure_path(checker_, result);
  phase_ = Phase::Done;
  return Status::Ok;
}

template <int MaxNodes>
Status PmdConnectPlanner<MaxNodes>::finish(PlanResult& result, Status st) noexcept {
  phase_ = Phase::Done;
  result.nodes = node_count();
  result.edges = node_count() - 2;  // one per non-root node
  DimensionReport& rep = report(result);
  if (rep.components == 0) rep.components = result.solved ? 1 : 2;
  summarize_rejections(rejections_, rep);
  if (st == Status::Ok && result.solved) {
    result.status = Status::Ok;
  } else {
    result.solved = false;
    result.status = st == Status::Ok ? Status::NoPath : st;
  }
  result.collision_checks = checker_.checks();
  return result.status;
}

// Instantiated once in the core library (planner/src/baselines.cpp).
extern template class PmdConnectPlanner<kConnectNodes>;

}  // namespace handplan
