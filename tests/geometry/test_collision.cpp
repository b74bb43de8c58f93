// Narrow phase against an independent reference.
//
// The reference never calls libccd or the library's support functions: it
// knows the exact distance from a point to each solid shape (the convex hull
// through its facets, found by brute force), and samples the surface of shape
// A adaptively (branch and bound over surface cells). dist(., B) is
// 1-Lipschitz, so a cell whose centre lies farther than m + cell radius from
// B cannot reach B inflated by m: that prunes it; a sample within m proves a
// hit. Cells are split until every cell is pruned ("apart"), a sample hits
// ("intersect"), or a cell gets smaller than the sampling floor or the
// evaluation budget runs out ("ambiguous": no assertion, counted).
// Containment (B inside A) is caught first by testing each shape's interior
// point against the other.
//
// What shapes_intersect promises (docs/COLLISION.md): true for every pair at
// distance <= margins; false for every pair farther apart than margins plus
// kBand * (combined bounding radius). Between the two it may answer either.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/geometry/collision.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kBand = 1e-7;         // the promised tolerance band, relative to the reach
constexpr double kSampleFloor = 2e-8;  // smallest reference cell, relative to the reach
constexpr long kEvalBudget = 200000;   // point-distance evaluations per reference decision

constexpr std::array<ShapeType, 5> kTypes = {ShapeType::Sphere, ShapeType::Capsule, ShapeType::Cylinder,
                                             ShapeType::Box, ShapeType::Convex};

// ---------------------------------------------------------------------------
// Reference geometry (independent of the library's code)

double clamp01(double x) { return x < 0.0 ? 0.0 : (x > 1.0 ? 1.0 : x); }

double ref_point_segment_dist(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double l2 = ab.squaredNorm();
  const double t = l2 > 0.0 ? clamp01((p - a).dot(ab) / l2) : 0.0;
  return (a + t * ab - p).norm();
}

double ref_point_triangle_dist(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 n = (b - a).cross(c - a);
  const double nn = n.squaredNorm();
  if (nn > 0.0) {
    const Vec3 q = p - n * ((p - a).dot(n) / nn);  // projection onto the plane
    const bool inside = (b - a).cross(q - a).dot(n) >= 0.0 && (c - b).cross(q - b).dot(n) >= 0.0 &&
                        (a - c).cross(q - c).dot(n) >= 0.0;
    if (inside) return (p - q).norm();
  }
  return std::min({ref_point_segment_dist(p, a, b), ref_point_segment_dist(p, b, c), ref_point_segment_dist(p, c, a)});
}

struct Facet {
  Vec3 a, b, c;
  Vec3 normal;  // outward unit
  double offset;
};

// Brute-force hull: every vertex triangle whose plane has all vertices on one
// side. Coplanar groups give overlapping triangles; their union is the face.
std::vector<Facet> hull_facets(const Shape& s) {
  std::vector<Facet> out;
  const int n = s.vertex_count;
  double size = 0.0;
  for (int i = 0; i < n; ++i) size = std::max(size, s.vertices[static_cast<std::size_t>(i)].norm());
  const double tol = 1e-12 * std::max(size, 1e-9);
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        const Vec3& a = s.vertices[static_cast<std::size_t>(i)];
        const Vec3& b = s.vertices[static_cast<std::size_t>(j)];
        const Vec3& c = s.vertices[static_cast<std::size_t>(k)];
        Vec3 nrm = (b - a).cross(c - a);
        if (nrm.norm() < 1e-14 * size * size) continue;
        nrm.normalize();
        double lo = 0.0, hi = 0.0;
        for (int m = 0; m < n; ++m) {
          const double side = nrm.dot(s.vertices[static_cast<std::size_t>(m)] - a);
          lo = std::min(lo, side);
          hi = std::max(hi, side);
        }
        if (hi <= tol) out.push_back(Facet{a, b, c, nrm, nrm.dot(a)});
        if (lo >= -tol) out.push_back(Facet{a, b, c, -nrm, -nrm.dot(a)});
      }
    }
  }
  return out;
}

struct RefShape {
  Shape shape;
  Pose pose;
  double margin = 0.0;
  std::vector<Facet> facets;  // convex only
  Vec3 interior = Vec3::Zero();  // shape frame

  PlacedShape placed() const { return PlacedShape{&shape, pose, margin}; }
};

void finish(RefShape& r) {
  if (r.shape.type == ShapeType::Convex) {
    r.facets = hull_facets(r.shape);
    Vec3 sum = Vec3::Zero();
    for (int i = 0; i < r.shape.vertex_count; ++i) sum += r.shape.vertices[static_cast<std::size_t>(i)];
    r.interior = sum / r.shape.vertex_count;
    finalize_shape(r.shape);  // as the loaders do: the hull's inner ball, its coordinate arrays
  }
}

// Exact distance from a shape-frame point to the solid shape (margin excluded).
double ref_local_dist(const RefShape& r, const Vec3& q) {
  const Shape& s = r.shape;
  switch (s.type) {
    case ShapeType::Sphere: return std::max(0.0, q.norm() - s.radius);
    case ShapeType::Capsule:
      return std::max(0.0, ref_point_segment_dist(q, Vec3(0, 0, -s.half_length), Vec3(0, 0, s.half_length)) - s.radius);
    case ShapeType::Cylinder: {
      const double dr = std::max(0.0, std::sqrt(q.x() * q.x() + q.y() * q.y()) - s.radius);
      const double dz = std::max(0.0, std::abs(q.z()) - s.half_length);
      return std::sqrt(dr * dr + dz * dz);
    }
    case ShapeType::Box: {
      double sum = 0.0;
      for (int i = 0; i < 3; ++i) {
        const double e = std::max(0.0, std::abs(q[i]) - s.half_extents[i]);
        sum += e * e;
      }
      return std::sqrt(sum);
    }
    case ShapeType::Convex: {
      bool inside = true;
      for (const Facet& f : r.facets) {
        if (f.normal.dot(q) - f.offset > 0.0) {
          inside = false;
          break;
        }
      }
      if (inside) return 0.0;
      double best = 1e300;
      for (const Facet& f : r.facets) best = std::min(best, ref_point_triangle_dist(q, f.a, f.b, f.c));
      return best;
    }
  }
  return 0.0;
}

double ref_dist(const RefShape& r, const Vec3& world) {
  return ref_local_dist(r, r.pose.R.transpose() * (world - r.pose.t));
}

