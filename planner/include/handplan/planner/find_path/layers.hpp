// FIND PATH step 2b: for k = 0 .. k_max-1, with the arm at θ_k, each hand of
// S (2b, checked; 2b-i: a node if free); where it collides, trials of a
// random hand of SC^j with an arm within ρ of θ_k (2b-ii), up to T per hand
// of S, the first free one a node. One check per unit.
//
// Not the paper's: the layer's trial budget (docs/PLANNER.md). Once
// `layer_trial_budget` trials in a row have failed at a layer (at j within
// `layer_trial_budget_dims`), the layer's remaining hands of S get no
// trials; a budget of 0 gives the paper's T each.
#pragma once

#include <cstddef>

#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/find_path/cursor.hpp"
#include "handplan/planner/find_path/hand_set.hpp"

namespace handplan::find_path {

class LayerSampling : public UnitCursor<LayerSampling> {
 public:
  void begin() noexcept {
    k_ = 0;
    s_ = 0;
    trial_ = kHandOfS;
    failed_run_ = 0;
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
      ok = ctx.check(x, hand.hand_self, &c);
      const RobotModel& robot = ctx.checker.space().robot();
      if (!ok && c.kind == ContactKind::Self && robot.shapes[static_cast<std::size_t>(c.a)].hand &&
          robot.shapes[static_cast<std::size_t>(c.b)].hand) {
        hand.hand_self = HandSelfVerdict::Colliding;  // this hand collides with itself whatever the arm does
      }
    } else {
      // 2b-ii: a free trial ends the layer's run of failures, a failed one extends it.
      DofVector arm;
      ctx.draw_arm_near(theta_k, arm);
      PmdVector glove;
      ctx.draw_hand(glove);
      ctx.compose(arm, glove, x);
      ok = ctx.check(x, HandSelfVerdict::Unknown, &c);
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

  int k_ = 0;                 // the layer: the arm at θ_k
  int s_ = 0;                 // the hand of S
  int trial_ = kHandOfS;      // 2b-ii trials made for it
  int failed_run_ = 0;        // trials failed in a row at this layer
};

}  // namespace handplan::find_path
