#include "handplan/geometry/collision.hpp"

#include <algorithm>
#include <cmath>

#include "ccd_support.hpp"
#include "handplan/geometry/simd.hpp"

namespace handplan {
namespace {

double clamp01(double x) noexcept { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

// Squared distance from a point (in the box frame) to a box.
double point_box_dist_sq(const Vec3& q, const Vec3& half) noexcept {
  const Vec3 out = (q.cwiseAbs() - half).cwiseMax(0.0);
  return out.squaredNorm();
}

// Squared distance from a point (in the cylinder frame) to a solid cylinder.
double point_cylinder_dist_sq(const Vec3& q, double radius, double half_length) noexcept {
  const double dr = std::sqrt(q.x() * q.x() + q.y() * q.y()) - radius;
  const double dz = std::abs(q.z()) - half_length;
  const double er = dr > 0.0 ? dr : 0.0;
  const double ez = dz > 0.0 ? dz : 0.0;
  return er * er + ez * ez;
}

// The capsule's segment, world frame.
void capsule_segment(const PlacedShape& c, Vec3& p0, Vec3& p1) noexcept {
  const Vec3 axis = c.pose.R.col(2) * c.shape->half_length;
  p0 = c.pose.t - axis;
  p1 = c.pose.t + axis;
}

bool within(double dist_sq, double reach) noexcept { return dist_sq <= reach * reach; }

// Closed forms. `s` is a sphere (or a capsule for capsule_capsule); reach is
// the sum of the radii and margins.
bool sphere_capsule(const PlacedShape& s, const PlacedShape& c) noexcept {
  Vec3 p0, p1;
  capsule_segment(c, p0, p1);
  const double reach = s.shape->radius + c.shape->radius + s.margin + c.margin;
  return within(point_segment_distance_sq(s.pose.t, p0, p1), reach);
}

bool capsule_capsule(const PlacedShape& a, const PlacedShape& b) noexcept {
  Vec3 a0, a1, b0, b1;
  capsule_segment(a, a0, a1);
  capsule_segment(b, b0, b1);
  const double reach = a.shape->radius + b.shape->radius + a.margin + b.margin;
  return within(segment_segment_distance_sq(a0, a1, b0, b1), reach);
}

bool sphere_box(const PlacedShape& s, const PlacedShape& box) noexcept {
  const Vec3 q = box.pose.R.transpose() * (s.pose.t - box.pose.t);
  const double reach = s.shape->radius + s.margin + box.margin;
  return within(point_box_dist_sq(q, box.shape->half_extents), reach);
}

bool sphere_cylinder(const PlacedShape& s, const PlacedShape& cyl) noexcept {
  const Vec3 q = cyl.pose.R.transpose() * (s.pose.t - cyl.pose.t);
  const double reach = s.shape->radius + s.margin + cyl.margin;
  return within(point_cylinder_dist_sq(q, cyl.shape->radius, cyl.shape->half_length), reach);
}

int vertex_count(const Shape& shape) noexcept {
  return shape.vertex_count < kMaxHullVertices ? shape.vertex_count : kMaxHullVertices;
}

}  // namespace

namespace {
// The largest ball around c inside the hull of the shape's vertices: along
// every direction n the hull lies in the slab [min v.n, max v.n], so c's
// distance to the slab's sides bounds the ball; over the normals of every
// vertex triple this includes every facet's normal, where the bound is the
// distance to the facet itself, and no direction bounds it below the true
// radius (the ball is inside every slab). O(n^4) for n <= kMaxHullVertices,
// once per shape at load. 0 when the hull is flat or c is not inside.
double hull_inner_radius(const Shape& shape, const Vec3& c) noexcept {
  const int n = vertex_count(shape);
  if (n < 4) return 0.0;
  const Vec3* v = shape.vertices.data();
  double scale = 0.0;
  for (int i = 0; i < n; ++i) scale = std::max(scale, (v[i] - c).norm());
  double r = scale;
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        Vec3 normal = (v[j] - v[i]).cross(v[k] - v[i]);
        const double len = normal.norm();
        if (!(len > 1e-12 * scale * scale)) continue;  // (nearly) collinear: no plane
        normal /= len;
        double lo = v[0].dot(normal), hi = lo;
        for (int m = 1; m < n; ++m) {
          const double h = v[m].dot(normal);
          lo = std::min(lo, h);
          hi = std::max(hi, h);
        }
        const double h = c.dot(normal);
        r = std::min(r, std::min(h - lo, hi - h));
        if (!(r > 0.0)) return 0.0;
      }
    }
  }
  // Against the rounding of the dot products (~1e-16 of scale each).
  r -= 1e-9 * scale;
  return r > 0.0 ? r : 0.0;
}
}  // namespace

