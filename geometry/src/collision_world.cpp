#include "handplan/geometry/collision_world.hpp"

#include <cmath>

#include "pair_reach.hpp"

namespace handplan {
namespace {

// FNV-1a over everything the pair lists and their proof depend on.
struct Fnv {
  std::uint64_t h = 1469598103934665603ULL;
  void bytes(const void* p, std::size_t n) noexcept {
    const auto* c = static_cast<const unsigned char*>(p);
    for (std::size_t i = 0; i < n; ++i) h = (h ^ c[i]) * 1099511628211ULL;
  }
  void add(double x) noexcept { bytes(&x, sizeof x); }
  void add(int x) noexcept { bytes(&x, sizeof x); }
  void add(const Vec3& v) noexcept { all(v.x(), v.y(), v.z()); }
  void add(const Pose& p) noexcept {
    for (int i = 0; i < 9; ++i) add(p.R.data()[i]);
    add(p.t);
  }
  template <typename... T>
  void all(const T&... values) noexcept {
    (add(values), ...);
  }
};

std::uint64_t proof_fingerprint(const RobotModel& r) noexcept {
  Fnv f;
  f.all(r.frame_count, r.dof_count, r.arm_dofs, r.shape_count, r.allowed_count, r.self_padding);
  for (int i = 0; i < r.frame_count; ++i) {
    const FrameModel& m = r.frames[static_cast<std::size_t>(i)];
    f.all(m.parent, static_cast<int>(m.kind), m.origin, m.axis, static_cast<int>(m.joint), m.pre);
    f.all(m.alpha, m.a, m.theta, m.d, m.dof, m.sign, m.ratio);
  }
  for (int i = 0; i < r.dof_count; ++i) {
    f.all(r.dofs[static_cast<std::size_t>(i)].lower, r.dofs[static_cast<std::size_t>(i)].upper);
  }
  for (int i = 0; i < r.shape_count; ++i) {
    const RobotShape& s = r.shapes[static_cast<std::size_t>(i)];
    f.all(s.frame, s.bound_p0, s.bound_p1, s.bound_radius);
    // The shape itself (shapes_may_meet's proof).
    const Shape& g = s.shape;
    f.all(static_cast<int>(g.type), g.radius, g.half_length, g.half_extents, g.vertex_count, g.local);
    for (int v = 0; v < g.vertex_count && v < kMaxHullVertices; ++v) f.add(g.vertices[static_cast<std::size_t>(v)]);
  }
  for (int i = 0; i < r.allowed_count; ++i) {
    f.all(r.allowed[static_cast<std::size_t>(i)].a, r.allowed[static_cast<std::size_t>(i)].b);
  }
  return f.h;
}

// Can the self pair meet within the joint ranges? Kept unless a proof says
// no: the bound capsules stay apart, or (for pairs moved by few DOFs, whose
// capsules overlap across a joint) the shapes do.
constexpr int kCapsuleProofBoxes = 256;
constexpr int kShapeProofDofs = 2;
constexpr int kShapeProofBoxes = 512;
bool pair_may_meet(const RobotModel& robot, const ShapePair& p) noexcept {
  return detail::capsules_may_meet(robot, p.a, p.b, robot.self_padding, kCapsuleProofBoxes) &&
         detail::shapes_may_meet(robot, p.a, p.b, robot.self_padding, kShapeProofDofs, kShapeProofBoxes);
}

}  // namespace

bool frame_in_subtree(const RobotModel& robot, int f, int root) noexcept {
  for (int i = f, guard = 0; i >= 0 && guard <= kMaxFrames; i = robot.frames[static_cast<std::size_t>(i)].parent, ++guard) {
    if (i == root) return true;
  }
  return false;
}

bool frames_allowed(const RobotModel& robot, int fa, int fb) noexcept {
  for (int i = 0; i < robot.allowed_count; ++i) {
    const FramePair& p = robot.allowed[static_cast<std::size_t>(i)];
    if ((p.a == fa && p.b == fb) || (p.a == fb && p.b == fa)) return true;
  }
  return false;
}

Status CollisionWorld::init(const RobotModel* robot, const Scene* scene) noexcept {
  if (robot == nullptr || scene == nullptr) return Status::InvalidArgument;
  if (robot->frame_count <= 0 || robot->frame_count > kMaxFrames || robot->shape_count < 0 ||
      robot->shape_count > kMaxRobotShapes || robot->dof_count > kMaxDofs) {
    return Status::InvalidArgument;
  }
  robot_ = robot;
  // The hand starts at the first frame driven by a hand DOF; its parent is the hand root (palm).
  first_hand_frame_ = robot->frame_count;
  for (int i = 0; i < robot->frame_count; ++i) {
    if (robot->frames[static_cast<std::size_t>(i)].dof >= robot->arm_dofs) {
      first_hand_frame_ = i;
      break;
    }
  }
  const int hand_root = first_hand_frame_ < robot->frame_count
                            ? robot->frames[static_cast<std::size_t>(first_hand_frame_)].parent
                            : -1;
  // Every frame from first_hand_frame_ on must hang below the hand root, so
  // that incremental FK of the hand leaves the arm frames alone.
  for (int i = first_hand_frame_; i < robot->frame_count; ++i) {
    if (!frame_in_subtree(*robot, i, hand_root)) return Status::InvalidArgument;
  }

  hand_pair_count_ = 0;
  arm_pair_count_ = 0;
  for (int a = 0; a < robot->shape_count; ++a) {
    const RobotShape& sa = robot->shapes[static_cast<std::size_t>(a)];
    if (sa.frame < 0 || sa.frame >= robot->frame_count) return Status::InvalidArgument;
    robot_bounds_[static_cast<std::size_t>(a)] = bounding_sphere(sa.shape);
    local_identity_[static_cast<std::size_t>(a)] = sa.shape.local.R == Mat3::Identity() && sa.shape.local.t == Vec3::Zero();
    capsule_reach_[static_cast<std::size_t>(a)] = 0.5 * (sa.bound_p1 - sa.bound_p0).norm() + sa.bound_radius;
    for (int b = a + 1; b < robot->shape_count; ++b) {
      const RobotShape& sb = robot->shapes[static_cast<std::size_t>(b)];
      if (sa.frame == sb.frame || frames_allowed(*robot, sa.frame, sb.frame)) continue;
      const bool hand_pair = hand_root >= 0 && frame_in_subtree(*robot, sa.frame, hand_root) &&
                             frame_in_subtree(*robot, sb.frame, hand_root);
      const ShapePair pair{static_cast<std::int16_t>(a), static_cast<std::int16_t>(b)};
      if (hand_pair) {
        if (hand_pair_count_ == kMaxSelfPairs) return Status::CapacityExhausted;
        hand_pairs_[static_cast<std::size_t>(hand_pair_count_++)] = pair;
      } else {
        if (arm_pair_count_ == kMaxSelfPairs) return Status::CapacityExhausted;
        arm_pairs_[static_cast<std::size_t>(arm_pair_count_++)] = pair;
      }
    }
  }
  // Drop the pairs proven apart over the joint ranges (pair_may_meet):
  // pair_free answers them "free" anyway, by the capsule test or the narrow
  // phase. The proofs take milliseconds; a re-init with the same robot data
  // reuses them.
  for (int d = 0; d < robot->dof_count; ++d) {
    range_lo_[static_cast<std::size_t>(d)] = robot->dofs[static_cast<std::size_t>(d)].lower - detail::kCullRangeSlack;
    range_hi_[static_cast<std::size_t>(d)] = robot->dofs[static_cast<std::size_t>(d)].upper + detail::kCullRangeSlack;
  }
  for (int i = 0; i < robot->frame_count; ++i) {
    const FrameModel& f = robot->frames[static_cast<std::size_t>(i)];
    FrameTrig& t = trig_[static_cast<std::size_t>(i)];
    t.ca = std::cos(f.alpha);
    t.sa = std::sin(f.alpha);
    t.pre_identity = f.pre.R == Mat3::Identity() && f.pre.t == Vec3::Zero();
    t.fixed = f.dof < 0;
    if (t.fixed) t.local = frame_local_pose(f, 0.0);
  }
  if (const Status st = bind_batch(); st != Status::Ok) return st;
  const std::uint64_t fingerprint = proof_fingerprint(*robot);
  if (proof_valid_ && fingerprint == proof_fingerprint_) return set_scene(scene);
  proof_valid_ = false;
  hand_live_count_ = 0;
  for (int i = 0; i < hand_pair_count_; ++i) {
    const ShapePair& p = hand_pairs_[static_cast<std::size_t>(i)];
    if (pair_may_meet(*robot, p)) {
      hand_live_[static_cast<std::size_t>(hand_live_count_++)] = p;
    }
  }
  arm_live_count_ = 0;
  for (int i = 0; i < arm_pair_count_; ++i) {
    const ShapePair& p = arm_pairs_[static_cast<std::size_t>(i)];
    if (pair_may_meet(*robot, p)) {
      arm_live_[static_cast<std::size_t>(arm_live_count_++)] = p;
    }
  }
  hand_hints_.fill(AxisHint{});
  arm_hints_.fill(AxisHint{});
  proof_fingerprint_ = fingerprint;
  proof_valid_ = true;
  return set_scene(scene);
}

Status CollisionWorld::set_scene(const Scene* scene) noexcept {
  if (scene == nullptr || scene->count < 0 || scene->count > kMaxObstacles) return Status::InvalidArgument;
  scene_ = scene;
  scene_hints_.fill(AxisHint{});
  for (int i = 0; i < scene->count; ++i) {
    const Shape& s = scene->obstacles[static_cast<std::size_t>(i)].shape;
    BoundingSphere b = bounding_sphere(s);
    b.center = s.local.apply(b.center);
    obstacle_bounds_[static_cast<std::size_t>(i)] = b;
    // The obstacle's box in its own frame: the second broad-phase test, tight
    // for the large flat shapes (a floor) whose bounding sphere says little.
    Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
    switch (s.type) {
      case ShapeType::Sphere: hi = Vec3::Constant(s.radius); break;
      case ShapeType::Capsule: hi = Vec3(s.radius, s.radius, s.half_length + s.radius); break;
      case ShapeType::Cylinder: hi = Vec3(s.radius, s.radius, s.half_length); break;
      case ShapeType::Box: hi = s.half_extents; break;
      case ShapeType::Convex:
        lo = Vec3::Constant(1e300);
        hi = Vec3::Constant(-1e300);
        for (int v = 0; v < s.vertex_count; ++v) {
          lo = lo.cwiseMin(s.vertices[static_cast<std::size_t>(v)]);
          hi = hi.cwiseMax(s.vertices[static_cast<std::size_t>(v)]);
        }
        break;
    }
    if (s.type != ShapeType::Convex) lo = -hi;
    obstacle_box_center_[static_cast<std::size_t>(i)] = 0.5 * (lo + hi);
    obstacle_box_half_[static_cast<std::size_t>(i)] = 0.5 * (hi - lo);
    // ... and that box's box in the world (widened for rounding).
    const Vec3 c = s.local.apply(0.5 * (lo + hi));
    const Vec3 h = s.local.R.cwiseAbs() * (0.5 * (hi - lo)) + Vec3::Constant(1e-9 * (1.0 + b.radius));
    world_lo_[static_cast<std::size_t>(i)] = c - h;
    world_hi_[static_cast<std::size_t>(i)] = c + h;
  }
  return Status::Ok;
}

void CollisionWorld::place_shapes(const FramePoses& poses) noexcept {
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const RobotShape& rs = robot_->shapes[i];
    const Pose& frame = poses.world[static_cast<std::size_t>(rs.frame)];
    // An identity `local` multiplies exactly: skip the product (fast path).
    shape_world_[i] = fast_paths && local_identity_[i] ? frame : frame * rs.shape.local;
    bound_w0_[i] = frame.apply(rs.bound_p0);
    bound_w1_[i] = frame.apply(rs.bound_p1);
    const Vec3 r = Vec3::Constant(rs.bound_radius);
    box_lo_[i] = bound_w0_[i].cwiseMin(bound_w1_[i]) - r;
    box_hi_[i] = bound_w0_[i].cwiseMax(bound_w1_[i]) + r;
  }
}

