// CollisionWorld's batched check: many configurations at once, lanes side by
// side (docs/COLLISION.md, "Batched checks").
//
// Stages, each over all lanes before the next, in config_free's order so that
// a lane's first contact is the same: forward kinematics (BatchKinematics),
// every bound capsule's ends and world box, then the scene pairs, the arm's
// self pairs and the hand's (the pairs that can meet within the joint
// ranges). For every pair, SIMD tests over the lanes prove "apart" with
// config_free's bounds (world boxes, the obstacle's own box, spheres, the
// capsules' segments); each lane left goes to the exact narrow phase, the
// same one config_free runs, on its own poses.
#include <cmath>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"

namespace handplan {
namespace {

using simd::Lanes;
using simd::Mask;
using simd::splat;
constexpr int W = simd::kWidth;

Lanes ld(const LaneRow& row, int g) noexcept { return simd::load(&row[static_cast<std::size_t>(g)]); }

struct V3 {
  Lanes x, y, z;
};
V3 operator-(const V3& a, const V3& b) noexcept { return {a.x - b.x, a.y - b.y, a.z - b.z}; }
V3 operator+(const V3& a, const V3& b) noexcept { return {a.x + b.x, a.y + b.y, a.z + b.z}; }
V3 operator*(Lanes s, const V3& a) noexcept { return {s * a.x, s * a.y, s * a.z}; }
Lanes dot(const V3& a, const V3& b) noexcept { return (a.x * b.x + a.y * b.y) + a.z * b.z; }
V3 splat3(const Vec3& v) noexcept { return {splat(v.x()), splat(v.y()), splat(v.z())}; }

Lanes clamp01(Lanes t) noexcept { return simd::min(simd::max(t, splat(0.0)), splat(1.0)); }

// Squared distance from x to the segment [p0, p1], lane by lane (collision.cpp's formula).
Lanes point_segment_sq(const V3& x, const V3& p0, const V3& p1) noexcept {
  const V3 d = p1 - p0;
  const Lanes len_sq = dot(d, d);
  const Mask long_enough = len_sq > splat(0.0);
  const Lanes t = simd::select(long_enough, clamp01(dot(x - p0, d) / simd::select(long_enough, len_sq, splat(1.0))),
                               splat(0.0));
  const V3 e = (p0 + t * d) - x;
  return dot(e, e);
}

// Squared distance between the segments [p0, p1] and [q0, q1], lane by lane
// (segment_segment_distance_sq's candidates: four endpoint distances and the
// clamped interior critical point).
Lanes segment_segment_sq(const V3& p0, const V3& p1, const V3& q0, const V3& q1) noexcept {
  Lanes best = point_segment_sq(p0, q0, q1);
  best = simd::min(best, point_segment_sq(p1, q0, q1));
  best = simd::min(best, point_segment_sq(q0, p0, p1));
  best = simd::min(best, point_segment_sq(q1, p0, p1));
  const V3 d1 = p1 - p0;
  const V3 d2 = q1 - q0;
  const V3 r = p0 - q0;
  const Lanes a = dot(d1, d1), e = dot(d2, d2), b = dot(d1, d2), c = dot(d1, r), f = dot(d2, r);
  const Lanes denom = a * e - b * b;
  const Mask interior = denom > splat(0.0);
  const Lanes safe = simd::select(interior, denom, splat(1.0));
  const Lanes s = clamp01((b * f - c * e) / safe);
  const Lanes t = clamp01((a * f - b * c) / safe);
  const V3 gap = (p0 + s * d1) - (q0 + t * d2);
  return simd::select(interior, simd::min(best, dot(gap, gap)), best);
}

// The lanes in which the lines through [p0, p1] and [q0, q1] are farther
// apart than `dist` (collision_world.cpp's lines_apart: their distance
// |r.n| / |n|, n = d1 x d2, bounds the segments' from below; only for lines
// at more than ~1e-3 rad, so that n's rounding stays ~1e-13 of |n|).
Mask lines_apart(const V3& p0, const V3& p1, const V3& q0, const V3& q1, double dist) noexcept {
  const V3 d1 = p1 - p0;
  const V3 d2 = q1 - q0;
  const V3 n{d1.y * d2.z - d1.z * d2.y, d1.z * d2.x - d1.x * d2.z, d1.x * d2.y - d1.y * d2.x};
  const Lanes nn = dot(n, n);
  const Mask crossing = nn > (splat(1e-6) * dot(d1, d1)) * dot(d2, d2);
  const Lanes rn = dot(p0 - q0, n);
  return crossing & ((rn * rn) > (splat(dist * dist) * nn));
}

// A shape's world pose over one SIMD group of lanes.
struct GroupPose {
  Lanes r[9];  // row by row
  Lanes t[3];
};

GroupPose constant_pose(const Pose& p) noexcept {
  GroupPose g;
  for (int k = 0; k < 9; ++k) g.r[k] = splat(p.R(k / 3, k % 3));
  for (int k = 0; k < 3; ++k) g.t[k] = splat(p.t[k]);
  return g;
}

// frame * local for the group's lanes (frame from its lane rows).
GroupPose lane_pose(const PoseLanes& frame, int g, const Pose& local, bool local_identity) noexcept {
  GroupPose f;
  for (int k = 0; k < 9; ++k) f.r[k] = ld(frame.m[static_cast<std::size_t>(k)], g);
  for (int k = 0; k < 3; ++k) f.t[k] = ld(frame.m[static_cast<std::size_t>(9 + k)], g);
  if (local_identity) return f;
  GroupPose out;
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      out.r[3 * i + j] = (f.r[3 * i] * splat(local.R(0, j)) + f.r[3 * i + 1] * splat(local.R(1, j))) +
                         f.r[3 * i + 2] * splat(local.R(2, j));
    }
    out.t[i] = ((f.r[3 * i] * splat(local.t[0]) + f.r[3 * i + 1] * splat(local.t[1])) + f.r[3 * i + 2] * splat(local.t[2])) +
               f.t[i];
  }
  return out;
}

