// FIND PATH step 2b: for k = 0 .. k_max-1, with the arm at θ_k, each hand of
// S (2b, checked; 2b-i: a node if free); where it collides, trials of a
// random hand of SC^j with an arm within ρ of θ_k (2b-ii), up to T per hand
// of S, the first free one a node. One check per unit.
//
// Not the paper's: the layer's trial budget (docs/PLANNER.md). Once
// `layer_trial_budget` trials in a row have failed at a layer (at j within
// `layer_trial_budget_dims`), the layer's remaining hands of S get no
// trials; a budget of 0 gives the paper's T each.
//
// Under the batched check the hands of S at θ_k are checked kBatchLanes at a
// time, ahead of their turn (their checks draw nothing from the generator,
// and nothing between two of them changes what they check: a hand's cached
// self verdict changes only at its own check). Their verdicts are then taken
// in the paper's order, so the nodes, trials and reports are those of one
// check at a time; the checks counted grow by the lanes checked ahead when
// a query stops in the middle of a batch.
//
// A hand of S's trials are drawn and checked a batch at a time too, once it
// has made two: as many lanes as it has made trials (at most kBatchLanes, and
// never past T or the layer's trial budget), so a batch overruns the first
// free trial by fewer checks than came before it. The generator is saved
// after each lane's draws and set back to just after the free trial, so what
// follows draws what it would have drawn one trial at a time.
#pragma once

#include <array>
#include <cstddef>

#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/cursor.hpp"
#include "handplan/planner/find_path/hand_set.hpp"
#include "handplan/planner/checked_ahead.hpp"

namespace handplan::find_path {

class LayerSampling : public UnitCursor<LayerSampling> {
 public:
  void begin() noexcept {
    k_ = 0;
    s_ = 0;
    trial_ = kHandOfS;
    failed_run_ = 0;
    hands_.clear();
    trials_.clear();
  }

 private:
  friend UnitCursor<LayerSampling>;
  static constexpr int kHandOfS = -1;  // trial_: the hand of S itself, not yet a trial

  // Does the trial budget stop trials at this j?
  template <class Map>
  static bool trial_budget_applies(const Context<Map>& ctx) noexcept {
    const PlannerParams& p = ctx.params;
    return p.layer_trial_budget > 0 && (p.layer_trial_budget_dims == 0 || ctx.j <= p.layer_trial_budget_dims);
  }

  void next_hand_of_s(int set_size) noexcept {
    trial_ = kHandOfS;
    if (++s_ < set_size) return;
    ++k_;
    s_ = 0;
    failed_run_ = 0;
  }

  // One check with the hand set `set`. InProgress: more to sample; Ok: every
  // layer is sampled; CapacityExhausted: the roadmap is full.
  template <class Map>
  Status unit(Context<Map>& ctx, HandSet& set) noexcept {
    if (k_ >= ctx.k_max) return Status::Ok;
    if (set.size() == 0) {
      k_ = ctx.k_max;
      return Status::InProgress;
    }
    const PlannerParams& p = ctx.params;
    const DofVector& theta_k = ctx.theta[static_cast<std::size_t>(k_)];
    HandSample& hand = set[s_];
    DofVector x;
    Contact c;
    bool ok = false;
    if (trial_ == kHandOfS) {
      ctx.compose(theta_k, hand.glove, x);
      if (ctx.checker.kind() == CheckerKind::Batched) {
        ok = checked_ahead(ctx, set, c);
      } else {
        ok = ctx.check(x, hand.hand_self, &c);
      }
      const RobotModel& robot = ctx.checker.space().robot();
      if (!ok && c.kind == ContactKind::Self && robot.shapes[static_cast<std::size_t>(c.a)].hand &&
          robot.shapes[static_cast<std::size_t>(c.b)].hand) {
        hand.hand_self = HandSelfVerdict::Colliding;  // this hand collides with itself whatever the arm does
      }
    } else {
      // 2b-ii: a free trial ends the layer's run of failures, a failed one extends it.
      ok = trial(ctx, theta_k, x, c);
      failed_run_ = ok ? 0 : failed_run_ + 1;
    }
    if (ok) {
      if (ctx.map.add_node(x, k_, ctx.j) != Status::Ok) return Status::CapacityExhausted;
      ++ctx.report().nodes_added;
      ctx.result.nodes_per_layer[static_cast<std::size_t>(k_)] += 1;
      next_hand_of_s(set.size());
    } else if (++trial_ >= p.max_trials || (trial_budget_applies(ctx) && failed_run_ >= p.layer_trial_budget)) {
      next_hand_of_s(set.size());  // T trials for this hand of S, or the layer's trial budget is spent
    }
    return Status::InProgress;
  }