namespace {
// Are two axis-aligned boxes farther apart than `gap` along some axis?
bool boxes_apart(const Vec3& lo_a, const Vec3& hi_a, const Vec3& lo_b, const Vec3& hi_b, double gap) noexcept {
  return lo_b.x() - hi_a.x() > gap || lo_a.x() - hi_b.x() > gap || lo_b.y() - hi_a.y() > gap ||
         lo_a.y() - hi_b.y() > gap || lo_b.z() - hi_a.z() > gap || lo_a.z() - hi_b.z() > gap;
}
// Are the lines through [p0, p1] and [q0, q1] farther apart than `dist`?
// Their distance |r.n| / |n| (n = d1 x d2) bounds the segments' from below.
// Only for lines at more than ~1e-3 rad (sin^2 > 1e-6): then n's rounding
// is ~1e-13 of |n| and the bound is good to ~1e-13 m, far inside the
// callers' 1e-9 m slack; nearly parallel or degenerate segments say false.
bool lines_apart(const Vec3& p0, const Vec3& p1, const Vec3& q0, const Vec3& q1, double dist) noexcept {
  const Vec3 d1 = p1 - p0;
  const Vec3 d2 = q1 - q0;
  const Vec3 n = d1.cross(d2);
  const double nn = n.squaredNorm();
  if (!(nn > 1e-6 * d1.squaredNorm() * d2.squaredNorm())) return false;
  const double rn = (p0 - q0).dot(n);
  return rn * rn > dist * dist * nn;
}
}  // namespace

