// libccd glue of the narrow phase (private to geometry/src): support
// functions over the shape types, the MPR centre, a support-call budget that
// makes every libccd loop terminate, and a separating-direction certificate
// for every "apart" answer. See docs/COLLISION.md.
#pragma once

#include "handplan/geometry/collision.hpp"

namespace handplan::detail {

// Farthest point of the shape's core in direction d (shape frame, d need not
// be unit). The core of a sphere is its centre and that of a capsule its
// segment: their radius is added like a margin (core_radius).
Vec3 core_support(const Shape& shape, const Vec3& d) noexcept;
double core_radius(const Shape& shape) noexcept;

// The libccd test of a pair that passed the bounding-sphere test. `ba`, `bb`:
// the shapes' bounding spheres in their own frames (their centres are interior
// points: MPR's centres). On a certified "apart", *axis (if not null) is the
// separating direction in a's frame (unit, from a towards b).
bool ccd_shapes_intersect(const PlacedShape& a, const BoundingSphere& ba, const PlacedShape& b,
                          const BoundingSphere& bb, const CcdSettings& settings,
                          CollisionStats* stats, Vec3* axis = nullptr) noexcept;

}  // namespace handplan::detail