// The largest x.d over the shape's core (its own frame; d per lane, not unit):
// detail::core_support's point, dotted with d, for each lane.
Lanes core_height(const Shape& s, const V3& d) noexcept {
  switch (s.type) {
    case ShapeType::Sphere: return splat(0.0);
    case ShapeType::Capsule: return simd::abs(d.z) * splat(s.half_length);
    case ShapeType::Cylinder:
      return simd::abs(d.z) * splat(s.half_length) + splat(s.radius) * simd::sqrt(d.x * d.x + d.y * d.y);
    case ShapeType::Box:
      return (simd::abs(d.x) * splat(s.half_extents.x()) + simd::abs(d.y) * splat(s.half_extents.y())) +
             simd::abs(d.z) * splat(s.half_extents.z());
    case ShapeType::Convex: {
      const int n = s.vertex_count < kMaxHullVertices ? s.vertex_count : kMaxHullVertices;
      if (s.soa_count == s.vertex_count) {
        const double* x = s.soa_x.data();
        const double* y = s.soa_y.data();
        const double* z = s.soa_z.data();
        Lanes h = (splat(x[0]) * d.x + splat(y[0]) * d.y) + splat(z[0]) * d.z;
        for (int i = 1; i < n; ++i) h = simd::max(h, (splat(x[i]) * d.x + splat(y[i]) * d.y) + splat(z[i]) * d.z);
        return h;
      }
      const Vec3* v = s.vertices.data();
      Lanes h = (splat(v[0].x()) * d.x + splat(v[0].y()) * d.y) + splat(v[0].z()) * d.z;
      for (int i = 1; i < n; ++i) h = simd::max(h, (splat(v[i].x()) * d.x + splat(v[i].y()) * d.y) + splat(v[i].z()) * d.z);
      return h;
    }
  }
  return splat(0.0);
}

// The support height of the placed, inflated shape along the unit world
// direction u, per lane (collision.cpp's support_height).
Lanes support_lanes(const Shape& s, const GroupPose& p, const V3& u, double margin) noexcept {
  const V3 d{(p.r[0] * u.x + p.r[3] * u.y) + p.r[6] * u.z, (p.r[1] * u.x + p.r[4] * u.y) + p.r[7] * u.z,
             (p.r[2] * u.x + p.r[5] * u.y) + p.r[8] * u.z};
  const double core_radius = s.type == ShapeType::Sphere || s.type == ShapeType::Capsule ? s.radius : 0.0;
  return (core_height(s, d) + dot(V3{p.t[0], p.t[1], p.t[2]}, u)) + splat(core_radius + margin);
}

