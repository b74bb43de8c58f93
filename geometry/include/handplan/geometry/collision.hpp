// Narrow-phase intersection of two placed shapes: closed form for sphere and
// capsule pairs (segment-segment distance), libccd (GJK/MPR, support
// functions over the shape types) for boxes, cylinders and convex polytopes,
// with a bounding-sphere rejection first. Allocation-free.
//
// `margin` inflates a shape by a sphere of that radius (Minkowski sum): the
// robot's scene padding. Touching counts as intersecting. When libccd hits its
// iteration cap the pair counts as colliding (the conservative answer).
#pragma once

#include <cstdint>

#include "handplan/geometry/shape.hpp"
#include "handplan/geometry/types.hpp"

namespace handplan {

struct CollisionStats {
  std::uint64_t tests = 0;            // calls of shapes_intersect
  std::uint64_t bound_rejects = 0;    // answered by the bounding spheres
  std::uint64_t closed_form = 0;      // answered in closed form
  std::uint64_t ccd_calls = 0;        // answered by libccd
  std::uint64_t support_calls = 0;    // Minkowski-difference support evaluations inside libccd
  std::uint64_t iteration_caps = 0;   // libccd ran out of iterations (counted as collision)
  std::uint64_t uncertified = 0;      // libccd said "apart" without a separating direction to
                                      // prove it (counted as collision, see docs/COLLISION.md)
  std::uint64_t axis_rejects = 0;     // proven apart by separated_along() before the narrow phase
  std::uint64_t line_rejects = 0;     // self pairs whose capsules' lines are apart (before the segments)
  std::uint64_t inner_accepts = 0;    // proven in contact by the inner balls (before libccd)
  // Batched checks (CollisionWorld::batch_free), per pair and lane:
  std::uint64_t lane_narrow = 0;      // left for the narrow phase (separating axes, then exact)
};

// A shape placed in the world: `pose` is the world pose of the shape's own
// frame (that is, parent pose * shape.local), `margin` its inflation (m).
struct PlacedShape {
  const Shape* shape = nullptr;
  Pose pose;
  double margin = 0.0;
};

// Bounding sphere of a shape in its own frame (centre, radius), margin excluded.
struct BoundingSphere {
  Vec3 center = Vec3::Zero();
  double radius = 0.0;
};

// A ball inside the shape, in its own frame, margin excluded, centred on the
// bounding sphere's centre: two placed shapes whose inner balls (inflated by
// the margins) meet are in contact. Sphere: itself; capsule, cylinder, box:
// the largest centred ball; hull: hull_inner_radius (finalize_shape), 0 when
// not finalized. Shrunk by 1e-9 of the bounding radius against rounding.
BoundingSphere inner_ball(const Shape& shape) noexcept;
BoundingSphere bounding_sphere(const Shape& shape) noexcept;

// True when the two (inflated) shapes intersect or touch.
bool shapes_intersect(const PlacedShape& a, const PlacedShape& b, CollisionStats* stats = nullptr) noexcept;

// How the libccd path runs (docs/COLLISION.md). The defaults are what the
// planner uses; tests and benchmarks pass others, e.g. a tiny
// max_support_calls to exercise the iteration cap, or the other algorithm.
enum class CcdAlgorithm : std::uint8_t { Mpr, Gjk };
struct CcdSettings {
  CcdAlgorithm algorithm = CcdAlgorithm::Mpr;
  // Budget of Minkowski-difference support evaluations per test; running out
  // counts as a collision (CollisionStats::iteration_caps).
  int max_support_calls = 100;
  // MPR's portal tolerance, relative to the pair's combined bounding radius.
  double mpr_tolerance = 1e-9;
};
bool shapes_intersect(const PlacedShape& a, const PlacedShape& b, const CcdSettings& settings,
                      CollisionStats* stats = nullptr) noexcept;
// The same; when the answer is "apart" by libccd's certificate, *axis (if
// not null) is set to the separating direction found (world frame, from a
// towards b), else left alone. Callers keep it for separated_along().
bool shapes_intersect(const PlacedShape& a, const PlacedShape& b, const CcdSettings& settings,
                      CollisionStats* stats, Vec3* axis) noexcept;

// Does shapes_intersect(a, b) take libccd (rather than a closed form)?
bool pair_needs_ccd(ShapeType a, ShapeType b) noexcept;

// A cheap proof of "apart": the support heights of both inflated shapes
// along the world direction u (from a towards b; need not be unit). True
// when the shapes are separated along u by more than `band` times their
// reach (both bounding radii and margins); shapes_intersect then answers
// false as well, since it is tight beyond 1e-7 of the reach
// (docs/COLLISION.md). False for u = 0, null shapes and empty hulls.
bool separated_along(const PlacedShape& a, const PlacedShape& b, const Vec3& u, double band = 1e-6) noexcept;
// Its support height: max over the inflated shape of x.u, u a unit world
// direction (for a hull: the largest vertex dot product, read simd::kWidth
// vertices at a time from the finalized coordinate arrays, else from
// `vertices`; the same value either way).
double support_height(const PlacedShape& s, const Vec3& u) noexcept;

// Squared distance between segments [p0,p1] and [q0,q1] (closed form).
double segment_segment_distance_sq(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) noexcept;

// Squared distance from point x to segment [p0, p1] (a degenerate segment: to p0).
inline double point_segment_distance_sq(const Vec3& x, const Vec3& p0, const Vec3& p1) noexcept {
  const Vec3 d = p1 - p0;
  const double len_sq = d.squaredNorm();
  double t = len_sq > 0.0 ? (x - p0).dot(d) / len_sq : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (p0 + t * d - x).squaredNorm();
}

}  // namespace handplan