// Farthest point of the inflated shape in world direction n (unit).
Vec3 ref_support(const RefShape& r, const Vec3& n) {
  const Shape& s = r.shape;
  const Vec3 d = r.pose.R.transpose() * n;
  Vec3 p = Vec3::Zero();
  double inflate = r.margin;
  switch (s.type) {
    case ShapeType::Sphere: inflate += s.radius; break;
    case ShapeType::Capsule:
      inflate += s.radius;
      p.z() = d.z() > 0 ? s.half_length : -s.half_length;
      break;
    case ShapeType::Cylinder: {
      const double rho = std::sqrt(d.x() * d.x() + d.y() * d.y());
      p = Vec3(s.radius * d.x() / rho, s.radius * d.y() / rho, d.z() > 0 ? s.half_length : -s.half_length);
      break;
    }
    case ShapeType::Box:
      for (int i = 0; i < 3; ++i) p[i] = d[i] > 0 ? s.half_extents[i] : -s.half_extents[i];
      break;
    case ShapeType::Convex: {
      double best = -1e300;
      for (int i = 0; i < s.vertex_count; ++i) {
        const Vec3& v = s.vertices[static_cast<std::size_t>(i)];
        if (v.dot(d) > best) {
          best = v.dot(d);
          p = v;
        }
      }
      break;
    }
  }
  return r.pose.apply(p) + inflate * n;
}

double ref_bound_radius(const RefShape& r) {
  const Shape& s = r.shape;
  switch (s.type) {
    case ShapeType::Sphere: return s.radius;
    case ShapeType::Capsule: return s.radius + s.half_length;
    case ShapeType::Cylinder: return std::sqrt(s.radius * s.radius + s.half_length * s.half_length);
    case ShapeType::Box: return s.half_extents.norm();
    case ShapeType::Convex: {
      double best = 0.0;
      for (int i = 0; i < s.vertex_count; ++i)
        best = std::max(best, (s.vertices[static_cast<std::size_t>(i)] - r.interior).norm());
      return best;
    }
  }
  return 0.0;
}

// The pair's combined bounding radius, margins included: the unit of the band.
double reach(const RefShape& a, const RefShape& b) {
  return ref_bound_radius(a) + ref_bound_radius(b) + a.margin + b.margin;
}

// ---------------------------------------------------------------------------
// Surface cells of the solid shapes (shape frame)

enum class CellKind { SpherePatch, CylinderSide, Disc, Quad, Triangle };

struct Cell {
  CellKind kind;
  Vec3 o = Vec3::Zero();  // sphere / disc centre, quad centre
  double r = 0.0;         // sphere / cylinder radius
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  Vec3 a = Vec3::Zero(), b = Vec3::Zero(), c = Vec3::Zero();  // quad axes (a, b) or triangle
};

Vec3 cell_point(const Cell& c) {
  const double u = 0.5 * (c.u0 + c.u1);
  const double v = 0.5 * (c.v0 + c.v1);
  switch (c.kind) {
    case CellKind::SpherePatch:  // u = polar angle, v = azimuth
      return c.o + c.r * Vec3(std::sin(u) * std::cos(v), std::sin(u) * std::sin(v), std::cos(u));
    case CellKind::CylinderSide:  // u = azimuth, v = z
      return Vec3(c.r * std::cos(u), c.r * std::sin(u), v);
    case CellKind::Disc:  // u = rho, v = azimuth
      return c.o + Vec3(u * std::cos(v), u * std::sin(v), 0.0);
    case CellKind::Quad: return c.o + u * c.a + v * c.b;
    case CellKind::Triangle: return (c.a + c.b + c.c) / 3.0;
  }
  return Vec3::Zero();
}

// Upper bound on the distance from cell_point to any point of the cell (the
// length of a path inside the cell: first along u, then along v).
double cell_radius(const Cell& c) {
  const double du = c.u1 - c.u0;
  const double dv = c.v1 - c.v0;
  switch (c.kind) {
    case CellKind::SpherePatch: {
      const double smax = (c.u0 <= kPi / 2 && c.u1 >= kPi / 2) ? 1.0 : std::max(std::sin(c.u0), std::sin(c.u1));
      return 0.5 * c.r * (du + smax * dv);
    }
    case CellKind::CylinderSide: return 0.5 * (c.r * du + dv);
    case CellKind::Disc: return 0.5 * (du + c.u1 * dv);
    case CellKind::Quad: return 0.5 * std::sqrt(du * du + dv * dv);
    case CellKind::Triangle: {
      const Vec3 m = cell_point(c);
      return std::max({(c.a - m).norm(), (c.b - m).norm(), (c.c - m).norm()});
    }
  }
  return 0.0;
}

void split(const Cell& c, std::vector<Cell>& out) {
  if (c.kind == CellKind::Triangle) {
    const Vec3 ab = 0.5 * (c.a + c.b), bc = 0.5 * (c.b + c.c), ca = 0.5 * (c.c + c.a);
    const std::array<std::array<Vec3, 3>, 4> t = {{{c.a, ab, ca}, {ab, c.b, bc}, {ca, bc, c.c}, {ab, bc, ca}}};
    for (const auto& v : t) {
      Cell k = c;
      k.a = v[0];
      k.b = v[1];
      k.c = v[2];
      out.push_back(k);
    }
    return;
  }
  const double um = 0.5 * (c.u0 + c.u1), vm = 0.5 * (c.v0 + c.v1);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) {
      Cell k = c;
      k.u0 = i == 0 ? c.u0 : um;
      k.u1 = i == 0 ? um : c.u1;
      k.v0 = j == 0 ? c.v0 : vm;
      k.v1 = j == 0 ? vm : c.v1;
      out.push_back(k);
    }
  }
}

void grid(Cell base, int nu, int nv, std::vector<Cell>& out) {
  const double du = (base.u1 - base.u0) / nu, dv = (base.v1 - base.v0) / nv;
  for (int i = 0; i < nu; ++i) {
    for (int j = 0; j < nv; ++j) {
      Cell k = base;
      k.u0 = base.u0 + i * du;
      k.u1 = base.u0 + (i + 1) * du;
      k.v0 = base.v0 + j * dv;
      k.v1 = base.v0 + (j + 1) * dv;
      out.push_back(k);
    }
  }
}