// Lanes in which u (unit, from a towards b) separates the inflated shapes by
// more than `band_reach` (separated_along's test).
Mask separated_lanes(const Shape& sa, const GroupPose& pa, double ma, const Shape& sb, const GroupPose& pb, double mb,
                     const V3& u, double band_reach) noexcept {
  const V3 minus_u{splat(0.0) - u.x, splat(0.0) - u.y, splat(0.0) - u.z};
  const Lanes gap = splat(0.0) - (support_lanes(sa, pa, u, ma) + support_lanes(sb, pb, minus_u, mb));
  return gap > splat(band_reach);
}

V3 apply(const GroupPose& p, const Vec3& x) noexcept {
  return {((p.r[0] * splat(x.x()) + p.r[1] * splat(x.y())) + p.r[2] * splat(x.z())) + p.t[0],
          ((p.r[3] * splat(x.x()) + p.r[4] * splat(x.y())) + p.r[5] * splat(x.z())) + p.t[1],
          ((p.r[6] * splat(x.x()) + p.r[7] * splat(x.y())) + p.r[8] * splat(x.z())) + p.t[2]};
}

// Marks the lanes in `hits` as colliding with `contact` and closes them (in
// LeadLane mode every lane but lane 0); true when the batch is decided (any
// collision is enough, lane 0 collides, or no lane is left open).
bool record_hits(std::uint32_t hits, Contact contact, BatchMode mode, std::uint32_t& open, BatchResult& out) noexcept {
  if (hits == 0) return false;
  out.colliding |= hits;
  open &= ~hits;
  if (mode == BatchMode::LeadLane) open &= 1u;
  const bool lead_hit = (hits & 1u) != 0u;
  while (hits != 0) {
    const int l = __builtin_ctz(hits);
    hits &= hits - 1;
    out.contact[static_cast<std::size_t>(l)] = contact;
  }
  return mode == BatchMode::AnyCollision || (mode == BatchMode::LeadLane && lead_hit) || open == 0;
}

}  // namespace

Status CollisionWorld::bind_batch() noexcept {
  const Status st = batch_kin_.bind(*robot_);
  if (st != Status::Ok) return st;
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const RobotShape& rs = robot_->shapes[i];
    const Pose& post = batch_kin_.post(rs.frame);
    batch_local_[i] = post * rs.shape.local;
    batch_local_identity_[i] = batch_local_[i].R == Mat3::Identity() && batch_local_[i].t == Vec3::Zero();
    batch_p0_[i] = post.apply(rs.bound_p0);
    batch_p1_[i] = post.apply(rs.bound_p1);
  }
  // The cull frames: a frame with shapes at or below it that is a root or
  // the head of a branch (a child of a frame with two or more such
  // children). Testing the frames inside a chain as well, or the branch
  // points, costs more than it culls (docs/PERFORMANCE.md).
  std::array<bool, kMaxFrames> has_shapes{};
  for (int a = 0; a < robot_->shape_count; ++a) {
    for (int f = robot_->shapes[static_cast<std::size_t>(a)].frame; f >= 0; f = robot_->frames[static_cast<std::size_t>(f)].parent) {
      has_shapes[static_cast<std::size_t>(f)] = true;
    }
  }
  std::array<int, kMaxFrames> branches{};
  for (int f = 0; f < robot_->frame_count; ++f) {
    const int parent = robot_->frames[static_cast<std::size_t>(f)].parent;
    if (parent >= 0 && has_shapes[static_cast<std::size_t>(f)]) ++branches[static_cast<std::size_t>(parent)];
  }
  cull_count_ = 0;
  for (int f = 0; f < robot_->frame_count; ++f) {
    const auto fi = static_cast<std::size_t>(f);
    const int parent = robot_->frames[fi].parent;
    const int above = parent < 0 ? -1 : cull_of_[static_cast<std::size_t>(parent)];
    const bool cull = has_shapes[fi] && (parent < 0 || branches[static_cast<std::size_t>(parent)] >= 2);
    if (cull) {
      cull_parent_[static_cast<std::size_t>(cull_count_)] = static_cast<std::int8_t>(above);
      cull_of_[fi] = static_cast<std::int8_t>(cull_count_++);
    } else {
      cull_of_[fi] = static_cast<std::int8_t>(above);
    }
  }
  return Status::Ok;
}

