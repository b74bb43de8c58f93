#include "ccd_support.hpp"

#include <ccd/ccd.h>

#include <cmath>

namespace handplan::detail {
namespace {

// "Apart" needs a direction d with h_A(d) + h_B(-d) below minus this
// (work-frame units, where the pair's combined bounding radius is 1).
constexpr double kCertificateSlack = 1e-12;

// Shared state of one libccd call.
struct CcdRun {
  unsigned long calls = 0;   // Minkowski support evaluations so far
  unsigned long budget = 0;
  bool exhausted = false;
  double dir_length = 0.0;    // |d| of the current support pair
  double first_height = 0.0;  // h_A(d), waiting for h_B(-d)
  double best_gap = 0.0;      // max over d of -(h_A(d) + h_B(-d)), 0 until one is positive
  Vec3 first_unit = Vec3::Zero();  // d / |d| of the current support pair
  Vec3 best_unit = Vec3::Zero();   // the direction of best_gap (work frame = a's orientation)
};

// One shape in the work frame: the frame of shape A, moved to A's bounding
// centre and scaled by 1 / (combined bounding radius), so that libccd's
// absolute epsilons act on numbers of order one whatever the shapes' size.
struct CcdBody {
  const Shape* shape = nullptr;
  Mat3 R = Mat3::Identity();  // shape frame -> work frame (rotation)
  bool rotated = false;       // false: R is the identity (shape A)
  Vec3 t = Vec3::Zero();      // shape-frame origin in the work frame
  double scale = 1.0;
  double inflate = 0.0;       // (core radius + margin) * scale
  Vec3 center = Vec3::Zero(); // interior point, work frame
  bool first = false;         // libccd's obj1 (its support is called first)
  CcdRun* run = nullptr;
};

Vec3 to_vec(const ccd_vec3_t* v) noexcept { return Vec3(v->v[0], v->v[1], v->v[2]); }
void from_vec(const Vec3& x, ccd_vec3_t* out) noexcept {
  out->v[0] = x.x();
  out->v[1] = x.y();
  out->v[2] = x.z();
}

void support(const void* obj, const ccd_vec3_t* dir, ccd_vec3_t* out) {
  const CcdBody& body = *static_cast<const CcdBody*>(obj);
  CcdRun& run = *body.run;
  const Vec3 d = to_vec(dir);
  // libccd asks obj2 for the exact negation of obj1's direction: one length.
  if (body.first) run.dir_length = d.norm();
  const double len = run.dir_length;
  const Vec3 unit = len > 0.0 ? Vec3(d / len) : Vec3::Zero();
  if (body.first && ++run.calls > run.budget) run.exhausted = true;
  if (run.exhausted) {
    // Out of budget: a point behind the origin as seen along dir, for both
    // shapes, makes the Minkowski support v = -2 dir/|dir| and v.dir < 0, on
    // which every GJK and MPR loop returns. The caller reports a collision.
    from_vec(-unit, out);
    return;
  }
  const Vec3 local_dir = body.rotated ? Vec3(body.R.transpose() * d) : d;
  const Vec3 core = core_support(*body.shape, local_dir);
  const Vec3 p = (body.rotated ? Vec3(body.R * core) : core) * body.scale + body.t + body.inflate * unit;
  from_vec(p, out);
  // Certificate: h_A(u) + h_B(-u) < 0 proves the pair apart (u = dir of obj1).
  const double height = p.dot(unit);
  if (body.first) {
    run.first_height = height;
    run.first_unit = unit;
  } else {
    const double gap = -(run.first_height + height);
    if (gap > run.best_gap) {
      run.best_gap = gap;
      run.best_unit = run.first_unit;
    }
  }
}

void center(const void* obj, ccd_vec3_t* out) { from_vec(static_cast<const CcdBody*>(obj)->center, out); }

// GJK's first direction: from A's centre towards B's, the likeliest
// separating axis.
void first_dir(const void* obj1, const void* obj2, ccd_vec3_t* dir) {
  const Vec3 d = static_cast<const CcdBody*>(obj2)->center - static_cast<const CcdBody*>(obj1)->center;
  from_vec(d.squaredNorm() > 0.0 ? d : Vec3::UnitX(), dir);
}

}  // namespace

double core_radius(const Shape& shape) noexcept {
  return shape.type == ShapeType::Sphere || shape.type == ShapeType::Capsule ? shape.radius : 0.0;
}

Vec3 core_support(const Shape& shape, const Vec3& d) noexcept {
  switch (shape.type) {
    case ShapeType::Sphere: return Vec3::Zero();
    case ShapeType::Capsule: return Vec3(0.0, 0.0, d.z() >= 0.0 ? shape.half_length : -shape.half_length);
    case ShapeType::Cylinder: {
      const double rho = std::sqrt(d.x() * d.x() + d.y() * d.y());
      const double k = rho > 0.0 ? shape.radius / rho : 0.0;
      return Vec3(k * d.x(), k * d.y(), d.z() >= 0.0 ? shape.half_length : -shape.half_length);
    }
    case ShapeType::Box: {
      const Vec3& h = shape.half_extents;
      return Vec3(d.x() >= 0.0 ? h.x() : -h.x(), d.y() >= 0.0 ? h.y() : -h.y(), d.z() >= 0.0 ? h.z() : -h.z());
    }
    case ShapeType::Convex: {
      const int n = shape.vertex_count < kMaxHullVertices ? shape.vertex_count : kMaxHullVertices;
      if (n <= 0) return Vec3::Zero();
      int best = 0;
      double best_dot = shape.vertices[0].dot(d);
      for (int i = 1; i < n; ++i) {
        const double v = shape.vertices[static_cast<std::size_t>(i)].dot(d);
        if (v > best_dot) {
          best_dot = v;
          best = i;
        }
      }
      return shape.vertices[static_cast<std::size_t>(best)];
    }
  }
  return Vec3::Zero();
}

bool ccd_shapes_intersect(const PlacedShape& a, const BoundingSphere& ba, const PlacedShape& b,
                          const BoundingSphere& bb, const CcdSettings& settings,
                          CollisionStats* stats, Vec3* axis) noexcept {
  const double reach = ba.radius + bb.radius + a.margin + b.margin;
  if (!(reach > 0.0)) return true;  // two points that the bounding test found coincident
  const double scale = 1.0 / reach;

  CcdRun run;
  run.budget = settings.max_support_calls > 0 ? static_cast<unsigned long>(settings.max_support_calls) : 1UL;

  // Work frame: A's frame, origin at A's bounding centre, scaled.
  CcdBody body_a;
  body_a.shape = a.shape;
  body_a.t = -ba.center * scale;
  body_a.scale = scale;
  body_a.inflate = (core_radius(*a.shape) + a.margin) * scale;
  body_a.center = Vec3::Zero();
  body_a.first = true;
  body_a.run = &run;

  CcdBody body_b;
  body_b.shape = b.shape;
  body_b.R = a.pose.R.transpose() * b.pose.R;
  body_b.rotated = true;
  body_b.t = (a.pose.R.transpose() * (b.pose.t - a.pose.t) - ba.center) * scale;
  body_b.scale = scale;
  body_b.inflate = (core_radius(*b.shape) + b.margin) * scale;
  body_b.center = body_b.R * bb.center * scale + body_b.t;
  body_b.run = &run;

  ccd_t ccd;
  CCD_INIT(&ccd);
  ccd.first_dir = first_dir;
  ccd.support1 = support;
  ccd.support2 = support;
  ccd.center1 = center;
  ccd.center2 = center;
  // GJK's own cap returns "apart": keep it out of reach so that the budget
  // (which the caller sees) always ends the loop first.
  ccd.max_iterations = run.budget + 8;
  ccd.mpr_tolerance = settings.mpr_tolerance;

  const int hit = settings.algorithm == CcdAlgorithm::Gjk ? ccdGJKIntersect(&body_a, &body_b, &ccd)
                                                          : ccdMPRIntersect(&body_a, &body_b, &ccd);
  const unsigned long calls = run.calls < run.budget ? run.calls : run.budget;
  bool result = true;
  if (stats != nullptr) {
    ++stats->ccd_calls;
    stats->support_calls += calls;
  }
  if (run.exhausted) {
    if (stats != nullptr) ++stats->iteration_caps;
  } else if (hit != 0) {
    result = true;
  } else if (run.best_gap > kCertificateSlack) {
    result = false;
    // h_A(u) + h_B(-u) < 0: B lies beyond A along u, so u points from a towards b.
    if (axis != nullptr) *axis = run.best_unit;
  } else {
    if (stats != nullptr) ++stats->uncertified;
  }
  return result;
}

}  // namespace handplan::detail