bool CollisionWorld::narrow_intersect(const PlacedShape& a, const Vec3& centre_a, const PlacedShape& b,
                                      const Vec3& centre_b, AxisHint* hint) noexcept {
  if (hint == nullptr || !fast_paths || !pair_needs_ccd(a.shape->type, b.shape->type)) {
    return shapes_intersect(a, b, &stats);
  }
  // A separating axis proves "apart" at the cost of two support points; the
  // narrow phase agrees beyond its 1e-7 band (separated_along's band is 1e-6).
  const Vec3 last(static_cast<double>(hint->x), static_cast<double>(hint->y), static_cast<double>(hint->z));
  if (separated_along(a, b, last)) {
    ++stats.axis_rejects;
    return false;
  }
  const Vec3 centres = centre_b - centre_a;
  Vec3 axis = centres;
  bool hit = false;
  if (separated_along(a, b, centres)) {
    ++stats.axis_rejects;
  } else {
    axis = Vec3::Zero();
    hit = shapes_intersect(a, b, CcdSettings{}, &stats, &axis);
  }
  if (!hit && axis.squaredNorm() > 0.0) {
    const Vec3 u = axis.normalized();
    *hint = AxisHint{static_cast<float>(u.x()), static_cast<float>(u.y()), static_cast<float>(u.z())};
  }
  return hit;
}

