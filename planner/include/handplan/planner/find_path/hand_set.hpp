// FIND PATH step 2a: the set S of N = n_per_dim * j hand configurations of
// SC^j (HAND MOTION), half collision-free with the arm at the start θ_0, half
// with the arm at the goal θ_{k_max-1}; at most T * N/2 tries per half. One
// try (one check) per unit.
//
// Under the batched check the tries are drawn and checked a batch at a time:
// as many as the half still needs free hands (at most kBatchLanes, never past
// its tries), each of which would be tried one at a time too, since a try
// finds at most one. The checks draw nothing from the generator, so the
// draws, S and the reports are those of one try at a time, with no try
// more; a batch of one is checked alone.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/planner/find_path/context.hpp"
#include "handplan/planner/checked_ahead.hpp"
#include "handplan/planner/find_path/cursor.hpp"
#include "handplan/planner/plan_result.hpp"

namespace handplan::find_path {

// A hand configuration of S and its self-collision verdict, cached across
// the layers: whether the hand collides with itself does not depend on the arm.
struct HandSample {
  PmdVector glove;
  HandSelfVerdict hand_self = HandSelfVerdict::Unknown;
};

class HandSet : public UnitCursor<HandSet> {
 public:
  // An empty S for dimension j; nothing is drawn yet.
  void begin() noexcept {
    size_ = 0;
    side_ = 0;
    found_ = 0;
    tries_ = 0;
    tries_ahead_.clear();
  }

  int size() const noexcept { return size_; }
  HandSample& operator[](int s) noexcept { return set_[static_cast<std::size_t>(s)]; }

 private:
  friend UnitCursor<HandSet>;

  // One try. InProgress: more tries to make; Ok: S is complete (both
  // halves); CapacityExhausted: N exceeds kMaxHandSet.
  template <class Map>
  Status unit(Context<Map>& ctx) noexcept {
    const int half = ctx.params.n_per_dim * ctx.j / 2;
    if (2 * half > kMaxHandSet) return Status::CapacityExhausted;
    if (found_ >= half || tries_ >= static_cast<std::int64_t>(ctx.params.max_trials) * half) {
      found_ = 0;
      tries_ = 0;
      return ++side_ == 2 ? Status::Ok : Status::InProgress;  // 2a-i done: 2a-ii; 2a-ii done: S
    }
    const DofVector& arm = ctx.theta[static_cast<std::size_t>(side_ == 0 ? 0 : ctx.k_max - 1)];
    HandSample h;
    bool free = false;
    if (tries_ahead_.empty()) {
      const std::int64_t tries_left = static_cast<std::int64_t>(ctx.params.max_trials) * half - tries_;
      int lanes = half - found_ < kBatchLanes ? half - found_ : kBatchLanes;
      if (tries_left < lanes) lanes = static_cast<int>(tries_left);
      if (ctx.checker.kind() != CheckerKind::Batched || lanes < 2) {
        ctx.draw_hand(h.glove);
        DofVector x;
        ctx.compose(arm, h.glove, x);
        free = ctx.check(x, HandSelfVerdict::Unknown, nullptr);
      } else {
        for (int l = 0; l < lanes; ++l) {
          PmdVector glove;
          ctx.draw_hand(glove);
          ctx.compose(arm, glove, tries_ahead_.lane(l));
        }
        tries_ahead_.check(ctx.checker, lanes);
      }
    }
    if (!tries_ahead_.empty()) {
      // The next try of the batch drawn ahead; its hand is x past the arm.
      DofVector x;
      Rejection why = Rejection::None;
      Contact contact;
      free = tries_ahead_.take(why, contact, &x);
      ctx.count(free, why, contact);
      const int a = ctx.checker.space().arm_dims();
      h.glove = x.segment(a, x.size() - a);
    }
    ++tries_;
    if (free) {
      h.hand_self = HandSelfVerdict::Free;
      set_[static_cast<std::size_t>(size_++)] = h;
      ++found_;
    }
    return Status::InProgress;
  }

  std::array<HandSample, kMaxHandSet> set_{};
  int size_ = 0;
  int side_ = 0;              // 0: 2a-i (the arm at the start), 1: 2a-ii (at the goal)
  int found_ = 0;             // of this half
  std::int64_t tries_ = 0;    // of this half, up to T * N/2: beyond an int
  CheckedAhead tries_ahead_;  // the tries drawn ahead, all of which the half makes
};

}  // namespace handplan::find_path
