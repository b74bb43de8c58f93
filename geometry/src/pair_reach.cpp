#include "pair_reach.hpp"

#include <array>
#include <cmath>
#include <cstdint>
#include <new>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "interval_kinematics.hpp"

namespace handplan::detail {
namespace {

// Random joint vectors tried for a witness before the proof starts.
constexpr int kWitnessSamples = 256;

// Axis-aligned box (common-ancestor frame) of the capsule's segment.
void segment_box(const IvPose& p, const Vec3& p0, const Vec3& p1, Iv out[3]) noexcept {
  for (std::size_t i = 0; i < 3; ++i) {
    Iv e[2];
    const Vec3* ends[2] = {&p0, &p1};
    for (int k = 0; k < 2; ++k) {
      const Vec3& v = *ends[k];
      e[k] = v.x() * p.R[i][0] + v.y() * p.R[i][1] + v.z() * p.R[i][2] + p.t[i];
    }
    out[i] = Iv{e[0].lo < e[1].lo ? e[0].lo : e[1].lo, e[0].hi > e[1].hi ? e[0].hi : e[1].hi};
  }
}

// The proofs' working set (two frame chains, the branch-and-bound stack and
// two shapes' core points, ~41 KB at the host's capacities) lives in static
// storage, not on the stack, so that the init-time frame stays small on a
// microcontroller; raw bytes, constructed by the first proof (no static
// constructor, nothing in .data) and reused after: each proof writes every
// entry it reads (the chains up to their counts, the stack below its depth,
// the core points up to their counts), so the ~41 KB are zeroed once, not
// once per pair. The proofs are therefore not reentrant:
// robots are initialized from one thread (docs/FIRMWARE.md, "Thread model").
constexpr int kStack = 64;
struct ProofScratch {
  Chain ca, cb;
  std::array<Box, kStack> stack{};
  // The shapes' core points in their frames (shapes_may_meet).
  std::array<Vec3, kMaxHullVertices> core_a{}, core_b{};
};
alignas(ProofScratch) unsigned char g_scratch_bytes[sizeof(ProofScratch)];
ProofScratch* g_scratch = nullptr;  // set by the first proof

ProofScratch& proof_scratch() noexcept {
  if (g_scratch == nullptr) g_scratch = new (g_scratch_bytes) ProofScratch();
  return *g_scratch;
}

// A shape's core as points in its frame (shape.local applied) plus a radius:
// the shape is the points' hull grown by the radius. Convex hulls, boxes,
// capsules and spheres; false for a cylinder (no finite point set) or an
// empty hull.
bool core_points(const Shape& s, std::array<Vec3, kMaxHullVertices>& out, int& count, double& radius) noexcept {
  count = 0;
  radius = 0.0;
  switch (s.type) {
    case ShapeType::Sphere:
      out[0] = s.local.t;
      count = 1;
      radius = s.radius;
      return true;
    case ShapeType::Capsule:
      out[0] = s.local.apply(Vec3(0.0, 0.0, -s.half_length));
      out[1] = s.local.apply(Vec3(0.0, 0.0, s.half_length));
      count = 2;
      radius = s.radius;
      return true;
    case ShapeType::Box:
      for (int k = 0; k < 8; ++k) {
        const Vec3 c((k & 1) ? s.half_extents.x() : -s.half_extents.x(), (k & 2) ? s.half_extents.y() : -s.half_extents.y(),
                     (k & 4) ? s.half_extents.z() : -s.half_extents.z());
        out[static_cast<std::size_t>(k)] = s.local.apply(c);
      }
      count = 8;
      return true;
    case ShapeType::Convex: {
      const int n = s.vertex_count < kMaxHullVertices ? s.vertex_count : kMaxHullVertices;
      for (int i = 0; i < n; ++i) out[static_cast<std::size_t>(i)] = s.local.apply(s.vertices[static_cast<std::size_t>(i)]);
      count = n;
      return n > 0;
    }
    case ShapeType::Cylinder: return false;
  }
  return false;
}

// An upper bound of max over the points of u.(R p + t) for every pose in the
// interval pose P (u in P's outer frame).
double support_bound(const IvPose& P, const std::array<Vec3, kMaxHullVertices>& pts, int count, const Vec3& u) noexcept {
  // w = u^T R as intervals, then u.(R p + t) = w.p + u.t.
  Iv w[3], ut = point(0.0);
  for (std::size_t j = 0; j < 3; ++j) {
    w[j] = u.x() * P.R[0][j] + u.y() * P.R[1][j] + u.z() * P.R[2][j];
  }
  for (std::size_t i = 0; i < 3; ++i) ut = ut + u[static_cast<Eigen::Index>(i)] * P.t[i];
  double best = -1e300;
  for (int k = 0; k < count; ++k) {
    const Vec3& p = pts[static_cast<std::size_t>(k)];
    const double h = (p.x() * w[0] + p.y() * w[1] + p.z() * w[2]).hi;
    best = h > best ? h : best;
  }
  return best + ut.hi;
}

// One pair's proof: the two frame chains below the common ancestor and the
// DOFs that move them (slot: DOF -> box entry; root: their widened ranges).
struct PairSetup {
  const RobotShape* sa = nullptr;
  const RobotShape* sb = nullptr;
  const Chain* ca = nullptr;  // in the proof's scratch
  const Chain* cb = nullptr;
  std::array<int, kMaxDofs> slot{};
  int n = 0;
  Box root;
};

// False when no proof can be made: a chain or DOF out of the robot's
// bounds, an empty range, or more than max_dofs DOFs.
bool set_up(const RobotModel& robot, int a, int b, int max_dofs, ProofScratch& scratch, PairSetup& p) noexcept {
  p.sa = &robot.shapes[static_cast<std::size_t>(a)];
  p.sb = &robot.shapes[static_cast<std::size_t>(b)];
  const int top = common_ancestor(robot, p.sa->frame, p.sb->frame);
  if (!chain_below(robot, p.sa->frame, top, scratch.ca) || !chain_below(robot, p.sb->frame, top, scratch.cb)) return false;
  p.ca = &scratch.ca;
  p.cb = &scratch.cb;
  p.slot.fill(-1);
  p.n = 0;
  for (const Chain* c : {&scratch.ca, &scratch.cb}) {
    for (int k = 0; k < c->count; ++k) {
      const int d = robot.frames[static_cast<std::size_t>(c->frames[static_cast<std::size_t>(k)])].dof;
      if (d >= robot.dof_count) return false;
      if (d < 0 || p.slot[static_cast<std::size_t>(d)] >= 0) continue;
      if (p.n == max_dofs) return false;
      const DofModel& m = robot.dofs[static_cast<std::size_t>(d)];
      if (!(m.lower <= m.upper)) return false;
      const auto sn = static_cast<std::size_t>(p.n);
      p.slot[static_cast<std::size_t>(d)] = p.n;
      p.root.lo[sn] = m.lower - kCullRangeSlack;
      p.root.hi[sn] = m.upper + kCullRangeSlack;
      ++p.n;
    }
  }
  return true;
}

// What a proof decides about one box of the branch and bound.
enum class BoxVerdict { Apart, Meets, Split };

// The branch and bound both proofs share: seeded random witnesses of the
// pair's DOFs first (cheap, and a pair that meets somewhere is kept anyway),
// then boxes, each split at its widest DOF until `decide` proves it apart.
// witness(q): the pair meets at q. decide(box, centre). True: the pair may
// meet (a witness, a box that meets, or out of budget or stack).
template <class Witness, class Decide>
bool branch_and_bound(const PairSetup& p, int a, int b, int max_boxes, std::array<Box, kStack>& stack, Witness witness,
                      Decide decide) noexcept {
  const int n = p.n;
  std::uint64_t state = 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(a * kMaxRobotShapes + b + 1);
  for (int i = 0; i < kWitnessSamples; ++i) {
    std::array<double, kMaxDofs> q{};
    for (int k = 0; k < n; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const double u = static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
      const auto sk = static_cast<std::size_t>(k);
      q[sk] = p.root.lo[sk] + u * (p.root.hi[sk] - p.root.lo[sk]);
    }
    if (witness(q)) return true;
  }
  int depth = 0;
  stack[static_cast<std::size_t>(depth++)] = p.root;
  int evaluated = 0;
  while (depth > 0) {
    const Box box = stack[static_cast<std::size_t>(--depth)];
    if (++evaluated > max_boxes) return true;
    std::array<double, kMaxDofs> mid{};
    for (int k = 0; k < n; ++k) {
      const auto sk = static_cast<std::size_t>(k);
      mid[sk] = 0.5 * (box.lo[sk] + box.hi[sk]);
    }
    const BoxVerdict v = decide(box, mid);
    if (v == BoxVerdict::Apart) continue;
    if (v == BoxVerdict::Meets || n == 0 || depth + 2 > kStack) return true;
    int widest = 0;
    for (int i = 1; i < n; ++i) {
      const auto w = static_cast<std::size_t>(widest), c = static_cast<std::size_t>(i);
      if (box.hi[c] - box.lo[c] > box.hi[w] - box.lo[w]) widest = i;
    }
    const auto w = static_cast<std::size_t>(widest);
    const double half = 0.5 * (box.lo[w] + box.hi[w]);
    Box lower = box, upper = box;
    lower.hi[w] = half;
    upper.lo[w] = half;
    stack[static_cast<std::size_t>(depth++)] = upper;
    stack[static_cast<std::size_t>(depth++)] = lower;
  }
  return false;
}

}  // namespace

bool capsules_may_meet(const RobotModel& robot, int a, int b, double pad, int max_boxes) noexcept {
  ProofScratch& scratch = proof_scratch();
  PairSetup p;
  if (!set_up(robot, a, b, kMaxDofs, scratch, p)) return true;
  const double reach = p.sa->bound_radius + p.sb->bound_radius + pad + kCullDistanceSlack;
  auto meet_at = [&](const std::array<double, kMaxDofs>& q) {
    const Pose pa = chain_pose_at(*p.ca, q, p.slot), pb = chain_pose_at(*p.cb, q, p.slot);
    return segment_segment_distance_sq(pa.apply(p.sa->bound_p0), pa.apply(p.sa->bound_p1), pb.apply(p.sb->bound_p0),
                                       pb.apply(p.sb->bound_p1)) <= reach * reach;
  };
  auto decide = [&](const Box& box, const std::array<double, kMaxDofs>& mid) {
    Iv ba[3], bb[3];
    segment_box(chain_pose(*p.ca, box, p.slot), p.sa->bound_p0, p.sa->bound_p1, ba);
    segment_box(chain_pose(*p.cb, box, p.slot), p.sb->bound_p0, p.sb->bound_p1, bb);
    double gap_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      double g = bb[i].lo - ba[i].hi;
      const double g2 = ba[i].lo - bb[i].hi;
      g = g2 > g ? g2 : g;
      if (g > 0.0) gap_sq += g * g;
    }
    if (gap_sq > reach * reach) return BoxVerdict::Apart;
    // A witness: at the box's centre the capsules meet, so the pair is needed.
    return meet_at(mid) ? BoxVerdict::Meets : BoxVerdict::Split;
  };
  return branch_and_bound(p, a, b, max_boxes, scratch.stack, meet_at, decide);
}