std::vector<Cell> surface_cells(const RefShape& r) {
  const Shape& s = r.shape;
  std::vector<Cell> out;
  auto sphere_part = [&](const Vec3& o, double u0, double u1, int bands) {
    Cell c{CellKind::SpherePatch};
    c.o = o;
    c.r = s.radius;
    c.u0 = u0;
    c.u1 = u1;
    c.v0 = 0;
    c.v1 = 2 * kPi;
    grid(c, bands, 8, out);
  };
  auto side = [&]() {
    Cell c{CellKind::CylinderSide};
    c.r = s.radius;
    c.u0 = 0;
    c.u1 = 2 * kPi;
    c.v0 = -s.half_length;
    c.v1 = s.half_length;
    grid(c, 8, 2, out);
  };
  switch (s.type) {
    case ShapeType::Sphere: sphere_part(Vec3::Zero(), 0, kPi, 4); break;
    case ShapeType::Capsule:
      sphere_part(Vec3(0, 0, s.half_length), 0, kPi / 2, 2);
      sphere_part(Vec3(0, 0, -s.half_length), kPi / 2, kPi, 2);
      if (s.half_length > 0) side();
      break;
    case ShapeType::Cylinder: {
      side();
      for (double z : {-s.half_length, s.half_length}) {
        Cell c{CellKind::Disc};
        c.o = Vec3(0, 0, z);
        c.u0 = 0;
        c.u1 = s.radius;
        c.v0 = 0;
        c.v1 = 2 * kPi;
        grid(c, 1, 8, out);
      }
      break;
    }
    case ShapeType::Box: {
      const Vec3& h = s.half_extents;
      for (int axis = 0; axis < 3; ++axis) {
        const int ua = (axis + 1) % 3, va = (axis + 2) % 3;
        for (double sign : {-1.0, 1.0}) {
          Cell c{CellKind::Quad};
          c.o = Vec3::Zero();
          c.o[axis] = sign * h[axis];
          c.a = Vec3::Unit(ua);
          c.b = Vec3::Unit(va);
          c.u0 = -h[ua];
          c.u1 = h[ua];
          c.v0 = -h[va];
          c.v1 = h[va];
          out.push_back(c);
        }
      }
      break;
    }
    case ShapeType::Convex:
      for (const Facet& f : r.facets) {
        Cell c{CellKind::Triangle};
        c.a = f.a;
        c.b = f.b;
        c.c = f.c;
        out.push_back(c);
      }
      break;
  }
  return out;
}

enum class Ref { Intersect, Apart, Ambiguous };

// Is dist(A, B) <= m (cores, margins excluded)? floor: smallest cell radius.
Ref reference_decide(const RefShape& A, const RefShape& B, double m, double floor, long* evals) {
  if (ref_dist(B, A.pose.apply(A.interior)) <= m || ref_dist(A, B.pose.apply(B.interior)) <= m)
    return Ref::Intersect;
  std::vector<Cell> stack = surface_cells(A);
  bool ambiguous = false;
  long count = 0;
  while (!stack.empty()) {
    const Cell c = stack.back();
    stack.pop_back();
    const double d = ref_dist(B, A.pose.apply(cell_point(c)));
    ++count;
    if (d <= m) {
      *evals += count;
      return Ref::Intersect;
    }
    const double rad = cell_radius(c);
    if (d - rad > m) continue;
    if (rad < floor || count > kEvalBudget) {
      ambiguous = true;
      continue;
    }
    split(c, stack);
  }
  *evals += count;
  return ambiguous ? Ref::Ambiguous : Ref::Apart;
}

// ---------------------------------------------------------------------------
// Random shapes and poses

using Rng = std::mt19937_64;

