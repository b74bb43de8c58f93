// What the steps of FIND PATH share during one query: the roadmap, the
// checker, the random stream, HAND MOTION's subspaces, the arm layers θ_k of
// step 1, the dimension j and the result being filled; and the draws and the
// counted check the hand set (2a) and the layers (2b) both use. PmdPlanner
// owns all of it and hands each step a Context of references.
#pragma once

#include <array>
#include <cmath>
#include <cstddef>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/hand_motion.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/plan_result.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan::find_path {

// The arm configurations θ_0 .. θ_{k_max-1} of FIND PATH step 1.
using ArmLayers = std::array<DofVector, kMaxLayers>;

template <class Map>
struct Context {
  ConfigChecker& checker;
  Map& map;
  Rng& rng;
  const HandMotion& hand_motion;
  RejectionStats& rejections;
  const PlannerParams& params;
  const ArmLayers& theta;  // θ_k
  int k_max;
  int j;                   // the dimension of SC^j being tried
  PlanResult& result;

  DimensionReport& report() noexcept { return result.per_dim[static_cast<std::size_t>(j - 1)]; }

  // HAND MOTION steps 5-7: s uniform in [0,1)^j -> e = SC^j (2s - 1) + e_mid^j -> glove.
  // A hand outside its joint ranges is left to the checker (counted as joint_range).
  void draw_hand(PmdVector& glove) noexcept {
    PmdVector s(j), e;
    for (int i = 0; i < j; ++i) s[i] = rng.uniform();
    hand_motion_point(hand_motion, j, s, e);
    hand_motion_glove_of(hand_motion, e, glove);
  }

  // FIND PATH 2b-ii's arm: uniform in the ball of radius ρ around `centre`
  // (normalized), redrawn while outside [0,1]^n; the centre after 16 draws.
  void draw_arm_near(const DofVector& centre, DofVector& arm) noexcept {
    const double rho = params.rho;
    const int n = checker.space().arm_dims();
    arm = centre;
    if (rho <= 0.0 || n == 0) return;
    for (int attempt = 0; attempt < 16; ++attempt) {
      // A direction by rejection from the cube, radius rho * u^(1/n).
      DofVector dir(n);
      double norm_sq = 0.0;
      do {
        for (int i = 0; i < n; ++i) dir[i] = rng.uniform(-1.0, 1.0);
        norm_sq = dir.squaredNorm();
      } while (norm_sq > 1.0 || norm_sq < 1e-12);
      const double radius = rho * std::pow(rng.uniform(), 1.0 / n);
      bool inside = true;
      for (int i = 0; i < n; ++i) {
        arm[i] = centre[i] + radius * dir[i] / std::sqrt(norm_sq);
        inside = inside && arm[i] >= 0.0 && arm[i] <= 1.0;
      }
      if (inside) return;
    }
    arm = centre;  // the centre is on the line, inside the box
  }

  // The hand-arm configuration (arm, glove).
  void compose(const DofVector& arm, const PmdVector& glove, DofVector& x) const noexcept {
    const int a = checker.space().arm_dims();
    x.resize(a + glove.size());
    x.head(a) = arm.head(a);
    x.segment(a, glove.size()) = glove;
  }

  // One counted check: a rejection goes to this dimension's report (by
  // reason) and to the tally of colliding pairs. hand_self: the hand's cached
  // self-collision verdict.
  bool check(const DofVector& x, HandSelfVerdict hand_self, Contact* contact_out) noexcept {
    Rejection why = Rejection::None;
    Contact contact;
    const bool ok = checker.valid(x, &why, &contact, hand_self);
    count(ok, why, contact);
    if (contact_out != nullptr) *contact_out = contact;
    return ok;
  }

  // The bookkeeping of check() for a verdict found ahead (a batch's lane).
  void count(bool ok, Rejection why, const Contact& contact) noexcept { count_sample(ok, why, contact, report(), rejections); }
};

}  // namespace handplan::find_path