bool CollisionWorld::pair_free(int a, int b, AxisHint* hint) noexcept {
  const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
  const RobotShape& sa = robot_->shapes[ia];
  const RobotShape& sb = robot_->shapes[ib];
  // Self pairs keep a small clearance (robot.self_padding) between the planner's samples.
  const double pad = robot_->self_padding;
  // Fast path: the capsules' world boxes apart by more than the padding (and
  // far more than rounding) means the capsule test below would reject too.
  if (fast_paths && boxes_apart(box_lo_[ia], box_hi_[ia], box_lo_[ib], box_hi_[ib], pad + 1e-9)) {
    ++stats.bound_rejects;
    return true;
  }
  // Broad phase: the capsules' bounding spheres, then the capsules themselves.
  const double sphere_reach = capsule_reach_[ia] + capsule_reach_[ib] + pad;
  if ((0.5 * (bound_w0_[ia] + bound_w1_[ia]) - 0.5 * (bound_w0_[ib] + bound_w1_[ib])).squaredNorm() >
      sphere_reach * sphere_reach) {
    ++stats.bound_rejects;
    return true;
  }
  const double reach = sa.bound_radius + sb.bound_radius + pad;
  // Fast path: the capsules' lines apart by more than the reach plus 1e-9 m
  // (far above rounding, see lines_apart) means the segments are too.
  if (fast_paths && lines_apart(bound_w0_[ia], bound_w1_[ia], bound_w0_[ib], bound_w1_[ib], reach + 1e-9)) {
    ++stats.bound_rejects;
    ++stats.line_rejects;
    return true;
  }
  if (segment_segment_distance_sq(bound_w0_[ia], bound_w1_[ia], bound_w0_[ib], bound_w1_[ib]) > reach * reach) {
    ++stats.bound_rejects;
    return true;
  }
  const PlacedShape pa{&sa.shape, shape_world_[ia], pad};
  const PlacedShape pb{&sb.shape, shape_world_[ib], 0.0};
  return !narrow_intersect(pa, shape_world_[ia].apply(robot_bounds_[ia].center), pb,
                           shape_world_[ib].apply(robot_bounds_[ib].center), hint);
}