double uniform(Rng& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

Mat3 random_rotation(Rng& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::Quaterniond q(g(rng), g(rng), g(rng), g(rng));
  q.normalize();
  return q.toRotationMatrix();
}

Vec3 random_unit(Rng& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  Vec3 v(g(rng), g(rng), g(rng));
  return v.normalized();
}

// Hand-sized shapes (metres), margin 0 half of the time.
RefShape random_shape(Rng& rng, ShapeType type) {
  RefShape r;
  Shape& s = r.shape;
  s.type = type;
  switch (type) {
    case ShapeType::Sphere: s.radius = uniform(rng, 0.005, 0.04); break;
    case ShapeType::Capsule:
      s.radius = uniform(rng, 0.003, 0.02);
      s.half_length = uniform(rng, 0.0, 1.0) < 0.1 ? 0.0 : uniform(rng, 0.002, 0.05);
      break;
    case ShapeType::Cylinder:
      s.radius = uniform(rng, 0.003, 0.03);
      s.half_length = uniform(rng, 0.002, 0.05);
      break;
    case ShapeType::Box:
      s.half_extents = Vec3(uniform(rng, 0.002, 0.05), uniform(rng, 0.002, 0.05), uniform(rng, 0.002, 0.05));
      break;
    case ShapeType::Convex: {
      const Vec3 axes(uniform(rng, 0.005, 0.04), uniform(rng, 0.005, 0.04), uniform(rng, 0.005, 0.04));
      const Mat3 rot = random_rotation(rng);
      const Vec3 offset(uniform(rng, -0.01, 0.01), uniform(rng, -0.01, 0.01), uniform(rng, -0.01, 0.01));
      s.vertex_count = static_cast<int>(uniform(rng, 4.0, 21.0));
      for (int i = 0; i < s.vertex_count; ++i)
        s.vertices[static_cast<std::size_t>(i)] = offset + rot * random_unit(rng).cwiseProduct(axes) * uniform(rng, 0.5, 1.0);
      break;
    }
  }
  r.margin = uniform(rng, 0.0, 1.0) < 0.5 ? 0.0 : uniform(rng, 0.0, 0.008);
  finish(r);
  return r;
}

// Long thin shapes (libccd's weak spots against large boxes).
RefShape thin_shape(Rng& rng, int kind) {
  RefShape r;
  Shape& s = r.shape;
  switch (kind) {
    case 0:
      s.type = ShapeType::Cylinder;
      s.radius = uniform(rng, 0.0005, 0.002);
      s.half_length = uniform(rng, 0.05, 0.3);
      break;
    case 1:
      s.type = ShapeType::Capsule;
      s.radius = uniform(rng, 0.0005, 0.002);
      s.half_length = uniform(rng, 0.05, 0.3);
      break;
    case 2: {  // needle: points along z with sub-millimetre jitter
      s.type = ShapeType::Convex;
      const double len = uniform(rng, 0.05, 0.3);
      s.vertex_count = 10;
      for (int i = 0; i < s.vertex_count; ++i)
        s.vertices[static_cast<std::size_t>(i)] =
            Vec3(uniform(rng, -5e-4, 5e-4), uniform(rng, -5e-4, 5e-4), (i % 2 == 0 ? -len : len) * uniform(rng, 0.8, 1.0));
      break;
    }
    default: {  // plate: points in a square, half a millimetre thick
      s.type = ShapeType::Convex;
      const double side = uniform(rng, 0.05, 0.2);
      s.vertex_count = 12;
      for (int i = 0; i < s.vertex_count; ++i)
        s.vertices[static_cast<std::size_t>(i)] =
            Vec3(uniform(rng, -side, side), uniform(rng, -side, side), uniform(rng, -2.5e-4, 2.5e-4));
      break;
    }
  }
  r.margin = uniform(rng, 0.0, 1.0) < 0.5 ? 0.0 : uniform(rng, 0.0, 0.002);
  finish(r);
  return r;
}

RefShape large_box(Rng& rng) {
  RefShape r;
  r.shape.type = ShapeType::Box;
  r.shape.half_extents = Vec3(uniform(rng, 0.2, 1.0), uniform(rng, 0.2, 1.0), uniform(rng, 0.005, 1.0));
  r.margin = uniform(rng, 0.0, 1.0) < 0.5 ? 0.0 : uniform(rng, 0.0, 0.005);
  finish(r);
  return r;
}

// Moves b (its orientation kept) so that its farthest point along -n sits at
// `gap` beyond a's farthest point along n. For gap >= 0 the inflated shapes are
// then exactly `gap` apart (the plane normal to n separates them and the two
// support points are that far apart).
void place_at_gap(const RefShape& a, RefShape& b, const Vec3& n, double gap) {
  b.pose.t = Vec3::Zero();
  const Vec3 pa = ref_support(a, n);
  const Vec3 pb = ref_support(b, -n);
  b.pose.t = pa - pb + gap * n;
}

// ---------------------------------------------------------------------------
// Checking one pair against the reference

struct Tally {
  long cases = 0;
  long asserted_hit = 0;
  long asserted_apart = 0;
  long in_band = 0;       // distance within (margins, margins + band]: either answer is right
  long ambiguous = 0;     // the reference could not decide
  long band_true = 0;     // in-band pairs answered "intersect" (default settings)
  long other_false_hits = 0;  // the other algorithm said "intersect" for a pair beyond the band
  long evals = 0;
  CollisionStats gjk, mpr;
};

void add(CollisionStats& dst, const CollisionStats& src) {
  dst.tests += src.tests;
  dst.bound_rejects += src.bound_rejects;
  dst.closed_form += src.closed_form;
  dst.ccd_calls += src.ccd_calls;
  dst.support_calls += src.support_calls;
  dst.iteration_caps += src.iteration_caps;
  dst.uncertified += src.uncertified;
}

void add(Tally& dst, const Tally& src) {
  dst.cases += src.cases;
  dst.asserted_hit += src.asserted_hit;
  dst.asserted_apart += src.asserted_apart;
  dst.in_band += src.in_band;
  dst.ambiguous += src.ambiguous;
  dst.band_true += src.band_true;
  dst.other_false_hits += src.other_false_hits;
  dst.evals += src.evals;
  add(dst.gjk, src.gjk);
  add(dst.mpr, src.mpr);
}

CcdSettings with_algorithm(CcdAlgorithm alg) {
  CcdSettings s;
  s.algorithm = alg;
  return s;
}

const char* algorithm_name(CcdAlgorithm alg) { return alg == CcdAlgorithm::Gjk ? "gjk" : "mpr"; }

// Checks shapes_intersect, both orders, against `expect` (1 intersect, 0
// apart, -1 in the band: no assertion). The default settings must meet the
// whole promise; the other libccd algorithm must never miss a collision, and
// its "intersect" answers beyond the band are counted (the measured reason
// for the default, docs/COLLISION.md).
void check_pair(const RefShape& a, const RefShape& b, int expect, Tally& t, const char* what) {
  const CcdAlgorithm chosen = CcdSettings{}.algorithm;
  for (CcdAlgorithm alg : {CcdAlgorithm::Gjk, CcdAlgorithm::Mpr}) {
    CollisionStats& st = alg == CcdAlgorithm::Gjk ? t.gjk : t.mpr;
    const CcdSettings settings = alg == chosen ? CcdSettings{} : with_algorithm(alg);
    const bool ab = shapes_intersect(a.placed(), b.placed(), settings, &st);
    const bool ba = shapes_intersect(b.placed(), a.placed(), settings, &st);
    if (expect < 0) {
      if (alg == chosen && ab) ++t.band_true;
      continue;
    }
    if (alg != chosen && expect == 0) {
      if (ab || ba) ++t.other_false_hits;
      continue;
    }
    if (ab != (expect == 1) || ba != (expect == 1)) {
      const double gap_hint = ref_dist(b, a.pose.apply(a.interior));
      FAIL_CHECK(std::string(what) << ": " << std::string(shape_type_name(a.shape.type)) << "-"
                                   << std::string(shape_type_name(b.shape.type)) << " ("
                                   << std::string(algorithm_name(alg)) << ") expected "
                                   << std::string(expect == 1 ? "intersect" : "apart") << ", got " << ab << "/" << ba
                                   << "; margins " << a.margin << " " << b.margin
                                   << ", distance of A's centre from B " << gap_hint);
    }
  }
}

void check_against_reference(const RefShape& a, const RefShape& b, Tally& t, const char* what) {
  ++t.cases;
  const double m = a.margin + b.margin;
  const double scale = reach(a, b);
  const Ref near = reference_decide(a, b, m, kSampleFloor * scale, &t.evals);
  if (near == Ref::Intersect) {
    ++t.asserted_hit;
    check_pair(a, b, 1, t, what);
    return;
  }
  const Ref far = reference_decide(a, b, m + kBand * scale, kSampleFloor * scale, &t.evals);
  if (far == Ref::Apart) {
    ++t.asserted_apart;
    check_pair(a, b, 0, t, what);
  } else if (near == Ref::Apart && far == Ref::Intersect) {
    ++t.in_band;
    check_pair(a, b, -1, t, what);
  } else {
    ++t.ambiguous;
  }
}

void report(const char* name, const Tally& t) {
  MESSAGE(std::string(name) << ": " << t.cases << " cases, asserted " << t.asserted_hit << " intersect / "
                            << t.asserted_apart << " apart, " << t.in_band << " in band (" << t.band_true
                            << " said intersect), " << t.ambiguous << " ambiguous ("
                            << 100.0 * static_cast<double>(t.ambiguous) / static_cast<double>(std::max(1L, t.cases))
                            << "%), reference evaluations " << t.evals << "; other algorithm's false hits "
                            << t.other_false_hits << "; gjk: ccd " << t.gjk.ccd_calls << " support "
                            << t.gjk.support_calls << " caps " << t.gjk.iteration_caps << " uncertified "
                            << t.gjk.uncertified << "; mpr: ccd " << t.mpr.ccd_calls << " support "
                            << t.mpr.support_calls << " caps " << t.mpr.iteration_caps << " uncertified "
                            << t.mpr.uncertified);
}

// Moves b, placed by place_at_gap(a, b, n, 0) so that the two touch, by
// depth along the direction from the touching point into a (towards a's
// interior point): the segment between them lies in a, so the moved b
// certainly overlaps a.
void push_into(const RefShape& a, RefShape& b, const Vec3& n, double depth) {
  const Vec3 touch = ref_support(a, n);
  b.pose.t += depth * (a.pose.apply(a.interior) - touch).normalized();
}

// Checks a pair constructed at a known gap (> 0: place_at_gap, exact; < 0:
// touching, then pushed in by |gap|), cross-checking the sampling reference
// where it is cheap.
void check_constructed(const RefShape& a, RefShape& b, const Vec3& n, double gap, Tally& t, const char* what) {
  const double scale = reach(a, b);
  place_at_gap(a, b, n, gap > 0.0 ? gap : 0.0);
  if (gap < 0.0) push_into(a, b, n, -gap);
  ++t.cases;
  if (gap > 0.0 && gap <= kBand * scale) {
    ++t.in_band;
    check_pair(a, b, -1, t, what);
    return;
  }
  const int expect = gap > 0.0 ? 0 : 1;
  ++(expect == 1 ? t.asserted_hit : t.asserted_apart);
  if (std::abs(gap) >= 1e-3 * scale) {
    const double m = a.margin + b.margin;
    const Ref r = reference_decide(a, b, expect == 1 ? m : m + kBand * scale, kSampleFloor * scale, &t.evals);
    CHECK_MESSAGE(r != (expect == 1 ? Ref::Apart : Ref::Intersect), "the two references disagree");
  }
  check_pair(a, b, expect, t, what);
}

constexpr std::array<double, 7> kRelativeGaps = {1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7, 1e-8};

}  // namespace