void finalize_shape(Shape& shape) noexcept {
  shape.hull_radius = -1.0;
  shape.hull_inner_radius = 0.0;
  shape.soa_count = 0;
  if (shape.type != ShapeType::Convex) return;
  const int n = vertex_count(shape);
  for (int i = 0; i < n; ++i) {
    const std::size_t k = static_cast<std::size_t>(i);
    shape.soa_x[k] = shape.vertices[k].x();
    shape.soa_y[k] = shape.vertices[k].y();
    shape.soa_z[k] = shape.vertices[k].z();
  }
  shape.soa_count = n > 0 ? shape.vertex_count : 0;
  const BoundingSphere b = bounding_sphere(shape);
  shape.hull_center = b.center;
  shape.hull_radius = b.radius;
  shape.hull_inner_radius = hull_inner_radius(shape, b.center);
}

BoundingSphere bounding_sphere(const Shape& shape) noexcept {
  BoundingSphere b;
  switch (shape.type) {
    case ShapeType::Sphere: b.radius = shape.radius; break;
    case ShapeType::Capsule: b.radius = shape.radius + shape.half_length; break;
    case ShapeType::Cylinder: b.radius = std::sqrt(shape.radius * shape.radius + shape.half_length * shape.half_length); break;
    case ShapeType::Box: b.radius = shape.half_extents.norm(); break;
    case ShapeType::Convex: {
      if (shape.hull_radius >= 0.0) {
        b.center = shape.hull_center;
        b.radius = shape.hull_radius;
        break;
      }
      // Centred on the vertex centroid: not the smallest sphere, but an
      // interior point of the hull, which MPR needs as its centre.
      const int n = vertex_count(shape);
      if (n <= 0) break;
      Vec3 sum = Vec3::Zero();
      for (int i = 0; i < n; ++i) sum += shape.vertices[static_cast<std::size_t>(i)];
      b.center = sum / static_cast<double>(n);
      double r_sq = 0.0;
      for (int i = 0; i < n; ++i) {
        const double d = (shape.vertices[static_cast<std::size_t>(i)] - b.center).squaredNorm();
        if (d > r_sq) r_sq = d;
      }
      b.radius = std::sqrt(r_sq);
      break;
    }
  }
  return b;
}

double segment_segment_distance_sq(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) noexcept {
  // The minimum of |p(s) - q(t)|^2 over [0,1]^2 is the interior critical
  // point or lies on an edge of the square; an edge minimum is an endpoint's
  // distance to the other segment. Taking the smallest of these candidates
  // (each the distance of two real points on the segments) stays exact for
  // parallel and zero-length segments, where the critical point is undefined.
  double best = point_segment_distance_sq(p0, q0, q1);
  const double cand[3] = {point_segment_distance_sq(p1, q0, q1), point_segment_distance_sq(q0, p0, p1),
                          point_segment_distance_sq(q1, p0, p1)};
  for (double c : cand) best = c < best ? c : best;

  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 r = p0 - q0;
  const double a = d1.squaredNorm();
  const double e = d2.squaredNorm();
  const double b = d1.dot(d2);
  const double c = d1.dot(r);
  const double f = d2.dot(r);
  const double denom = a * e - b * b;  // >= 0; 0 when parallel or degenerate
  if (denom > 0.0) {
    const double s = clamp01((b * f - c * e) / denom);
    const double t = clamp01((a * f - b * c) / denom);
    const double inner = (p0 + s * d1 - q0 - t * d2).squaredNorm();
    best = inner < best ? inner : best;
  }
  return best;
}