bool CollisionWorld::pairs_free(const ShapePair* pairs, int count, AxisHint* hints, Contact* contact) noexcept {
  for (int i = 0; i < count; ++i) {
    const ShapePair& p = pairs[i];
    if (!pair_free(p.a, p.b, hints != nullptr ? hints + i : nullptr)) {
      if (contact != nullptr) *contact = Contact{ContactKind::Self, p.a, p.b};
      return false;
    }
  }
  return true;
}

bool CollisionWorld::hand_self_placed(Contact* contact, bool in_ranges) noexcept {
  return in_ranges && fast_paths ? pairs_free(hand_live_.data(), hand_live_count_, hand_hints_.data(), contact)
                                 : pairs_free(hand_pairs_.data(), hand_pair_count_, nullptr, contact);
}

bool CollisionWorld::arm_self_placed(Contact* contact, bool in_ranges) noexcept {
  return in_ranges && fast_paths ? pairs_free(arm_live_.data(), arm_live_count_, arm_hints_.data(), contact)
                                 : pairs_free(arm_pairs_.data(), arm_pair_count_, nullptr, contact);
}

// The obstacles near each cull frame's subtree (the batched check's culling,
// collision_batch.cpp, for one configuration): the subtree's box over its
// bound capsules within the padding and a slack of the obstacle's world box.
void CollisionWorld::near_obstacles_placed() noexcept {
  for (int c = 0; c < cull_count_; ++c) {
    cull_lo_[static_cast<std::size_t>(c)] = Vec3::Constant(1e300);
    cull_hi_[static_cast<std::size_t>(c)] = Vec3::Constant(-1e300);
  }
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto ia = static_cast<std::size_t>(a);
    const auto c = static_cast<std::size_t>(cull_of_[static_cast<std::size_t>(robot_->shapes[ia].frame)]);
    cull_lo_[c] = cull_lo_[c].cwiseMin(box_lo_[ia]);
    cull_hi_[c] = cull_hi_[c].cwiseMax(box_hi_[ia]);
  }
  for (int c = cull_count_ - 1; c > 0; --c) {
    const int parent = cull_parent_[static_cast<std::size_t>(c)];
    if (parent < 0) continue;
    const auto pc = static_cast<std::size_t>(parent), cc = static_cast<std::size_t>(c);
    cull_lo_[pc] = cull_lo_[pc].cwiseMin(cull_lo_[cc]);
    cull_hi_[pc] = cull_hi_[pc].cwiseMax(cull_hi_[cc]);
  }
  const double pad = robot_->scene_padding;
  const std::uint64_t every = scene_->count >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << scene_->count) - 1;
  for (int c = 0; c < cull_count_; ++c) {
    const auto cc = static_cast<std::size_t>(c);
    const int parent = cull_parent_[cc];
    std::uint64_t near = 0;
    for (std::uint64_t above = parent < 0 ? every : cull_near_[static_cast<std::size_t>(parent)]; above != 0;
         above &= above - 1) {
      const int o = __builtin_ctzll(above);
      const auto io = static_cast<std::size_t>(o);
      if (!boxes_apart(cull_lo_[cc], cull_hi_[cc], world_lo_[io], world_hi_[io],
                       pad + 1e-6 * (1.0 + obstacle_bounds_[io].radius))) {
        near |= std::uint64_t{1} << o;
      }
    }
    cull_near_[cc] = near;
  }
}