void CollisionWorld::place_lanes(int lanes) noexcept {
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const PoseLanes& f = frame_lanes_[static_cast<std::size_t>(robot_->shapes[i].frame)];
    CapsuleLanes& cap = capsule_lanes_[i];
    const Lanes radius = splat(robot_->shapes[i].bound_radius);
    const Vec3& p0 = batch_p0_[i];
    const Vec3& p1 = batch_p1_[i];
    for (int g = 0; g < lanes; g += W) {
      for (int k = 0; k < 3; ++k) {
        const auto row = static_cast<std::size_t>(3 * k);
        const Lanes r0 = ld(f.m[row], g), r1 = ld(f.m[row + 1], g), r2 = ld(f.m[row + 2], g);
        const Lanes t = ld(f.m[static_cast<std::size_t>(9 + k)], g);
        const Lanes w0 = ((r0 * splat(p0.x()) + r1 * splat(p0.y())) + r2 * splat(p0.z())) + t;
        const Lanes w1 = ((r0 * splat(p1.x()) + r1 * splat(p1.y())) + r2 * splat(p1.z())) + t;
        const auto col = static_cast<std::size_t>(g);
        simd::store(&cap.m[static_cast<std::size_t>(k)][col], w0);
        simd::store(&cap.m[static_cast<std::size_t>(3 + k)][col], w1);
        simd::store(&cap.m[static_cast<std::size_t>(6 + k)][col], simd::min(w0, w1) - radius);
        simd::store(&cap.m[static_cast<std::size_t>(9 + k)][col], simd::max(w0, w1) + radius);
      }
    }
  }
}

PlacedShape CollisionWorld::placed_lane(int shape, int lane, double margin) const noexcept {
  const auto i = static_cast<std::size_t>(shape);
  const RobotShape& rs = robot_->shapes[i];
  const Pose frame = frame_lanes_[static_cast<std::size_t>(rs.frame)].lane(lane);
  return PlacedShape{&rs.shape, batch_local_identity_[i] ? frame : frame * batch_local_[i], margin};
}

// The lanes of `lanes` in which the unit world direction u (from a towards b)
// proves the pair apart (separated_along's test, all lanes at once).
std::uint32_t CollisionWorld::axis_proves_apart(const NarrowPair& p, std::uint32_t lanes, const Vec3& u) const noexcept {
  std::uint32_t proven = 0;
  const V3 unit = splat3(u);
  for (int g = 0; g < kBatchLanes; g += W) {
    const std::uint32_t group = (lanes >> g) & simd::kAllLanes;
    if (group == 0) continue;
    const GroupPose pa = lane_pose(*p.frame_a, g, batch_local_[p.ia], batch_local_identity_[p.ia]);
    const GroupPose pb = p.scene ? constant_pose(p.sb->local)
                                 : lane_pose(*p.frame_b, g, batch_local_[p.ib], batch_local_identity_[p.ib]);
    proven |= (simd::bits(separated_lanes(*p.sa, pa, p.ma, *p.sb, pb, 0.0, unit, p.band_reach)) & group) << g;
  }
  return proven;
}

