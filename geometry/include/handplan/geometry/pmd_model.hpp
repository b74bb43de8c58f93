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

// The glove coordinates whose image under the map is nearest to a 13-DOF
// posture in the least-squares sense (normalized units): each DOF depends on one
// coordinate, so coordinate c takes sum(gain_d * (hand_d - offset_d)) /
// sum(gain_d^2) over the DOF d it drives; held DOF do not count, and a
// coordinate that drives no DOF is 0. For a posture on the map it is
// glove_from_hand's answer. A measured hand is never exactly on the map
// (sensor noise, tracking error): this is its nearest posture on it.
void project_onto_map(const PmdModel& pmd, const HandVector& hand_norm, PmdVector& glove) noexcept;

// ---- building the model from published PCA data ------------------------------

// The linear map glove coordinates -> 13 hand DOF (normalized units, handplan's
// convention), as PmdModel carries it: hand[d] = offset[d] + gain[d] * g[coordinate[d]],
// coordinate[d] = -1 holds DOF d at offset[d] (gain ignored).
struct PmdHandMap {
  std::array<int, kHandDofs> coordinate{};
  std::array<double, kHandDofs> gain{};
  std::array<double, kHandDofs> offset{};
};

// Published PCA data, in KAUTHAM's sign convention, as a robot file carries it
// (config/robots/*.json "pmd": kautham_mean, published[].column / eig_value /
// pca_index, kautham_flip, map). Everything normalized over the joint ranges.
//   dims       H, the glove coordinates (1..kMaxPmdDims).
//   published  k, the published columns (1..H).
//   mean       b (H): Kautham's <Offset>, over Kautham's ranges.
//   columns    H x k: Kautham's <Control> columns (unit, mutually orthogonal
//              within kPmdPublishedTolerance), in PCA order.
//   full_side  k: Kautham's eigValue s_j, the FULL side of the box along column j.
//   pca_index  k: the 1-based PCA index of each published column, strictly
//              increasing, within 1..H (the 5PMD file: {1, 2, 3, 4, 8}).
//   flip       H: coordinate i counts opposite in Kautham (flexion, thumb
//              rotation): handplan's normalized value is 1 - Kautham's, so its
//              column entries change sign and its mean becomes 1 - b_i.
//   map        the glove -> 13 DOF map in HANDPLAN's convention (after the flip);
//              every coordinate must drive at least one DOF with a nonzero gain.
struct PmdPublishedData {
  int dims = 0;
  int published = 0;
  PmdVector mean;
  PmdMatrix columns;
  PmdVector full_side;
  std::array<int, kMaxPmdDims> pca_index{};
  std::array<bool, kMaxPmdDims> flip{};
  PmdHandMap map;
};

// How far the QR-re-orthonormalized published columns may move from the data
// (max abs entry, normalized units) before the data counts as not orthonormal.
inline constexpr double kPmdPublishedTolerance = 1e-3;

// What pmd_model_from_published measured.
struct PmdBuildReport {
  double max_published_deviation = 0.0;  // max |model column j - published column j| (handplan's convention), j < k
  double orthonormality_error = 0.0;     // max |(E^T E - I)_ij| of the built basis
};

// Builds the H-D model from published data (see docs/PMD_MODEL.md):
//  1. flip to handplan's convention (mean 1 - b_i, entries negated, for flipped i);
//  2. Householder QR of [E_k | I_H] (handplan's convention): basis columns 0..k-1
//     are QR's re-orthonormalized published columns, sign-fixed to match the data
//     (each within kPmdPublishedTolerance, else InvalidArgument); columns k..H-1
//     complete the basis, each with its largest-|.| entry positive;
//  3. half-sides: λ = s/2 for the published columns; the missing PCA indices get
//     λ by geometric interpolation of λ over the PCA index between the nearest
//     published neighbours (extrapolation beyond the ends with the ratio of the
//     nearest gap; one published column: its λ), assigned to the completed
//     columns in increasing PCA index.
// On error `model` is left unchanged. Allocation-free.
Status pmd_model_from_published(const PmdPublishedData& data, PmdModel& model,
                                PmdBuildReport* report = nullptr) noexcept;

// ---- the SAH 11-D glove model (3DOFCy_RHand_5PMD.rob, docs/FORMATS.md) --------
// Glove coordinates, in order: Thumb (= Thumb-Base), T-Prox, T-Med, I-Base,
// I-Prox, I-Med, M-Prox, M-Med, R-Base, R-Prox, R-Med. In handplan's convention
// coordinate 0 is thumb_abduction's normalized value and thumb_rotation = 1 - it;
// middle_abduction is held at 0.5; distal joints follow medial ones outside this map.
inline constexpr int kSahGloveDims = 11;

// The SAH glove map (glove coordinate -> 13 hand DOF, docs/FORMATS.md's DOF order).
PmdHandMap sah_glove_hand_map() noexcept;
// Which glove coordinates Kautham counts opposite (all flexion ones); entries
// beyond kSahGloveDims are false.
std::array<bool, kMaxPmdDims> sah_glove_kautham_flip() noexcept;

}  // namespace handplan