// The one-configuration check culls by subtrees from this many obstacles on:
// with fewer, the subtree boxes cost more than the pairs they skip (sah_arm3,
// callgrind per free check: +2 % with 3 obstacles, -9.5 % with 8, -21 % with 32).
constexpr int kCullMinObstacles = 4;

// Does the robot's shape a touch obstacle o? The bounds first, then the narrow phase.
__attribute__((always_inline)) inline bool CollisionWorld::scene_pair_touches(int a, int o) noexcept {
  const double pad = robot_->scene_padding;
  const auto ia = static_cast<std::size_t>(a);
  const auto io = static_cast<std::size_t>(o);
  const RobotShape& sa = robot_->shapes[ia];
  const BoundingSphere& ob = obstacle_bounds_[io];
  // Fast path: world boxes apart by the padding plus a slack far above
  // the narrow phase's band (1e-7 of the pair's reach).
  if (fast_paths && boxes_apart(box_lo_[ia], box_hi_[ia], world_lo_[io], world_hi_[io],
                                pad + 1e-6 * (1.0 + capsule_reach_[ia] + ob.radius))) {
    ++stats.bound_rejects;
    return false;
  }
  const Obstacle& obstacle = scene_->obstacles[io];
  {
    // The bound capsule's box in the obstacle's frame against the obstacle's
    // box, before the sphere test below: on the paper's scenes it rejects
    // most pairs the world boxes leave (a bar across the world axes), the
    // sphere test almost none of them.
    const Pose& op = obstacle.shape.local;
    const Vec3 a0 = op.R.transpose() * (bound_w0_[ia] - op.t) - obstacle_box_center_[io];
    const Vec3 a1 = op.R.transpose() * (bound_w1_[ia] - op.t) - obstacle_box_center_[io];
    const Vec3 grow = Vec3::Constant(sa.bound_radius + pad) + obstacle_box_half_[io];
    if ((a0.cwiseMin(a1).array() > grow.array()).any() || (a0.cwiseMax(a1).array() < -grow.array()).any()) {
      ++stats.bound_rejects;
      return false;
    }
  }
  const double reach = sa.bound_radius + pad + ob.radius;
  if (point_segment_distance_sq(ob.center, bound_w0_[ia], bound_w1_[ia]) > reach * reach) {
    ++stats.bound_rejects;
    return false;
  }
  const PlacedShape pa{&sa.shape, shape_world_[ia], pad};
  const PlacedShape pb{&obstacle.shape, obstacle.shape.local, 0.0};
  return narrow_intersect(pa, shape_world_[ia].apply(robot_bounds_[ia].center), pb, ob.center,
                          &scene_hints_[ia * kMaxObstacles + io]);
}