std::uint32_t CollisionWorld::narrow_lanes(int a, int b, bool scene, std::uint32_t candidates, AxisHint* hint,
                                           BatchMode mode) noexcept {
  NarrowPair p;
  p.ia = static_cast<std::size_t>(a);
  p.ib = static_cast<std::size_t>(b);
  p.scene = scene;
  const RobotShape& ra = robot_->shapes[p.ia];
  p.sa = &ra.shape;
  p.ma = scene ? robot_->scene_padding : robot_->self_padding;
  p.sb = scene ? &scene_->obstacles[p.ib].shape : &robot_->shapes[p.ib].shape;
  p.frame_a = &frame_lanes_[static_cast<std::size_t>(ra.frame)];
  p.frame_b = scene ? nullptr : &frame_lanes_[static_cast<std::size_t>(robot_->shapes[p.ib].frame)];
  p.band_reach = 1e-6 * (bounding_sphere(*p.sa).radius + bounding_sphere(*p.sb).radius + p.ma);
  const bool axes = fast_paths && pair_needs_ccd(p.sa->type, p.sb->type);
  if (axes) {
    // The separating-axis proofs first, all lanes at once: the pair's last
    // separating direction, then each lane's line of centres (narrow_intersect's order).
    const Vec3 hint_dir(static_cast<double>(hint->x), static_cast<double>(hint->y), static_cast<double>(hint->z));
    const double hint_norm = hint_dir.norm();
    std::uint32_t proven = 0;
    if (hint_norm > 0.0 && std::isfinite(hint_norm)) proven = axis_proves_apart(p, candidates, hint_dir / hint_norm);
    const BoundingSphere& ba = robot_bounds_[p.ia];
    const BoundingSphere& bb = scene ? obstacle_bounds_[p.ib] : robot_bounds_[p.ib];
    bool hint_set = false;
    for (int g = 0; g < kBatchLanes; g += W) {
      const std::uint32_t group = ((candidates & ~proven) >> g) & simd::kAllLanes;
      if (group == 0) continue;
      const GroupPose pa = lane_pose(*p.frame_a, g, batch_local_[p.ia], batch_local_identity_[p.ia]);
      const GroupPose pb = scene ? constant_pose(p.sb->local)
                                 : lane_pose(*p.frame_b, g, batch_local_[p.ib], batch_local_identity_[p.ib]);
      const V3 d = (scene ? splat3(bb.center) : apply(pb, bb.center)) - apply(pa, ba.center);
      const Lanes n = simd::sqrt(dot(d, d));
      const Mask usable = n > splat(0.0);
      const Lanes inv = splat(1.0) / simd::select(usable, n, splat(1.0));
      const std::uint32_t c =
          simd::bits(separated_lanes(*p.sa, pa, p.ma, *p.sb, pb, 0.0, inv * d, p.band_reach) & usable) & group;
      if (c != 0 && !hint_set) {
        // The first lane the centres separate gives the pair's new hint.
        const int l = __builtin_ctz(c);
        double dx[W], dy[W], dz[W], nn[W];
        simd::store(dx, d.x);
        simd::store(dy, d.y);
        simd::store(dz, d.z);
        simd::store(nn, n);
        *hint = AxisHint{static_cast<float>(dx[l] / nn[l]), static_cast<float>(dy[l] / nn[l]),
                         static_cast<float>(dz[l] / nn[l])};
        hint_set = true;
      }
      proven |= c << g;
    }
    stats.axis_rejects += static_cast<std::uint64_t>(__builtin_popcount(proven));
    candidates &= ~proven;
  }
  // The rest: the exact narrow phase, lane by lane, in order. A separating
  // direction it finds is tried on the lanes still waiting first.
  std::uint32_t hits = 0;
  while (candidates != 0) {
    const int l = __builtin_ctz(candidates);
    candidates &= candidates - 1;
    const PlacedShape pa = placed_lane(a, l, p.ma);
    const PlacedShape pb = scene ? PlacedShape{p.sb, p.sb->local, 0.0} : placed_lane(b, l, 0.0);
    bool hit = false;
    if (!axes) {
      hit = shapes_intersect(pa, pb, &stats);
    } else {
      Vec3 axis = Vec3::Zero();
      hit = shapes_intersect(pa, pb, CcdSettings{}, &stats, &axis);
      if (!hit && axis.squaredNorm() > 0.0) {
        const Vec3 u = axis.normalized();
        *hint = AxisHint{static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())};
        if (candidates != 0) {
          const std::uint32_t proven = axis_proves_apart(p, candidates, u);
          stats.axis_rejects += static_cast<std::uint64_t>(__builtin_popcount(proven));
          candidates &= ~proven;
        }
      }
    }
    if (hit) {
      hits |= 1u << l;
      // LeadLane: lane 0 comes first, so after any hit the lanes left are closed.
      if (mode != BatchMode::EveryLane) break;
    }
  }
  return hits;
}

