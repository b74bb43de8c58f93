// What the two full-space baselines (PrmPlanner, RrtConnectPlanner) share:
// uniform samples of the whole joint-range box in planning coordinates, the
// counted validity check that records why a sample was rejected, the checks
// of their parameters, and how their run limits map onto statuses.
//
// The full space: every planning coordinate uniform in [0,1] — the arm joints
// over their ranges and each of the H glove coordinates over [0,1], which the
// glove -> 13 DOF map sends into the joint ranges (for a map that would leave
// them, the checker rejects the sample as JointRange). Not the PMD box W^H:
// the baselines know nothing of the principal motion directions.
//
// Limits (documented once for both):
//   node limit   params.max_nodes, or the compiled capacity when it is 0.
//                Reaching the compiled capacity without a path is
//                CapacityExhausted (the buffer is full: exit 3 in the CLI);
//                reaching a smaller run-time cap is NoPath (the planner ran to
//                the end it was given). A full edge buffer (PRM) or a path
//                longer than kPathCapacity is CapacityExhausted.
//   sample limit params.max_trials * node limit samples (PRM) or iterations
//                (RRT-Connect); then NoPath. It ends runs in which almost
//                nothing is free (fewer than 1 in T samples).
//   check budget params.max_checks > 0: BudgetExhausted once spent; it is
//                polled before every sample and every segment check (every
//                batch of them under the batched check), so a run overshoots it
//                by at most one segment's checks or one batch.
//   cancel       polled before every sample and every segment check.
#pragma once

#include <array>
#include <atomic>
#include <cmath>
#include <cstdint>

#include "handplan/config/status.hpp"
#include "handplan/planner/checked_ahead.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/query.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan {

// x uniform in [0,1]^dims, drawn coordinate by coordinate from rng.
inline void sample_full_space(Rng& rng, int dims, DofVector& x) noexcept {
  x.resize(dims);
  for (int i = 0; i < dims; ++i) x[i] = rng.uniform();
}

// One counted validity check; a rejection is counted in rep (by reason) and
// in stats (by colliding pair).
inline bool check_counted(ConfigChecker& checker, const DofVector& x, DimensionReport& rep,
                          RejectionStats& stats) noexcept {
  Rejection why = Rejection::None;
  Contact contact;
  const bool ok = checker.valid(x, &why, &contact);
  count_sample(ok, why, contact, rep, stats);
  return ok;
}

// Whether an extension's new configuration goes first in its segment's
// first batch (LeadCheck) rather than being checked on its own before the
// segment: while at most a third of the new configurations so far (`rep`'s
// samples) were rejected. The verdicts are the same either way; the cost is
// not: a new configuration that is valid costs one lane of a batch instead of
// a single check, a rejected one a batch's lanes up to its first contact, so
// where most are rejected (cluttered scenes) checking it alone is cheaper
// (docs/PLANNER.md, "Extensions").
inline bool lead_in_batch(const DimensionReport& rep) noexcept {
  std::int64_t rejected = 0;
  for (const std::int64_t r : rep.rejected) rejected += r;
  return 3 * rejected <= rep.samples;
}

// Full-space samples drawn a batch at a time and checked together
// (CheckedAhead), handed out one at a time in the order drawn: the samples,
// verdicts, reasons and contacts of drawing and checking them one at a time
// (check_counted). A batch's configurations all count as checks when it is
// drawn, so a check budget may be overrun by less than one batch. rewind()
// sets the generator back to just after the last sample handed out, so that
// what comes after the sampling (the smoothing) draws what it would have
// drawn without the batch's unused samples.
class SampleBatch {
 public:
  void reset() noexcept { lanes_.clear(); }
  // The next sample into x, true when it is valid; `lanes_wanted` (1 ..
  // kBatchLanes) is how many to draw when a new batch is needed.
  bool next(ConfigChecker& checker, Rng& rng, int dims, int lanes_wanted, DofVector& x, DimensionReport& rep,
            RejectionStats& stats) noexcept {
    if (lanes_.empty()) {
      const int n = lanes_wanted < 1 ? 1 : (lanes_wanted > kBatchLanes ? kBatchLanes : lanes_wanted);
      for (int l = 0; l < n; ++l) {
        sample_full_space(rng, dims, lanes_.lane(l));
        lanes_.drawn(l, rng);
      }
      lanes_.check(checker, n);
    }
    Rejection why = Rejection::None;
    Contact contact;
    const bool ok = lanes_.take(why, contact, &x);
    count_sample(ok, why, contact, rep, stats);
    return ok;
  }
  void rewind(Rng& rng) const noexcept { lanes_.rewind(rng); }

 private:
  CheckedAhead lanes_;
};

inline bool cancel_requested(const PlanRequest& request) noexcept {
  return request.cancel != nullptr && request.cancel->load(std::memory_order_relaxed);
}

inline bool budget_spent(const ConfigChecker& checker, const PlannerParams& params) noexcept {
  return params.max_checks > 0 && checker.checks() >= params.max_checks;
}

// Cancelled, BudgetExhausted, or Ok to go on.
inline Status poll_stop(const ConfigChecker& checker, const PlanRequest& request) noexcept {
  if (cancel_requested(request)) return Status::Cancelled;
  if (budget_spent(checker, request.params)) return Status::BudgetExhausted;
  return Status::Ok;
}

// The parameters both baselines use, against a node capacity and the robot;
// InvalidArgument or Ok.
inline Status check_full_space_params(const PlannerParams& p, int capacity, const RobotModel& robot) noexcept {
  const bool ok = p.max_nodes >= 0 && p.max_nodes <= capacity && p.max_trials > 0 && p.max_checks >= 0 &&
                  edge_resolution_allowed(p.edge_resolution, robot) && p.smoothing_attempts >= 0;
  return ok ? Status::Ok : Status::InvalidArgument;
}

// The node limit of a run (see the top of this file).
inline int full_space_node_limit(const PlannerParams& p, int capacity) noexcept {
  return p.max_nodes > 0 ? p.max_nodes : capacity;
}

// The status of a run that stopped at its node limit without a path.
inline Status node_limit_status(int limit, int capacity) noexcept {
  return limit >= capacity ? Status::CapacityExhausted : Status::NoPath;
}

// The start of a run: counters, rejection tally and rng reset, the query
// checked and mapped to planning coordinates (prepare_query's statuses), and
// the run's one report set up for the full space (j = 0). Ok or the status.
inline Status begin_full_space_run(ConfigChecker& checker, RejectionStats& rejections, Rng& rng,
                                   const PlanRequest& request, PlanResult& result, DofVector& x_start,
                                   DofVector& x_goal) noexcept {
  checker.use(request.params.checker);
  checker.reset_counters();
  rejections.clear();
  rng.reseed(request.params.seed);
  int bad_dof = -1;
  Contact contact;
  const Status st = prepare_query(checker, request, x_start, x_goal, &bad_dof, &contact);
  if (st != Status::Ok) return st;
  result.dims_tried = 1;
  result.per_dim[0].j = 0;  // the full space, not a PMD dimension
  return Status::Ok;
}

// The most frequent colliding pairs, into the run's report.
inline void summarize_rejections(const RejectionStats& stats, DimensionReport& rep) noexcept {
  rep.top_scene_pair = stats.most_frequent(ContactKind::Scene, &rep.top_scene_count);
  rep.top_self_pair = stats.most_frequent(ContactKind::Self, &rep.top_self_count);
}

}  // namespace handplan