  // Hand s_'s verdict at θ_k, from the batch checked ahead: the hands s_ ..
  // s_ + kBatchLanes - 1 of S, checked when s_ is the first of them. Every
  // lane is taken before the layer ends (a batch stops at S's end).
  template <class Map>
  bool checked_ahead(Context<Map>& ctx, HandSet& set, Contact& c) noexcept {
    if (hands_.empty()) {
      const DofVector& theta_k = ctx.theta[static_cast<std::size_t>(k_)];
      const int left = set.size() - s_;
      const int lanes = left < kBatchLanes ? left : kBatchLanes;
      std::array<HandSelfVerdict, kBatchLanes> known{};
      for (int l = 0; l < lanes; ++l) {
        ctx.compose(theta_k, set[s_ + l].glove, hands_.lane(l));
        known[static_cast<std::size_t>(l)] = set[s_ + l].hand_self;
      }
      hands_.check(ctx.checker, lanes, known.data());
    }
    Rejection why = Rejection::None;
    const bool ok = hands_.take(why, c);
    ctx.count(ok, why, c);
    return ok;
  }

  // One trial of 2b-ii into x: drawn and checked now, or taken from the
  // batch of trials drawn ahead (see the top of this file). Every lane is
  // taken but those after a free one (a batch stops at T and at the budget).
  template <class Map>
  bool trial(Context<Map>& ctx, const DofVector& theta_k, DofVector& x, Contact& c) noexcept {
    if (trials_.empty()) {
      int lanes = trial_ < kBatchLanes ? trial_ : kBatchLanes;
      const PlannerParams& p = ctx.params;
      if (p.max_trials - trial_ < lanes) lanes = p.max_trials - trial_;
      if (trial_budget_applies(ctx) && p.layer_trial_budget - failed_run_ < lanes) {
        lanes = p.layer_trial_budget - failed_run_;
      }
      if (ctx.checker.kind() != CheckerKind::Batched || lanes < 2) {
        draw_trial(ctx, theta_k, x);
        return ctx.check(x, HandSelfVerdict::Unknown, &c);
      }
      for (int l = 0; l < lanes; ++l) {
        draw_trial(ctx, theta_k, trials_.lane(l));
        trials_.drawn(l, ctx.rng);
      }
      trials_.check(ctx.checker, lanes);
    }
    Rejection why = Rejection::None;
    const bool ok = trials_.take(why, c, &x);
    ctx.count(ok, why, c);
    if (ok) {
      trials_.rewind(ctx.rng);  // the trials after the free one were never drawn
      trials_.clear();
    }
    return ok;
  }

  // A trial's draws: an arm within ρ of θ_k, then a hand of SC^j.
  template <class Map>
  static void draw_trial(Context<Map>& ctx, const DofVector& theta_k, DofVector& x) noexcept {
    DofVector arm;
    ctx.draw_arm_near(theta_k, arm);
    PmdVector glove;
    ctx.draw_hand(glove);
    ctx.compose(arm, glove, x);
  }

  int k_ = 0;                 // the layer: the arm at θ_k
  int s_ = 0;                 // the hand of S
  int trial_ = kHandOfS;      // 2b-ii trials made for it
  int failed_run_ = 0;        // trials failed in a row at this layer
  CheckedAhead hands_;        // the hands of S at θ_k checked ahead
  CheckedAhead trials_;       // a hand's trials drawn ahead
};

}  // namespace handplan::find_path