void CollisionWorld::near_obstacles(int lanes, std::uint32_t open) noexcept {
  // Each cull frame's box over its subtree's capsules: every capsule into its
  // nearest cull frame, then the cull frames into the ones above them
  // (children come after their parents).
  for (int c = 0; c < cull_count_; ++c) {
    BoxLanes& b = subtree_box_[static_cast<std::size_t>(c)];
    for (int g = 0; g < lanes; g += W) {
      const auto col = static_cast<std::size_t>(g);
      for (std::size_t k = 0; k < 3; ++k) {
        simd::store(&b.m[k][col], splat(1e300));
        simd::store(&b.m[3 + k][col], splat(-1e300));
      }
    }
  }
  for (int a = 0; a < robot_->shape_count; ++a) {
    const CapsuleLanes& cap = capsule_lanes_[static_cast<std::size_t>(a)];
    const int c = cull_of_[static_cast<std::size_t>(robot_->shapes[static_cast<std::size_t>(a)].frame)];
    BoxLanes& b = subtree_box_[static_cast<std::size_t>(c)];
    for (int g = 0; g < lanes; g += W) {
      const auto col = static_cast<std::size_t>(g);
      for (std::size_t k = 0; k < 3; ++k) {
        simd::store(&b.m[k][col], simd::min(ld(b.m[k], g), ld(cap.m[6 + k], g)));
        simd::store(&b.m[3 + k][col], simd::max(ld(b.m[3 + k], g), ld(cap.m[9 + k], g)));
      }
    }
  }
  for (int c = cull_count_ - 1; c > 0; --c) {
    const int parent = cull_parent_[static_cast<std::size_t>(c)];
    if (parent < 0) continue;
    const BoxLanes& from = subtree_box_[static_cast<std::size_t>(c)];
    BoxLanes& b = subtree_box_[static_cast<std::size_t>(parent)];
    for (int g = 0; g < lanes; g += W) {
      const auto col = static_cast<std::size_t>(g);
      for (std::size_t k = 0; k < 3; ++k) {
        simd::store(&b.m[k][col], simd::min(ld(b.m[k], g), ld(from.m[k], g)));
        simd::store(&b.m[3 + k][col], simd::max(ld(b.m[3 + k], g), ld(from.m[3 + k], g)));
      }
    }
  }
  // Top down, per obstacle: the lanes in which the cull frame's box comes
  // within the padding (and a slack) of the obstacle's world box.
  const double pad = robot_->scene_padding;
  near_any_.fill(0);
  for (int o = 0; o < scene_->count; ++o) {
    const auto io = static_cast<std::size_t>(o);
    const V3 wlo = splat3(world_lo_[io]), whi = splat3(world_hi_[io]);
    const Lanes gap = splat(pad + 1e-6 * (1.0 + obstacle_bounds_[io].radius));
    for (int c = 0; c < cull_count_; ++c) {
      const int parent = cull_parent_[static_cast<std::size_t>(c)];
      const std::uint32_t above = parent < 0 ? open : near_obstacle_[static_cast<std::size_t>(parent) * kMaxObstacles + io];
      std::uint32_t near = 0;
      if (above != 0) {
        const BoxLanes& b = subtree_box_[static_cast<std::size_t>(c)];
        for (int g = 0; g < lanes; g += W) {
          const std::uint32_t group = (above >> g) & simd::kAllLanes;
          if (group == 0) continue;
          const Mask apart = ((wlo.x - ld(b.m[3], g)) > gap) | ((ld(b.m[0], g) - whi.x) > gap) |
                             ((wlo.y - ld(b.m[4], g)) > gap) | ((ld(b.m[1], g) - whi.y) > gap) |
                             ((wlo.z - ld(b.m[5], g)) > gap) | ((ld(b.m[2], g) - whi.z) > gap);
          near |= (~simd::bits(apart) & group) << g;
        }
      }
      near_obstacle_[static_cast<std::size_t>(c) * kMaxObstacles + io] = near;
      if (near != 0) near_any_[static_cast<std::size_t>(c)] |= std::uint64_t{1} << o;
    }
  }
}

