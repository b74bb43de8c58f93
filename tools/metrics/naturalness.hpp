// Naturalness of a path: how far the hand postures stray
// from the plane of the first two principal motion directions. The paper's
// claim is that PMD paths move the hand through human-like postures; the
// measure is the distance of the glove coordinates g (H normalized glove
// coordinates, the planning coordinates after the arm joints) from the affine
// span  b + span(ê_1, ê_2)  of the PMD model (b the PCA mean, ê_1, ê_2 the
// first two columns of the model's orthonormal basis, i.e. PMD 1 and PMD 2):
//     d(g) = | (I - ê_1 ê_1ᵀ - ê_2 ê_2ᵀ) (g - b) |     (Euclidean, unscaled by λ)
// 0 for a posture on the plane. Host side (allocates).
//
// Beside it, the PMD radius (docs/PLANNER.md, "Naturalness"): how typical a
// posture is of the human data the PMD model summarizes, the RMS of its
// λ-scaled PMD coordinates over all H directions,
//     r(g) = sqrt( (1/H) Σ_i (ê_i·(g - b) / λ_i)² ),
// 1 on average at the PMD box's half-sides. The plane distance leaves out the
// minor directions (PMD 3..H) at their full weight whatever their spread; the
// radius weighs a motion along each by how far humans move that way. Start
// and goal postures off the PMD 1-2 plane fix most of the plane distance of
// any path between them; the radius tells a path whose fingers move the way
// the data's do from one whose fingers wander along directions it hardly has.
#pragma once

#include <cstddef>
#include <vector>

#include "handplan/geometry/pmd_model.hpp"
#include "handplan/geometry/robot_model.hpp"
#include "handplan/geometry/types.hpp"

namespace handplan::io {

// Distance of glove coordinates `glove` (pmd.dims entries) from b + span(ê_1, ê_2).
// A model with H <= 2 spans its whole space: 0.
double pmd_plane_distance(const PmdModel& pmd, const PmdVector& glove);

// The PMD radius r(g) of glove coordinates `glove` (pmd.dims entries).
double pmd_radius(const PmdModel& pmd, const PmdVector& glove);

// Sampling step along a path, in planning coordinates (Euclidean over the arm
// joints and the glove coordinates): the planners' default edge resolution.
inline constexpr double kNaturalnessStep = 0.01;

struct Naturalness {
  double mean = 0.0;  // mean of d over the path, by arc length in planning coordinates
  double max = 0.0;   // maximum of d over the path
  int samples = 0;    // postures evaluated
  double radius_mean = 0.0;  // the same mean of the PMD radius r
};

// d along a path of waypoints in planning coordinates (arm joints normalized,
// then robot.pmd.dims glove coordinates). Each segment is cut into
// ceil(length / step) equal pieces; d is evaluated at every piece end (the
// waypoints included). mean: the trapezoid rule over those samples, weighted
// by arc length (a path of one point, or of zero length: d at its first point).
// max: over the samples — exact, since d is convex along a straight segment in
// glove coordinates, so its maximum over a segment lies at a waypoint.
// radius_mean: the PMD radius, averaged the same way. An empty path gives all 0.
Naturalness path_naturalness(const RobotModel& robot, const DofVector* waypoints, std::size_t count,
                             double step = kNaturalnessStep);
inline Naturalness path_naturalness(const RobotModel& robot, const std::vector<DofVector>& path,
                                    double step = kNaturalnessStep) {
  return path_naturalness(robot, path.data(), path.size(), step);
}

// Over several paths (one per solved run): the mean of their means and the
// maximum of their maxima, as `handplan bench` reports them
// (naturalness_mean, naturalness_max).
struct NaturalnessTally {
  double sum_of_means = 0.0;
  double sum_of_radius_means = 0.0;
  double max = 0.0;
  int paths = 0;
  void add(const Naturalness& n) {
    sum_of_means += n.mean;
    sum_of_radius_means += n.radius_mean;
    max = paths == 0 || n.max > max ? n.max : max;
    ++paths;
  }
  double mean() const { return paths > 0 ? sum_of_means / paths : 0.0; }
  double radius_mean() const { return paths > 0 ? sum_of_radius_means / paths : 0.0; }  // pmd_radius_mean
};

}  // namespace handplan::io
