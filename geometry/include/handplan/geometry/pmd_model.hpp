// The hand's principal-motion-direction model, in handplan's sign convention:
// H planning ("glove") coordinates g in normalized units, mapped onto the 13
// hand DOF by   hand_norm[d] = offset[d] + gain[d] * g[coordinate[d]]
// (coordinate[d] = -1: the DOF is held at offset[d]). The PCA frame: mean b,
// orthonormal columns E = (ê_1 .. ê_H), half-sides λ of the box W^H.
// See docs/PMD_MODEL.md for how the 11-D glove model is completed.
#pragma once

#include <array>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/types.hpp"

namespace handplan {

struct PmdModel {
  int dims = 0;            // H
  int published = 0;       // leading columns that are published data; the rest complete the basis
  PmdMatrix basis;         // H x H, columns ê_i
  PmdVector mean;          // b (H)
  PmdVector half_side;     // λ_i (H), half the box side along ê_i
  std::array<int, kHandDofs> coordinate{};
  std::array<double, kHandDofs> gain{};
  std::array<double, kHandDofs> offset{};
};

// Tolerance (normalized units) for a 13-DOF posture to count as reachable by the map.
inline constexpr double kPmdMapTolerance = 1e-4;

// 13 normalized hand DOF from H glove coordinates.
void hand_from_glove(const PmdModel& pmd, const PmdVector& glove, HandVector& hand_norm) noexcept;

// H glove coordinates from 13 normalized hand DOF. Returns NotInPmdMap when the
// posture breaks a constraint of the map by more than kPmdMapTolerance; then
// *broken_dof (if given) names the first offending hand DOF index.
Status glove_from_hand(const PmdModel& pmd, const HandVector& hand_norm, PmdVector& glove,
                       int* broken_dof = nullptr) noexcept;

}  // namespace handplan
