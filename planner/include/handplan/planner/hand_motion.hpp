// The paper's algorithm HAND MOTION (Section III-B): hand postures sampled in
// the subspace SC^j of the PMD box W^H, j = 1 .. H, through the start and goal
// postures. Steps 1-3 run once per query (prepare_hand_motion); steps 4-7 are
// a cheap affine map per sample, for any j:
//     s in [0,1]^j  ->  e = SC^j (2s - 1) + e_mid^j  ->  glove = b + E Λ e  ->  13 hand DOF.
// Coordinates e are λ-scaled and reordered PMD coordinates: e_i = ê_i·(θ - b) / λ_i
// over the reordered axes, so W^H is the cube [-1, 1]^H and every sample lies in it.
// Decisions (box growth, start == goal, vanishing p^j, joint ranges): docs/HAND_MOTION.md.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/pmd_model.hpp"
#include "handplan/geometry/types.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan {

// Two keys of the ordering closer than this count as equal (docs/HAND_MOTION.md: 1e-9).
inline constexpr double kPmdOrderTieTolerance = 1e-9;
// Start and goal closer than this (max abs glove coordinate) are one posture.
inline constexpr double kHandMotionSamePosture = 1e-12;
// A component of p (λ-scaled) at most this large counts as zero (p^j vanishing).
inline constexpr double kHandMotionVanishing = 1e-12;
// Slack on the hand joint ranges [0, 1] (normalized); the same as PlanningSpace::to_joints.
inline constexpr double kHandRangeTolerance = 1e-12;

struct HandMotionOptions {
  PmdOrdering ordering = PmdOrdering::ByProjection;
};

// One query's prepared subspace data (steps 1-3). Axis i below is the i-th
// reordered direction, model column order[i]; all vectors are over these axes.
struct HandMotion {
  int dims = 0;                             // H
  PmdOrdering ordering = PmdOrdering::ByProjection;
  std::array<int, kMaxPmdDims> order{};     // reordered axis -> model column
  // The model in the query's order: basis columns and half-sides permuted (and
  // grown, see below), mean and hand map unchanged. hand_from_glove works on it.
  PmdModel frame;
  PmdMatrix scaled_axes;                    // H x H, column i = λ_i ê_i: glove = b + scaled_axes e
  // Steps 1-2, λ-scaled reordered coordinates.
  PmdVector e_ini, e_goal;
  PmdVector e_min, e_max, e_mid, p;         // the chord P of the line through W^H, p = (e_max - e_min) / 2
  double alpha_min = 0.0, alpha_max = 0.0;  // e = e_ini + α (e_goal - e_ini): the chord's ends
  double s_ini = 0.0, s_goal = 0.0;         // where start and goal lie along p, in [0, 1]
  // p_i vanishes for every axis i >= p_tail, so p^j = 0 for j > p_tail: then SC^j's
  // last column is the unit axis j-1 instead (docs/HAND_MOTION.md). p_tail = 0: start == goal.
  int p_tail = 0;
  bool same_posture = false;                // start == goal (within kHandMotionSamePosture)
  // Start or goal outside W^H: the affected λ were grown to hold both (exactly, on a face).
  bool box_grown = false;
  std::uint32_t grown_columns = 0;          // bit c: model column c's λ was grown
  double max_growth = 1.0;                  // largest λ_new / λ_model
};

// Steps 1-3 for glove postures glove_ini, glove_goal (H each, normalized, e.g.
// from glove_from_hand). InvalidArgument for a model without dims, sizes that do
// not match, non-finite values or non-positive λ. Allocation-free.
Status prepare_hand_motion(const PmdModel& model, const PmdVector& glove_ini, const PmdVector& glove_goal,
                           const HandMotionOptions& options, HandMotion& out) noexcept;

// Steps 5b-6: the point e (H, λ-scaled reordered) of s (j entries, each in [0, 1]).
// s[0 .. j-2] move along axes 0 .. j-2 (E^j); s[j-1] moves along p^j.
// InvalidArgument for j outside 1..H, a size mismatch or s outside [0, 1].
Status hand_motion_point(const HandMotion& hm, int j, const PmdVector& s, PmdVector& e) noexcept;

// Step 7: glove coordinates of a point e: b + E Λ e (e need not be in W^H).
void hand_motion_glove_of(const HandMotion& hm, const PmdVector& e, PmdVector& glove) noexcept;
// The inverse: λ-scaled reordered coordinates of glove coordinates.
void hand_motion_point_of(const HandMotion& hm, const PmdVector& glove, PmdVector& e) noexcept;

// Steps 5b-7 with the joint-range check: s -> glove -> 13 normalized hand DOF.
// OutOfRange when a hand DOF leaves [0, 1] by more than kHandRangeTolerance
// (the sample is rejected, not clamped; *bad_dof names the first such DOF, else -1);
// glove and hand are filled either way. InvalidArgument as hand_motion_point.
Status hand_motion_sample(const HandMotion& hm, int j, const PmdVector& s, PmdVector& glove, HandVector& hand,
                          int* bad_dof = nullptr) noexcept;

// Step 5a + the above: draws s uniformly from [0, 1)^j (s[0] first) and maps it.
Status hand_motion_draw(const HandMotion& hm, int j, Rng& rng, PmdVector& s, PmdVector& glove, HandVector& hand,
                        int* bad_dof = nullptr) noexcept;

// The s (j entries) whose sample is the glove posture, when that posture lies in
// SC^j (start and goal always do, for every j): exact then, otherwise a least-
// squares fit in λ-scaled coordinates. s is not clamped: inside SC^j's box iff
// every entry is in [0, 1]. *residual (if given): max abs glove difference
// between the posture and the sample of s. InvalidArgument for a bad j or size.
Status hand_motion_locate(const HandMotion& hm, int j, const PmdVector& glove, PmdVector& s,
                          double* residual = nullptr) noexcept;

}  // namespace handplan