// ---------------------------------------------------------------------------

TEST_CASE("reference self-check: hull distances and cell radii") {
  Rng rng(handplan::test::sweep_seed(1));
  // A box as a convex hull must measure like the box.
  RefShape box;
  box.shape.type = ShapeType::Box;
  box.shape.half_extents = Vec3(0.03, 0.01, 0.02);
  RefShape hull;
  hull.shape.type = ShapeType::Convex;
  hull.shape.vertex_count = 8;
  for (int i = 0; i < 8; ++i)
    hull.shape.vertices[static_cast<std::size_t>(i)] =
        Vec3(i & 1 ? 0.03 : -0.03, i & 2 ? 0.01 : -0.01, i & 4 ? 0.02 : -0.02);
  finish(hull);
  for (int k = 0; k < 2000; ++k) {
    const Vec3 p(uniform(rng, -0.06, 0.06), uniform(rng, -0.06, 0.06), uniform(rng, -0.06, 0.06));
    REQUIRE(std::abs(ref_local_dist(box, p) - ref_local_dist(hull, p)) < 1e-12);
  }
  // Every point of a cell lies within cell_radius of its centre point.
  for (ShapeType type : kTypes) {
    const RefShape r = random_shape(rng, type);
    std::vector<Cell> cells = surface_cells(r);
    for (int level = 0; level < 3; ++level) {
      std::vector<Cell> next;
      for (const Cell& c : cells) split(c, next);
      cells.swap(next);
    }
    for (std::size_t i = 0; i < cells.size(); i += 7) {
      const Cell& c = cells[i];
      const Vec3 centre = cell_point(c);
      const double rad = cell_radius(c);
      for (int k = 0; k < 20; ++k) {
        Cell p = c;  // a degenerate cell at a random point of c
        if (c.kind == CellKind::Triangle) {
          double x = uniform(rng, 0, 1), y = uniform(rng, 0, 1);
          if (x + y > 1) {
            x = 1 - x;
            y = 1 - y;
          }
          p.a = p.b = p.c = c.a + x * (c.b - c.a) + y * (c.c - c.a);
        } else {
          p.u0 = p.u1 = uniform(rng, c.u0, c.u1);
          p.v0 = p.v1 = uniform(rng, c.v0, c.v1);
        }
        const Vec3 q = cell_point(p);
        CHECK((q - centre).norm() <= rad * (1 + 1e-12) + 1e-15);
        // ... and on the shape's surface.
        CHECK(ref_local_dist(r, q) <= 1e-12);
      }
    }
  }
}

TEST_CASE("random poses of every shape-type pair agree with the sampling reference") {
  // At least 10 per pair: the check below that each pair type saw both
  // answers needs a sample (with 3 some pairs see only one).
  const int per_pair = std::max(10, handplan::test::sweep_count(120));
  Rng rng(handplan::test::sweep_seed(1));
  Tally total;
  for (ShapeType ta : kTypes) {
    for (ShapeType tb : kTypes) {
      Tally t;
      for (int k = 0; k < per_pair; ++k) {
        RefShape a = random_shape(rng, ta);
        RefShape b = random_shape(rng, tb);
        a.pose = Pose{random_rotation(rng), Vec3(uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1))};
        b.pose.R = random_rotation(rng);
        const double span = reach(a, b);
        b.pose.t = a.pose.apply(a.interior) + random_unit(rng) * uniform(rng, 0.0, 1.25) * span - b.pose.R * b.interior;
        check_against_reference(a, b, t, "random pose");
      }
      // Each pair type saw both answers.
      CHECK(t.asserted_hit > per_pair / 20);
      CHECK(t.asserted_apart > per_pair / 20);
      add(total, t);
    }
  }
  report("random poses", total);
  CHECK(total.ambiguous * 100 <= total.cases);  // under 1%
  CHECK(total.gjk.iteration_caps == 0);
  CHECK(total.mpr.iteration_caps == 0);
}

TEST_CASE("near-touching pairs of every shape-type pair at constructed gaps") {
  const int per_pair = std::max(4, handplan::test::sweep_count(120) / 6);
  Rng rng(handplan::test::sweep_seed(1) + 101);
  Tally t;
  for (ShapeType ta : kTypes) {
    for (ShapeType tb : kTypes) {
      for (int k = 0; k < per_pair; ++k) {
        RefShape a = random_shape(rng, ta);
        RefShape b = random_shape(rng, tb);
        a.pose.R = random_rotation(rng);
        b.pose.R = random_rotation(rng);
        const Vec3 n = random_unit(rng);
        for (double rel : kRelativeGaps) {
          for (double sign : {-1.0, 1.0}) {
            check_constructed(a, b, n, sign * rel * reach(a, b), t, "near touching");
          }
        }
      }
    }
  }
  report("near touching", t);
  CHECK(t.ambiguous * 100 <= t.cases);
}