bool CollisionWorld::scene_lanes(int lanes, std::uint32_t& open, BatchMode mode, BatchResult& out) noexcept {
  const double pad = robot_->scene_padding;
  near_obstacles(lanes, open);
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto ia = static_cast<std::size_t>(a);
    const RobotShape& sa = robot_->shapes[ia];
    const CapsuleLanes& cap = capsule_lanes_[ia];
    const auto cull = static_cast<std::size_t>(cull_of_[static_cast<std::size_t>(sa.frame)]);
    for (std::uint64_t obstacles = near_any_[cull]; obstacles != 0; obstacles &= obstacles - 1) {
      const int o = __builtin_ctzll(obstacles);
      const auto io = static_cast<std::size_t>(o);
      const std::uint32_t near = open & near_obstacle_[cull * kMaxObstacles + io];
      if (near == 0) continue;
      const BoundingSphere& ob = obstacle_bounds_[io];
      const Pose& op = scene_->obstacles[io].shape.local;
      const Lanes gap = splat(pad + 1e-6 * (1.0 + capsule_reach_[ia] + ob.radius));
      std::uint32_t candidates = 0;
      for (int g = 0; g < lanes; g += W) {
        const std::uint32_t group_open = (near >> g) & simd::kAllLanes;
        if (group_open == 0) continue;
        const V3 lo{ld(cap.m[6], g), ld(cap.m[7], g), ld(cap.m[8], g)};
        const V3 hi{ld(cap.m[9], g), ld(cap.m[10], g), ld(cap.m[11], g)};
        const V3 wlo = splat3(world_lo_[io]), whi = splat3(world_hi_[io]);
        Mask apart = ((wlo.x - hi.x) > gap) | ((lo.x - whi.x) > gap) | ((wlo.y - hi.y) > gap) |
                     ((lo.y - whi.y) > gap) | ((wlo.z - hi.z) > gap) | ((lo.z - whi.z) > gap);
        if ((simd::bits(apart) & group_open) == group_open) continue;
        // The capsule's ends in the obstacle's frame against the obstacle's own box.
        const V3 w0{ld(cap.m[0], g), ld(cap.m[1], g), ld(cap.m[2], g)};
        const V3 w1{ld(cap.m[3], g), ld(cap.m[4], g), ld(cap.m[5], g)};
        const V3 t = splat3(op.t);
        const V3 d0 = w0 - t, d1 = w1 - t;
        const Vec3& centre = obstacle_box_center_[io];
        const Vec3& half = obstacle_box_half_[io];
        for (int k = 0; k < 3; ++k) {
          const V3 axis = splat3(op.R.col(k));
          const Lanes a0 = dot(axis, d0) - splat(centre[k]);
          const Lanes a1 = dot(axis, d1) - splat(centre[k]);
          const Lanes grow = splat(sa.bound_radius + pad + half[k]);
          apart = apart | (simd::min(a0, a1) > grow) | (simd::max(a0, a1) < (splat(0.0) - grow));
        }
        const double reach = sa.bound_radius + pad + ob.radius;
        apart = apart | (point_segment_sq(splat3(ob.center), w0, w1) > splat(reach * reach));
        candidates |= (~simd::bits(apart) & group_open) << g;
      }
      if (candidates == 0) continue;
      stats.lane_narrow += static_cast<std::uint64_t>(__builtin_popcount(candidates));
      const std::uint32_t hits = narrow_lanes(a, o, true, candidates, &scene_hints_[ia * kMaxObstacles + io], mode);
      if (record_hits(hits, Contact{ContactKind::Scene, a, o}, mode, open, out)) return true;
    }
  }
  return false;
}

bool CollisionWorld::self_lanes(const ShapePair* pairs, int count, AxisHint* hints, int lanes, std::uint32_t open_mask,
                                std::uint32_t& open, BatchMode mode, BatchResult& out) noexcept {
  const double pad = robot_->self_padding;
  for (int i = 0; i < count; ++i) {
    const std::uint32_t todo = open & open_mask;
    if (todo == 0) return false;
    const int a = pairs[i].a, b = pairs[i].b;
    const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
    const CapsuleLanes& ca = capsule_lanes_[ia];
    const CapsuleLanes& cb = capsule_lanes_[ib];
    const double ra = robot_->shapes[ia].bound_radius, rb = robot_->shapes[ib].bound_radius;
    const Lanes box_gap = splat(pad + 1e-9);
    const double sphere_reach = capsule_reach_[ia] + capsule_reach_[ib] + pad;
    const double reach = ra + rb + pad;
    std::uint32_t candidates = 0;
    for (int g = 0; g < lanes; g += W) {
      const std::uint32_t group_open = (todo >> g) & simd::kAllLanes;
      if (group_open == 0) continue;
      Mask apart = ((ld(cb.m[6], g) - ld(ca.m[9], g)) > box_gap) | ((ld(ca.m[6], g) - ld(cb.m[9], g)) > box_gap) |
                   ((ld(cb.m[7], g) - ld(ca.m[10], g)) > box_gap) | ((ld(ca.m[7], g) - ld(cb.m[10], g)) > box_gap) |
                   ((ld(cb.m[8], g) - ld(ca.m[11], g)) > box_gap) | ((ld(ca.m[8], g) - ld(cb.m[11], g)) > box_gap);
      if ((simd::bits(apart) & group_open) == group_open) continue;
      const V3 a0{ld(ca.m[0], g), ld(ca.m[1], g), ld(ca.m[2], g)}, a1{ld(ca.m[3], g), ld(ca.m[4], g), ld(ca.m[5], g)};
      const V3 b0{ld(cb.m[0], g), ld(cb.m[1], g), ld(cb.m[2], g)}, b1{ld(cb.m[3], g), ld(cb.m[4], g), ld(cb.m[5], g)};
      const V3 mid = splat(0.5) * ((a0 + a1) - (b0 + b1));
      apart = apart | (dot(mid, mid) > splat(sphere_reach * sphere_reach));
      if ((simd::bits(apart) & group_open) == group_open) continue;
      apart = apart | lines_apart(a0, a1, b0, b1, reach + 1e-9);
      if ((simd::bits(apart) & group_open) == group_open) continue;
      apart = apart | (segment_segment_sq(a0, a1, b0, b1) > splat(reach * reach));
      candidates |= (~simd::bits(apart) & group_open) << g;
    }
    if (candidates == 0) continue;
    stats.lane_narrow += static_cast<std::uint64_t>(__builtin_popcount(candidates));
    const std::uint32_t hits = narrow_lanes(a, b, false, candidates, hints + i, mode);
    if (record_hits(hits, Contact{ContactKind::Self, a, b}, mode, open, out)) return true;
  }
  return open == 0;
}

