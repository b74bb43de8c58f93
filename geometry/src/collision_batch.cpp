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

bool CollisionWorld::scene_lanes(int lanes, std::uint32_t& open, BatchMode mode, BatchResult& out) noexcept {
  const double pad = robot_->scene_padding;
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto ia = static_cast<std::size_t>(a);
    const RobotShape& sa = robot_->shapes[ia];
    const CapsuleLanes& cap = capsule_lanes_[ia];
    for (int o = 0; o < scene_->count; ++o) {
      const auto io = static_cast<std::size_t>(o);
      const BoundingSphere& ob = obstacle_bounds_[io];
      const Obstacle& obstacle = scene_->obstacles[io];
      const Pose& op = obstacle.shape.local;
      const Lanes gap = splat(pad + 1e-6 * (1.0 + capsule_reach_[ia] + ob.radius));
      std::uint32_t candidates = 0;
      for (int g = 0; g < lanes; g += W) {
        const std::uint32_t group_open = (open >> g) & simd::kAllLanes;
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
      while (candidates != 0) {
        const int l = __builtin_ctz(candidates);
        candidates &= candidates - 1;
        const PlacedShape pa = placed_lane(a, l, pad);
        const PlacedShape pb{&obstacle.shape, op, 0.0};
        if (narrow_intersect(pa, pa.pose.apply(robot_bounds_[ia].center), pb, ob.center,
                             &scene_hints_[ia * kMaxObstacles + io])) {
          out.colliding |= 1u << l;
          out.contact[static_cast<std::size_t>(l)] = Contact{ContactKind::Scene, a, o};
          open &= ~(1u << l);
          if (mode == BatchMode::AnyCollision) return true;
        }
      }
      if (open == 0) return true;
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
      apart = apart | (segment_segment_sq(a0, a1, b0, b1) > splat(reach * reach));
      candidates |= (~simd::bits(apart) & group_open) << g;
    }
    while (candidates != 0) {
      const int l = __builtin_ctz(candidates);
      candidates &= candidates - 1;
      const PlacedShape pa = placed_lane(a, l, pad);
      const PlacedShape pb = placed_lane(b, l, 0.0);
      if (narrow_intersect(pa, pa.pose.apply(robot_bounds_[ia].center), pb, pb.pose.apply(robot_bounds_[ib].center),
                           hints != nullptr ? hints + i : nullptr)) {
        out.colliding |= 1u << l;
        out.contact[static_cast<std::size_t>(l)] = Contact{ContactKind::Self, a, b};
        open &= ~(1u << l);
        if (mode == BatchMode::AnyCollision) return true;
      }
    }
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
  // every lane when the fast paths are off: config_free, lane by lane.
  for (int l = 0; l < n; ++l) {
    bool inside = fast_paths;
    for (int d = 0; d < dofs && inside; ++d) {
      const double q = batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)];
      inside = q >= range_lo_[static_cast<std::size_t>(d)] && q <= range_hi_[static_cast<std::size_t>(d)];
    }
    if (inside) continue;
    DofVector q(dofs);
    for (int d = 0; d < dofs; ++d) q[d] = batch.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)];
    Contact c;
    const bool free = config_free(q, &c);
    --checks;  // counted above
    open &= ~(1u << l);
    if (!free) {
      out.colliding |= 1u << l;
      out.contact[static_cast<std::size_t>(l)] = c;
      if (mode == BatchMode::AnyCollision) return;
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