TEST_CASE("long thin shapes against large boxes") {
  const int per_kind = std::max(8, handplan::test::sweep_count(120) / 2);
  Rng rng(handplan::test::sweep_seed(1) + 202);
  Tally t;
  for (int kind = 0; kind < 4; ++kind) {
    for (int k = 0; k < per_kind; ++k) {
      RefShape box = large_box(rng);
      RefShape thin = thin_shape(rng, kind);
      box.pose.R = random_rotation(rng);
      // Contact near a face (a slightly tilted face normal) most of the time.
      const int axis = static_cast<int>(uniform(rng, 0.0, 3.0)) % 3;
      Vec3 n = box.pose.R.col(axis) * (uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0);
      if (uniform(rng, 0, 1) < 0.3) n = random_unit(rng);
      n = (n + random_unit(rng) * uniform(rng, 0.0, 0.05)).normalized();
      // The thin shape lies along the face (its local z across n; for the
      // plate, its normal z along n), tilted by a few degrees, or at random.
      const Vec3 tangent = n.unitOrthogonal();
      const Vec3 axis_dir = kind == 3 ? n : Vec3(Eigen::AngleAxisd(uniform(rng, 0, 2 * kPi), n) * tangent);
      Vec3 z = (axis_dir + random_unit(rng) * uniform(rng, 0.0, 0.06)).normalized();
      if (uniform(rng, 0, 1) < 0.2) z = random_unit(rng);
      const Mat3 align = Eigen::Quaterniond::FromTwoVectors(Vec3::UnitZ(), z).toRotationMatrix();
      thin.pose.R = Eigen::AngleAxisd(uniform(rng, 0, 2 * kPi), z).toRotationMatrix() * align;
      for (double rel : {1e-3, 1e-4, 1e-5, 1e-6, 1e-7}) {
        for (double sign : {-1.0, 1.0}) {
          check_constructed(box, thin, n, sign * rel * reach(thin, box), t, "thin vs large box");
        }
      }
      // And a free placement across the face region.
      place_at_gap(box, thin, n, uniform(rng, -3.0, 3.0) * (thin.shape.radius + 5e-4 + thin.margin + box.margin));
      thin.pose.t += tangent * uniform(rng, -0.05, 0.05);
      check_against_reference(thin, box, t, "thin vs large box (free)");
    }
  }
  report("thin vs large box", t);
  CHECK(t.ambiguous * 100 <= 2 * t.cases);
}

TEST_CASE("segment-segment distance matches a brute-force minimum") {
  Rng rng(handplan::test::sweep_seed(1) + 303);
  // Brute force: f(s) = dist(p(s), segment q) is convex in s; scan s densely,
  // then golden-section search around the best sample.
  auto brute = [](const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1) {
    auto f = [&](double s) { return ref_point_segment_dist(p0 + s * (p1 - p0), q0, q1); };
    const int n = 2000;
    int best = 0;
    for (int i = 1; i <= n; ++i)
      if (f(static_cast<double>(i) / n) < f(static_cast<double>(best) / n)) best = i;
    double lo = std::max(0.0, (best - 1.0) / n), hi = std::min(1.0, (best + 1.0) / n);
    const double g = (std::sqrt(5.0) - 1) / 2;
    for (int it = 0; it < 100; ++it) {
      const double x1 = hi - g * (hi - lo), x2 = lo + g * (hi - lo);
      if (f(x1) < f(x2)) hi = x2; else lo = x1;
    }
    return std::min({f(0.5 * (lo + hi)), f(0.0), f(1.0)});
  };
  auto check = [&](const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, const char* what) {
    const double got = std::sqrt(segment_segment_distance_sq(p0, p1, q0, q1));
    const double want = brute(p0, p1, q0, q1);
    const double scale = std::max({(p1 - p0).norm(), (q1 - q0).norm(), 1e-3});
    CHECK_MESSAGE(std::abs(got - want) <= 1e-9 * scale, what << ": " << got << " vs " << want);
    // Symmetric in the segments and in their directions.
    CHECK(std::abs(std::sqrt(segment_segment_distance_sq(q1, q0, p1, p0)) - got) <= 1e-12 * scale);
  };
  const int n = handplan::test::sweep_count(120) * 4;
  for (int k = 0; k < n; ++k) {
    auto pt = [&] { return Vec3(uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1), uniform(rng, -0.1, 0.1)); };
    const Vec3 p0 = pt(), p1 = pt(), q0 = pt(), q1 = pt();
    check(p0, p1, q0, q1, "random");
    // Parallel and anti-parallel, offset sideways and along the line.
    const Vec3 d = p1 - p0;
    const Vec3 side = d.unitOrthogonal() * uniform(rng, 0.0, 0.05);
    const double shift = uniform(rng, -1.5, 1.5), len = uniform(rng, -1.2, 1.2);
    check(p0, p1, p0 + side + shift * d, p0 + side + (shift + len) * d, "parallel");
    check(p0, p1, p0 + shift * d, p0 + (shift + len) * d, "collinear");
    // Nearly parallel.
    const Vec3 tilt = d.unitOrthogonal().cross(d).normalized() * d.norm() * uniform(rng, -1e-9, 1e-9);
    check(p0, p1, p0 + side + shift * d, p0 + side + (shift + len) * d + tilt, "nearly parallel");
    // Degenerate: a point against a segment, a point against a point.
    check(p0, p0, q0, q1, "point-segment");
    check(p0, p1, q0, q0, "segment-point");
    check(p0, p0, q0, q0, "point-point");
    // Crossing segments are at distance zero.
    const Vec3 mid = p0 + uniform(rng, 0, 1) * d, other = random_unit(rng) * 0.05;
    CHECK(segment_segment_distance_sq(p0, p1, mid - other, mid + other) <= 1e-26);
  }
}

