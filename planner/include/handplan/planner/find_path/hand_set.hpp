// FIND PATH step 2a: the set S of N = n_per_dim * j hand configurations of
// SC^j (HAND MOTION), half collision-free with the arm at the start θ_0, half
// with the arm at the goal θ_{k_max-1}; at most T * N/2 tries per half. One
// try (one check) per unit.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "handplan/planner/find_path/context.hpp"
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
    ++tries_;
    const DofVector& arm = ctx.theta[static_cast<std::size_t>(side_ == 0 ? 0 : ctx.k_max - 1)];
    HandSample h;
    ctx.draw_hand(h.glove);
    DofVector x;
    ctx.compose(arm, h.glove, x);
    if (ctx.check(x, HandSelfVerdict::Unknown, nullptr)) {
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
};

}  // namespace handplan::find_path