BoundingSphere inner_ball(const Shape& shape) noexcept {
  BoundingSphere b;
  double r = 0.0;
  switch (shape.type) {
    case ShapeType::Sphere: r = shape.radius; break;
    case ShapeType::Capsule: r = shape.radius; break;
    case ShapeType::Cylinder: r = std::min(shape.radius, shape.half_length); break;
    case ShapeType::Box: r = shape.half_extents.minCoeff(); break;
    case ShapeType::Convex:
      // Only a finalized hull knows its inner ball (hull_radius >= 0).
      if (shape.hull_radius >= 0.0) {
        b.center = shape.hull_center;
        b.radius = shape.hull_inner_radius;
      }
      return b;
  }
  b.radius = std::max(0.0, r - 1e-9 * bounding_sphere(shape).radius);
  return b;
}

bool shapes_intersect(const PlacedShape& a, const PlacedShape& b, CollisionStats* stats) noexcept {
  return shapes_intersect(a, b, CcdSettings{}, stats, nullptr);
}

bool shapes_intersect(const PlacedShape& a, const PlacedShape& b, const CcdSettings& settings,
                      CollisionStats* stats) noexcept {
  return shapes_intersect(a, b, settings, stats, nullptr);
}

bool pair_needs_ccd(ShapeType a, ShapeType b) noexcept {
  const ShapeType lo = static_cast<int>(a) <= static_cast<int>(b) ? a : b;
  const ShapeType hi = static_cast<int>(a) <= static_cast<int>(b) ? b : a;
  if (lo == ShapeType::Sphere) return hi == ShapeType::Convex;
  return !(lo == ShapeType::Capsule && hi == ShapeType::Capsule);
}

namespace {
// Support height of the inflated shape along the unit world direction u:
// max over the shape of x.u = max over the core of y.(R^T u) + t.u. Hulls
// need only the largest dot product, not the vertex (a branch-free loop).
// The largest x*dx + y*dy + z*dz over the hull's n >= 1 vertices, each dot
// product evaluated as ((x*dx + y*dy) + z*dz) in every branch (no FMA:
// -ffp-contract=off), so the SIMD and scalar loops return the same value.
double hull_max_dot(const Shape& shape, int n, double dx, double dy, double dz) noexcept {
  if (shape.soa_count != shape.vertex_count) {  // not finalized: the vertices as stored
    const Vec3* v = shape.vertices.data();
    double h = v[0].x() * dx + v[0].y() * dy + v[0].z() * dz;
    for (int i = 1; i < n; ++i) {
      const double d = v[i].x() * dx + v[i].y() * dy + v[i].z() * dz;
      h = d > h ? d : h;
    }
    return h;
  }
  const double* x = shape.soa_x.data();
  const double* y = shape.soa_y.data();
  const double* z = shape.soa_z.data();
  double h = x[0] * dx + y[0] * dy + z[0] * dz;
  int i = 1;
  // simd::kWidth vertices at a time where the target has lanes (a maximum does
  // not depend on the order, and every dot product is the scalar loop's).
  if constexpr (simd::kWidth > 1) {
    constexpr int w = simd::kWidth;
    if (n > w) {
      const simd::Lanes ux = simd::splat(dx), uy = simd::splat(dy), uz = simd::splat(dz);
      simd::Lanes best = simd::splat(h);
      for (; i + w - 1 < n; i += w) {
        best = simd::max(best, simd::load(x + i) * ux + simd::load(y + i) * uy + simd::load(z + i) * uz);
      }
      double lanes[w];
      simd::store(lanes, best);
      for (int l = 0; l < w; ++l) h = lanes[l] > h ? lanes[l] : h;
    }
  }
  for (; i < n; ++i) {
    const double d = x[i] * dx + y[i] * dy + z[i] * dz;
    h = d > h ? d : h;
  }
  return h;
}

}  // namespace

double support_height(const PlacedShape& s, const Vec3& u) noexcept {
  const Vec3 local = s.pose.R.transpose() * u;
  double h = 0.0;
  if (s.shape->type == ShapeType::Convex) {
    h = hull_max_dot(*s.shape, vertex_count(*s.shape), local.x(), local.y(), local.z());
  } else {
    h = detail::core_support(*s.shape, local).dot(local);
  }
  return h + s.pose.t.dot(u) + detail::core_radius(*s.shape) + s.margin;
}

