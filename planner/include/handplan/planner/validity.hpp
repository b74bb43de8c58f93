// Validity functors: what the local planner, the lazy path sweep and the
// smoothing ask about configurations. A functor has
//   bool operator()(const DofVector& q)                      one configuration
// and may have
//   BatchVerdict batch(const DofVector* qs, int n)          several, in order
// which evaluates the configurations of an edge together (the batched
// checker's raked edges: ConfigChecker::valid_batch). check_batch() uses it
// when present and otherwise asks one configuration at a time up to the first
// invalid one.
#pragma once

#include <type_traits>
#include <utility>

#include "handplan/config/capacities.hpp"
#include "handplan/geometry/types.hpp"

namespace handplan {

// The first invalid configuration found (an index into the batch, -1: all
// valid) and how many were evaluated (each one counted as a check). With
// prefix_valid, every configuration before first_invalid is known valid (a
// one-at-a-time check); a batched check knows only that first_invalid is not.
struct BatchVerdict {
  int first_invalid = -1;
  int evaluated = 0;
  bool prefix_valid = true;
};

// How many configurations a caller hands the functor at once: a batch for a
// batched functor (a step's check allowance may then be overrun by less than
// one batch), one at a time otherwise.
template <class Validity>
inline constexpr int batch_lanes_of() noexcept;

template <class V, class = void>
struct has_batch : std::false_type {};
template <class V>
struct has_batch<V, std::void_t<decltype(std::declval<V&>().batch(std::declval<const DofVector*>(), 0))>>
    : std::true_type {};

template <class Validity>
inline constexpr int batch_lanes_of() noexcept {
  return has_batch<Validity>::value ? kBatchLanes : 1;
}

template <class Validity>
BatchVerdict check_batch(Validity& valid, const DofVector* qs, int n) noexcept {
  if constexpr (has_batch<Validity>::value) {
    return valid.batch(qs, n);
  } else {
    BatchVerdict v;
    for (int i = 0; i < n; ++i) {
      ++v.evaluated;
      if (!valid(qs[i])) {
        v.first_invalid = i;
        return v;
      }
    }
    return v;
  }
}

}  // namespace handplan