bool CollisionWorld::scene_placed(Contact* contact) noexcept {
  if (!fast_paths || scene_->count < kCullMinObstacles) {
    for (int a = 0; a < robot_->shape_count; ++a) {
      for (int o = 0; o < scene_->count; ++o) {
        if (scene_pair_touches(a, o)) {
          if (contact != nullptr) *contact = Contact{ContactKind::Scene, a, o};
          return false;
        }
      }
    }
    return true;
  }
  // The obstacles far from a shape's subtree are skipped; the rest in order.
  near_obstacles_placed();
  const std::uint64_t every = scene_->count >= 64 ? ~std::uint64_t{0} : (std::uint64_t{1} << scene_->count) - 1;
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto frame = static_cast<std::size_t>(robot_->shapes[static_cast<std::size_t>(a)].frame);
    const std::uint64_t near = cull_near_[static_cast<std::size_t>(cull_of_[frame])];
    stats.bound_rejects += static_cast<std::uint64_t>(__builtin_popcountll(every & ~near));
    for (std::uint64_t obstacles = near; obstacles != 0; obstacles &= obstacles - 1) {
      const int o = __builtin_ctzll(obstacles);
      if (scene_pair_touches(a, o)) {
        if (contact != nullptr) *contact = Contact{ContactKind::Scene, a, o};
        return false;
      }
    }
  }
  return true;
}

bool CollisionWorld::within_ranges(const DofVector& q) const noexcept {
  if (q.size() != robot_->dof_count) return false;
  for (int d = 0; d < robot_->dof_count; ++d) {
    // Written so that NaN fails.
    if (!(q[d] >= range_lo_[static_cast<std::size_t>(d)] && q[d] <= range_hi_[static_cast<std::size_t>(d)])) return false;
  }
  return true;
}

void CollisionWorld::forward(const DofVector& q, FramePoses& out) const noexcept {
  // frame_local_pose() and forward_kinematics_from(), with the same
  // arithmetic in the same order (an identity `pre` multiplies exactly).
  const RobotModel& r = *robot_;
  out.count = r.frame_count;
  for (int i = 0; i < r.frame_count; ++i) {
    const FrameModel& f = r.frames[static_cast<std::size_t>(i)];
    const FrameTrig& c = trig_[static_cast<std::size_t>(i)];
    Pose local;
    if (c.fixed) {
      local = c.local;
    } else if (f.kind == FrameKind::Joint) {
      local = frame_local_pose(f, q[f.dof]);
    } else {
      const double theta = f.theta + f.sign * f.ratio * q[f.dof];
      const Pose dh = modified_dh(c.ca, c.sa, std::cos(theta), std::sin(theta), f.a, f.d);
      local = c.pre_identity ? dh : f.pre * dh;
    }
    out.world[static_cast<std::size_t>(i)] = f.parent < 0 ? local : out.world[static_cast<std::size_t>(f.parent)] * local;
  }
}

bool CollisionWorld::hand_self_free(const FramePoses& poses, Contact* contact, bool in_ranges) noexcept {
  place_shapes(poses);
  return hand_self_placed(contact, in_ranges);
}

bool CollisionWorld::arm_self_free(const FramePoses& poses, Contact* contact, bool in_ranges) noexcept {
  place_shapes(poses);
  return arm_self_placed(contact, in_ranges);
}

bool CollisionWorld::scene_free(const FramePoses& poses, Contact* contact) noexcept {
  place_shapes(poses);
  return scene_placed(contact);
}

bool CollisionWorld::poses_free(const FramePoses& poses, bool check_hand_self, Contact* contact, bool in_ranges) noexcept {
  place_shapes(poses);
  // The scene first: it is the cheaper part of a check (docs/PERFORMANCE.md)
  // and the one that rejects most of the planner's trials. The
  // order changes no verdict, only which contact a colliding check reports
  // (docs/PLANNER.md, "Check order").
  return scene_placed(contact) && arm_self_placed(contact, in_ranges) &&
         (!check_hand_self || hand_self_placed(contact, in_ranges));
}

bool CollisionWorld::config_free(const DofVector& q, Contact* contact) noexcept {
  ++checks;
  if (contact != nullptr) *contact = Contact{};
  if (fast_paths) {
    forward(q, poses_);
  } else {
    forward_kinematics(*robot_, q, poses_);
  }
  return poses_free(poses_, true, contact, within_ranges(q));
}

}  // namespace handplan
