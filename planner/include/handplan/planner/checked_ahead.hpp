// Configurations drawn ahead of their turn, checked together
// (ConfigChecker::valid_lanes, every lane decided) and taken one at a time in
// the order drawn, each with the verdict, reason and first contact of
// checking it alone. A sampler that draws them from a generator saves it
// after each lane (drawn()), so that rewind() can set it back to just after
// the last lane taken: what follows then draws what it would have drawn
// without the lanes never taken. The PRM's samples (SampleBatch) and FIND
// PATH's (the set S, the layers' hands of S, a hand's trials) use it.
#pragma once

#include <array>
#include <cstddef>

#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan {

class CheckedAhead {
 public:
  void clear() noexcept { count_ = next_ = 0; }
  bool empty() const noexcept { return next_ == count_; }

  // Lane l's configuration, filled before check().
  DofVector& lane(int l) noexcept { return xs_[static_cast<std::size_t>(l)]; }
  // The generator just after lane l's draws.
  void drawn(int l, const Rng& rng) noexcept { after_[static_cast<std::size_t>(l)] = rng; }
  // Checks lanes 0 .. n-1 (1 .. kBatchLanes; hand_self: valid_lanes'), to be taken from lane 0.
  void check(ConfigChecker& checker, int n, const HandSelfVerdict* hand_self = nullptr) noexcept {
    checker.valid_lanes(xs_.data(), n, verdicts_, hand_self);
    count_ = n;
    next_ = 0;
  }
  // The next lane (not empty()): true when valid, else its reason and first
  // contact; its configuration into x when x is not null.
  bool take(Rejection& why, Contact& contact, DofVector* x = nullptr) noexcept {
    const auto i = static_cast<std::size_t>(next_++);
    if (x != nullptr) *x = xs_[i];
    why = verdicts_.why[i];
    contact = verdicts_.contact[i];
    return ((verdicts_.valid >> i) & 1u) != 0u;
  }
  // The generator back to just after the last lane taken (as drawn() saved it).
  void rewind(Rng& rng) const noexcept {
    if (next_ > 0) rng = after_[static_cast<std::size_t>(next_ - 1)];
  }

 private:
  std::array<DofVector, kBatchLanes> xs_;
  std::array<Rng, kBatchLanes> after_;
  ConfigChecker::LaneVerdicts verdicts_;
  int count_ = 0, next_ = 0;
};

}  // namespace handplan