bool shapes_may_meet(const RobotModel& robot, int a, int b, double pad, int max_dofs, int max_boxes) noexcept {
  ProofScratch& scratch = proof_scratch();
  PairSetup p;
  if (!set_up(robot, a, b, max_dofs, scratch, p)) return true;
  int na = 0, nb = 0;
  double ra = 0.0, rb = 0.0;
  if (!core_points(p.sa->shape, scratch.core_a, na, ra) || !core_points(p.sb->shape, scratch.core_b, nb, rb)) return true;
  // What the proof must leave between the inflated shapes: the narrow
  // phase's band (it answers "apart" beyond 1e-7 of the reach) with room,
  // and the distance slack against the interval rounding.
  const double reach = bounding_sphere(p.sa->shape).radius + bounding_sphere(p.sb->shape).radius + pad;
  const double need = 1e-6 * reach + kCullDistanceSlack;
  auto placed_at = [&](const std::array<double, kMaxDofs>& q, PlacedShape& pa, PlacedShape& pb) {
    pa = PlacedShape{&p.sa->shape, chain_pose_at(*p.ca, q, p.slot) * p.sa->shape.local, pad};
    pb = PlacedShape{&p.sb->shape, chain_pose_at(*p.cb, q, p.slot) * p.sb->shape.local, 0.0};
  };
  auto meet_at = [&](const std::array<double, kMaxDofs>& q) {
    PlacedShape pa, pb;
    placed_at(q, pa, pb);
    return shapes_intersect(pa, pb);
  };
  auto decide = [&](const Box& box, const std::array<double, kMaxDofs>& mid) {
    // At the box's centre: a contact is a witness; else the separating
    // direction libccd certifies (or the line of centres) is the axis whose
    // gap is bounded over the whole box.
    PlacedShape pa, pb;
    placed_at(mid, pa, pb);
    Vec3 axis = Vec3::Zero();
    if (shapes_intersect(pa, pb, CcdSettings{}, nullptr, &axis)) return BoxVerdict::Meets;
    if (!(axis.squaredNorm() > 0.0)) {
      axis = pb.pose.apply(bounding_sphere(p.sb->shape).center) - pa.pose.apply(bounding_sphere(p.sa->shape).center);
    }
    const double norm = axis.norm();
    if (!(norm > 0.0) || !std::isfinite(norm)) return BoxVerdict::Split;
    const Vec3 u = axis / norm;
    const double ha = support_bound(chain_pose(*p.ca, box, p.slot), scratch.core_a, na, u) + ra + pad;
    const double hb = support_bound(chain_pose(*p.cb, box, p.slot), scratch.core_b, nb, -u) + rb;
    return -(ha + hb) > need ? BoxVerdict::Apart : BoxVerdict::Split;
  };
  return branch_and_bound(p, a, b, max_boxes, scratch.stack, meet_at, decide);
}

}  // namespace handplan::detail