TEST_CASE("the iteration cap counts as a collision and ends every libccd loop") {
  Rng rng(handplan::test::sweep_seed(1) + 404);
  // Two crossed rods 0.5 mm apart along z, inside each other's bounding
  // spheres, their centre line no separating axis: neither GJK nor MPR can
  // answer with one support point.
  Shape rod;
  rod.type = ShapeType::Box;
  rod.half_extents = Vec3(0.05, 0.005, 0.005);
  const Mat3 quarter = axis_angle(Vec3::UnitZ(), kPi / 2);
  const PlacedShape a{&rod, Pose{}, 0.0};
  const PlacedShape b{&rod, Pose{quarter, Vec3(0.04, 0.0, 0.0105)}, 0.0};
  const PlacedShape c{&rod, Pose{quarter, Vec3(0.04, 0.0, 0.0095)}, 0.0};
  for (CcdAlgorithm alg : {CcdAlgorithm::Gjk, CcdAlgorithm::Mpr}) {
    CcdSettings normal = with_algorithm(alg);
    CollisionStats s0;
    CHECK_FALSE(shapes_intersect(a, b, normal, &s0));
    CHECK(shapes_intersect(a, c, normal, &s0));
    CHECK(s0.iteration_caps == 0);
    CHECK(s0.ccd_calls == 2);
    CcdSettings tiny = normal;
    tiny.max_support_calls = 1;
    CollisionStats s1;
    CHECK(shapes_intersect(a, b, tiny, &s1));  // capped: conservative answer
    CHECK(s1.iteration_caps == 1);
    CHECK(s1.support_calls == 1);
  }
  // Every budget from 1 up, on random pairs of every type: each call ends, the
  // support count stays within the budget, and a capped call says "intersect".
  for (ShapeType ta : kTypes) {
    for (ShapeType tb : kTypes) {
      for (int k = 0; k < 10; ++k) {
        RefShape ra = random_shape(rng, ta);
        RefShape rb = random_shape(rng, tb);
        rb.pose.R = random_rotation(rng);
        rb.pose.t = random_unit(rng) * uniform(rng, 0.0, 1.0) * reach(ra, rb);
        for (CcdAlgorithm alg : {CcdAlgorithm::Gjk, CcdAlgorithm::Mpr}) {
          for (int budget = 1; budget <= 12; ++budget) {
            CcdSettings settings = with_algorithm(alg);
            settings.max_support_calls = budget;
            CollisionStats st;
            const bool hit = shapes_intersect(ra.placed(), rb.placed(), settings, &st);
            CHECK(st.support_calls <= static_cast<std::uint64_t>(budget));
            if (st.iteration_caps > 0) CHECK(hit);
          }
        }
      }
    }
  }
}