void CollisionWorld::batch_free(JointBatch& batch, BatchMode mode, std::uint32_t skip_hand_self,
                                BatchResult& out) noexcept {
  out = BatchResult{};
  const int n = batch.count < 0 ? 0 : (batch.count > kBatchLanes ? kBatchLanes : batch.count);
  out.evaluated = n;
  if (n == 0) return;
  checks += static_cast<std::uint64_t>(n);
  const int dofs = robot_->dof_count;
  const int lanes = (n + W - 1) / W * W;
  for (int l = n; l < lanes; ++l) {
    for (int d = 0; d < dofs; ++d) batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)] =
        batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(n - 1)];
  }
  std::uint32_t open = (1u << n) - 1u;
  // Lanes outside the ranges (the culled pair lists do not hold for them), or
  // every lane when the fast paths are off: config_free's test, lane by lane,
  // without the hand's self pairs where skip_hand_self says so.
  for (int l = 0; l < n; ++l) {
    if (((open >> l) & 1u) == 0u) continue;  // closed by LeadLane
    bool inside = fast_paths;
    for (int d = 0; d < dofs && inside; ++d) {
      const double q = batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)];
      inside = q >= range_lo_[static_cast<std::size_t>(d)] && q <= range_hi_[static_cast<std::size_t>(d)];
    }
    if (inside) continue;
    DofVector q(dofs);
    for (int d = 0; d < dofs; ++d) q[d] = batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)];
    Contact c;
    if (fast_paths) {
      forward(q, poses_);
    } else {
      forward_kinematics(*robot_, q, poses_);
    }
    const bool free = poses_free(poses_, ((skip_hand_self >> l) & 1u) == 0u, &c, within_ranges(q));
    open &= ~(1u << l);
    if (!free) {
      out.colliding |= 1u << l;
      out.contact[static_cast<std::size_t>(l)] = c;
      if (mode == BatchMode::AnyCollision || (mode == BatchMode::LeadLane && l == 0)) return;
      if (mode == BatchMode::LeadLane) open &= 1u;
    }
  }
  if (open == 0) return;
  batch_kin_.forward(batch, lanes, frame_lanes_);
  place_lanes(lanes);
  if (scene_lanes(lanes, open, mode, out)) return;
  if (self_lanes(arm_live_.data(), arm_live_count_, arm_hints_.data(), lanes, ~0u, open, mode, out)) return;
  self_lanes(hand_live_.data(), hand_live_count_, hand_hints_.data(), lanes, ~skip_hand_self, open, mode, out);
}

bool CollisionWorld::config_free_batched(const DofVector& q, Contact* contact) noexcept {
  if (contact != nullptr) *contact = Contact{};
  if (q.size() != robot_->dof_count) return false;
  single_.count = 1;
  for (int d = 0; d < robot_->dof_count; ++d) single_.q[static_cast<std::size_t>(d)][0] = q[d];
  BatchResult r;
  batch_free(single_, BatchMode::EveryLane, 0u, r);
  if (contact != nullptr) *contact = r.contact[0];
  return (r.colliding & 1u) == 0u;
}

}  // namespace handplan