bool separated_along(const PlacedShape& a, const PlacedShape& b, const Vec3& u, double band) noexcept {
  if (a.shape == nullptr || b.shape == nullptr) return false;
  if ((a.shape->type == ShapeType::Convex && vertex_count(*a.shape) <= 0) ||
      (b.shape->type == ShapeType::Convex && vertex_count(*b.shape) <= 0)) {
    return false;
  }
  const double n = u.norm();
  if (!(n > 0.0) || !std::isfinite(n)) return false;
  const Vec3 unit = u / n;
  const double gap = -(support_height(a, unit) + support_height(b, -unit));
  const double reach = bounding_sphere(*a.shape).radius + bounding_sphere(*b.shape).radius + a.margin + b.margin;
  return gap > band * reach;
}

bool shapes_intersect(const PlacedShape& a_in, const PlacedShape& b_in, const CcdSettings& settings,
                      CollisionStats* stats, Vec3* axis) noexcept {
  if (stats != nullptr) ++stats->tests;
  if (a_in.shape == nullptr || b_in.shape == nullptr) return false;
  // An empty hull is the empty set.
  if ((a_in.shape->type == ShapeType::Convex && vertex_count(*a_in.shape) <= 0) ||
      (b_in.shape->type == ShapeType::Convex && vertex_count(*b_in.shape) <= 0)) {
    return false;
  }
  // One order per pair type: a's type <= b's type.
  const bool swap = static_cast<int>(a_in.shape->type) > static_cast<int>(b_in.shape->type);
  const PlacedShape& a = swap ? b_in : a_in;
  const PlacedShape& b = swap ? a_in : b_in;

  const BoundingSphere ba = bounding_sphere(*a.shape);
  const BoundingSphere bb = bounding_sphere(*b.shape);
  const double reach = ba.radius + bb.radius + a.margin + b.margin;
  if ((a.pose.apply(ba.center) - b.pose.apply(bb.center)).squaredNorm() > reach * reach) {
    if (stats != nullptr) ++stats->bound_rejects;
    return false;
  }

  const ShapeType ta = a.shape->type;
  const ShapeType tb = b.shape->type;
  bool closed = true;
  bool hit = false;
  if (ta == ShapeType::Sphere) {
    switch (tb) {
      case ShapeType::Sphere: hit = true; break;  // the bounding spheres are the shapes
      case ShapeType::Capsule: hit = sphere_capsule(a, b); break;
      case ShapeType::Cylinder: hit = sphere_cylinder(a, b); break;
      case ShapeType::Box: hit = sphere_box(a, b); break;
      case ShapeType::Convex: closed = false; break;
    }
  } else if (ta == ShapeType::Capsule && tb == ShapeType::Capsule) {
    hit = capsule_capsule(a, b);
  } else {
    closed = false;
  }
  if (closed) {
    if (stats != nullptr) ++stats->closed_form;
    return hit;
  }
  // Contact proven by the inner balls (inside the shapes): no libccd run.
  const BoundingSphere ia = inner_ball(*a.shape);
  const BoundingSphere ib = inner_ball(*b.shape);
  if (ia.radius > 0.0 && ib.radius > 0.0) {
    const double inner = ia.radius + ib.radius + a.margin + b.margin;
    if ((a.pose.apply(ia.center) - b.pose.apply(ib.center)).squaredNorm() <= inner * inner) {
      if (stats != nullptr) ++stats->inner_accepts;
      return true;
    }
  }
  Vec3 found = Vec3::Zero();
  const bool ccd_hit = detail::ccd_shapes_intersect(a, ba, b, bb, settings, stats, axis != nullptr ? &found : nullptr);
  if (!ccd_hit && axis != nullptr) {
    // found: in a's frame, from a towards b; the caller's order may be swapped.
    const Vec3 world = a.pose.R * found;
    *axis = swap ? Vec3(-world) : world;
  }
  return ccd_hit;
}

}  // namespace handplan