TEST_CASE("zero heap allocations over a batch of every pair type") {
  REQUIRE(handplan::test::allocation_counting_available());
  Rng rng(handplan::test::sweep_seed(1) + 505);
  std::vector<RefShape> as, bs;
  for (ShapeType ta : kTypes) {
    for (ShapeType tb : kTypes) {
      for (int k = 0; k < 8; ++k) {
        RefShape a = random_shape(rng, ta);
        RefShape b = random_shape(rng, tb);
        b.pose.R = random_rotation(rng);
        b.pose.t = random_unit(rng) * uniform(rng, 0.0, 1.05) * reach(a, b);
        as.push_back(a);
        bs.push_back(b);
      }
    }
  }
  std::vector<PlacedShape> pa, pb;
  for (std::size_t i = 0; i < as.size(); ++i) {
    pa.push_back(as[i].placed());
    pb.push_back(bs[i].placed());
  }
  const CcdSettings gjk = with_algorithm(CcdAlgorithm::Gjk), mpr = with_algorithm(CcdAlgorithm::Mpr);
  CollisionStats stats;
  int hits = 0;
  long allocations = 0;
  {
    handplan::test::CountAllocations counter;
    for (std::size_t i = 0; i < pa.size(); ++i) {
      hits += shapes_intersect(pa[i], pb[i], &stats) ? 1 : 0;
      hits += shapes_intersect(pa[i], pb[i], gjk, &stats) ? 1 : 0;
      hits += shapes_intersect(pb[i], pa[i], mpr, &stats) ? 1 : 0;
      (void)bounding_sphere(*pa[i].shape);
      (void)segment_segment_distance_sq(pa[i].pose.t, pb[i].pose.t, pa[i].pose.t + Vec3::UnitX(), pb[i].pose.t);
    }
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(hits > 0);
  CHECK(stats.ccd_calls > 0);  // libccd's paths were taken
  CHECK(stats.closed_form > 0);
}

TEST_CASE("bounding spheres hold their shapes and reject far pairs") {
  Rng rng(handplan::test::sweep_seed(1) + 606);
  for (ShapeType type : kTypes) {
    for (int k = 0; k < 50; ++k) {
      RefShape r = random_shape(rng, type);
      r.margin = 0.0;
      const BoundingSphere bs = bounding_sphere(r.shape);
      for (int j = 0; j < 50; ++j) CHECK((ref_support(r, random_unit(rng)) - bs.center).norm() <= bs.radius * (1 + 1e-12));
      // A copy just beyond the two spheres (margins included) is rejected
      // without a narrow test.
      RefShape far = r;
      far.margin = 0.002;
      r.margin = 0.001;
      const Vec3 dir = random_unit(rng);
      far.pose.t = dir * (2 * bs.radius + 0.003 + 1e-9);
      CollisionStats st;
      CHECK_FALSE(shapes_intersect(r.placed(), far.placed(), &st));
      CHECK(st.bound_rejects == 1);
      CHECK(st.tests == 1);
      CHECK(st.ccd_calls == 0);
    }
  }
}

TEST_CASE("inner balls lie inside their shapes and prove contact without libccd") {
  Rng rng(handplan::test::sweep_seed(1) + 707);
  const int count = handplan::test::sweep_count(40);
  for (ShapeType type : kTypes) {
    for (int k = 0; k < count; ++k) {
      RefShape r = random_shape(rng, type);
      finalize_shape(r.shape);
      const BoundingSphere in = inner_ball(r.shape);
      CAPTURE(static_cast<int>(type));
      REQUIRE(in.radius > 0.0);  // random_shape's shapes are solid
      // Every point of the ball is inside the solid (the reference's exact distance).
      CHECK(ref_local_dist(r, in.center) == 0.0);
      for (int j = 0; j < 100; ++j) CHECK(ref_local_dist(r, in.center + in.radius * random_unit(rng)) == 0.0);
      // Not much smaller than the largest ball about that centre.
      double largest = 0.0;
      const Shape& sh = r.shape;
      switch (type) {
        case ShapeType::Sphere: largest = sh.radius; break;
        case ShapeType::Capsule: largest = sh.radius; break;
        case ShapeType::Cylinder: largest = std::min(sh.radius, sh.half_length); break;
        case ShapeType::Box: largest = sh.half_extents.minCoeff(); break;
        case ShapeType::Convex:
          largest = 1e300;
          for (const Facet& f : r.facets) largest = std::min(largest, f.offset - f.normal.dot(in.center));
          break;
      }
      CHECK(in.radius <= largest);
      CHECK(in.radius >= largest - 1e-8 * bounding_sphere(sh).radius);
      // Two copies whose inner balls (with the margins) just meet: contact,
      // proven before libccd, where libccd is the narrow phase.
      RefShape other = random_shape(rng, ShapeType::Convex);
      finalize_shape(other.shape);
      const BoundingSphere io = inner_ball(other.shape);
      const Vec3 dir = random_unit(rng);
      const double d = 0.999 * (in.radius + io.radius + r.margin + other.margin);
      other.pose.R = Mat3::Identity();
      other.pose.t = r.pose.apply(in.center) + dir * d - io.center;
      CollisionStats st;
      CHECK(shapes_intersect(r.placed(), other.placed(), &st));
      if (pair_needs_ccd(type, ShapeType::Convex)) {
        CHECK(st.inner_accepts == 1);
        CHECK(st.ccd_calls == 0);
      }
    }
  }
  // A flat hull has no inner ball, so no proof by it.
  Shape flat;
  flat.type = ShapeType::Convex;
  flat.vertex_count = 4;
  flat.vertices[0] = Vec3(0, 0, 0);
  flat.vertices[1] = Vec3(0.01, 0, 0);
  flat.vertices[2] = Vec3(0, 0.01, 0);
  flat.vertices[3] = Vec3(0.01, 0.01, 0);
  finalize_shape(flat);
  CHECK(inner_ball(flat).radius == 0.0);
}

TEST_CASE("closed forms: margins, touching counts, the shape's local pose is not applied again") {
  Shape s1, s2, cap;
  s1.type = s2.type = ShapeType::Sphere;
  s1.radius = 0.5;
  s2.radius = 0.25;
  cap.type = ShapeType::Capsule;
  cap.radius = 0.125;
  cap.half_length = 1.0;
  // Touching exactly (binary fractions: no rounding).
  CHECK(shapes_intersect({&s1, Pose{}, 0.0}, {&s2, Pose{Mat3::Identity(), Vec3(0.75, 0, 0)}, 0.0}));
  CHECK(shapes_intersect({&s1, Pose{}, 0.125}, {&s2, Pose{Mat3::Identity(), Vec3(0.875, 0, 0)}, 0.0}));
  CHECK(shapes_intersect({&s1, Pose{}, 0.0625}, {&s2, Pose{Mat3::Identity(), Vec3(0.875, 0, 0)}, 0.0625}));
  CHECK_FALSE(shapes_intersect({&s1, Pose{}, 0.0625}, {&s2, Pose{Mat3::Identity(), Vec3(0.875 + 1e-12, 0, 0)}, 0.0625}));
  // Parallel capsules side by side, touching / just apart.
  CHECK(shapes_intersect({&cap, Pose{}, 0.0}, {&cap, Pose{Mat3::Identity(), Vec3(0.25, 0, 0.5)}, 0.0}));
  CHECK_FALSE(shapes_intersect({&cap, Pose{}, 0.0}, {&cap, Pose{Mat3::Identity(), Vec3(0.25 + 1e-12, 0, 0.5)}, 0.0}));
  // Sphere against capsule end cap.
  CHECK(shapes_intersect({&s2, Pose{Mat3::Identity(), Vec3(0, 0, 1.375)}, 0.0}, {&cap, Pose{}, 0.0}));
  CHECK_FALSE(shapes_intersect({&s2, Pose{Mat3::Identity(), Vec3(0, 0, 1.375 + 1e-12)}, 0.0}, {&cap, Pose{}, 0.0}));
  // shape.local places the shape in its parent; PlacedShape::pose already
  // includes it, so a far-off local must change nothing.
  Shape moved = s1;
  moved.local.t = Vec3(10, 10, 10);
  CHECK(shapes_intersect({&moved, Pose{}, 0.0}, {&s2, Pose{Mat3::Identity(), Vec3(0.7, 0, 0)}, 0.0}));
  // Null and empty shapes intersect nothing.
  Shape empty;
  empty.type = ShapeType::Convex;
  CHECK_FALSE(shapes_intersect({&empty, Pose{}, 1.0}, {&s1, Pose{}, 0.0}));
  CHECK_FALSE(shapes_intersect({nullptr, Pose{}, 1.0}, {&s1, Pose{}, 0.0}));
}

TEST_CASE("a hull's support height is the largest vertex dot product, finalized or not, bit for bit") {
  // support_height reads a finalized hull's coordinate arrays two vertices at
  // a time (SSE2 / NEON where built) and an unfinalized one's `vertices`; both
  // must give the brute-force maximum of the dot products, evaluated the same
  // way, for every vertex count (odd and even, 1 to kMaxHullVertices).
  const int cases = handplan::test::sweep_count(2000);
  Rng rng(handplan::test::sweep_seed(1) + 303);
  int simd_counts = 0;
  for (int c = 0; c < cases; ++c) {
    CAPTURE(c);
    Shape hull;
    hull.type = ShapeType::Convex;
    hull.vertex_count = 1 + c % kMaxHullVertices;
    for (int i = 0; i < hull.vertex_count; ++i) {
      hull.vertices[static_cast<std::size_t>(i)] = Vec3(uniform(rng, -0.03, 0.03), uniform(rng, -0.03, 0.03), uniform(rng, -0.03, 0.03));
    }
    Shape raw = hull;  // never finalized: soa_count 0
    finalize_shape(hull);
    REQUIRE(hull.soa_count == hull.vertex_count);
    PlacedShape a{&hull, Pose{}, 0.0};
    a.pose.R = random_rotation(rng);
    a.pose.t = Vec3(uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0), uniform(rng, -1.0, 1.0));
    a.margin = uniform(rng, 0.0, 0.005);
    PlacedShape b = a;
    b.shape = &raw;
    const Vec3 u = random_unit(rng);
    const Vec3 local = a.pose.R.transpose() * u;
    double best = -1e300;
    for (int i = 0; i < hull.vertex_count; ++i) {
      const Vec3& v = hull.vertices[static_cast<std::size_t>(i)];
      const double d = v.x() * local.x() + v.y() * local.y() + v.z() * local.z();
      best = d > best ? d : best;
    }
    const double expected = best + a.pose.t.dot(u) + a.margin;
    CHECK(support_height(a, u) == expected);
    CHECK(support_height(b, u) == expected);
    simd_counts += hull.vertex_count >= 3 ? 1 : 0;
  }
  CHECK(simd_counts > 0);
}
