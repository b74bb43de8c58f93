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

// The proof's working set (two frame chains and the branch-and-bound stack,
// ~39 KB at the host's capacities) lives in static storage, not on the
// stack, so that the init-time frame stays small on a microcontroller; raw
// bytes, constructed afresh by each proof (no static constructor, nothing in
// .data). capsules_may_meet is therefore not reentrant: robots are
// initialized from one thread (docs/FIRMWARE.md, "Thread model").
constexpr int kStack = 64;
struct ProofScratch {
  Chain ca, cb;
  std::array<Box, kStack> stack{};
};
alignas(ProofScratch) unsigned char g_scratch_bytes[sizeof(ProofScratch)];

}  // namespace

bool capsules_may_meet(const RobotModel& robot, int a, int b, double pad, int max_boxes) noexcept {
  const RobotShape& sa = robot.shapes[static_cast<std::size_t>(a)];
  const RobotShape& sb = robot.shapes[static_cast<std::size_t>(b)];
  const int top = common_ancestor(robot, sa.frame, sb.frame);
  ProofScratch& scratch = *new (g_scratch_bytes) ProofScratch();
  Chain& ca = scratch.ca;
  Chain& cb = scratch.cb;
  if (!chain_below(robot, sa.frame, top, ca) || !chain_below(robot, sb.frame, top, cb)) return true;

  // The DOFs that move either shape relative to the common ancestor.
  std::array<int, kMaxDofs> slot{};
  slot.fill(-1);
  int n = 0;
  Box root;
  for (const Chain* c : {&ca, &cb}) {
    for (int k = 0; k < c->count; ++k) {
      const int d = robot.frames[static_cast<std::size_t>(c->frames[static_cast<std::size_t>(k)])].dof;
      if (d < 0 || d >= robot.dof_count) {
        if (d >= robot.dof_count) return true;
        continue;
      }
      if (slot[static_cast<std::size_t>(d)] >= 0) continue;
      const DofModel& m = robot.dofs[static_cast<std::size_t>(d)];
      if (!(m.lower <= m.upper)) return true;
      slot[static_cast<std::size_t>(d)] = n;
      root.lo[static_cast<std::size_t>(n)] = m.lower - kCullRangeSlack;
      root.hi[static_cast<std::size_t>(n)] = m.upper + kCullRangeSlack;
      ++n;
    }
  }

  const double reach = sa.bound_radius + sb.bound_radius + pad + kCullDistanceSlack;
  auto meet_at = [&](const std::array<double, kMaxDofs>& q) {
    const Pose pa = chain_pose_at(ca, q, slot), pb = chain_pose_at(cb, q, slot);
    return segment_segment_distance_sq(pa.apply(sa.bound_p0), pa.apply(sa.bound_p1), pb.apply(sb.bound_p0),
                                       pb.apply(sb.bound_p1)) <= reach * reach;
  };
  // Witnesses first (cheap, and a pair that meets somewhere is kept anyway):
  // seeded random joint vectors of the pair's DOFs.
  std::uint64_t state = 0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(a * kMaxRobotShapes + b + 1);
  for (int i = 0; i < kWitnessSamples; ++i) {
    std::array<double, kMaxDofs> q{};
    for (int k = 0; k < n; ++k) {
      state = state * 6364136223846793005ULL + 1442695040888963407ULL;
      const double u = static_cast<double>(state >> 11) * (1.0 / 9007199254740992.0);
      const auto sk = static_cast<std::size_t>(k);
      q[sk] = root.lo[sk] + u * (root.hi[sk] - root.lo[sk]);
    }
    if (meet_at(q)) return true;
  }

  std::array<Box, kStack>& stack = scratch.stack;
  int depth = 0;
  stack[static_cast<std::size_t>(depth++)] = root;
  int evaluated = 0;
  while (depth > 0) {
    const Box box = stack[static_cast<std::size_t>(--depth)];
    if (++evaluated > max_boxes) return true;
    Iv ba[3], bb[3];
    segment_box(chain_pose(ca, box, slot), sa.bound_p0, sa.bound_p1, ba);
    segment_box(chain_pose(cb, box, slot), sb.bound_p0, sb.bound_p1, bb);
    double gap_sq = 0.0;
    for (int i = 0; i < 3; ++i) {
      double g = bb[i].lo - ba[i].hi;
      const double g2 = ba[i].lo - bb[i].hi;
      g = g2 > g ? g2 : g;
      if (g > 0.0) gap_sq += g * g;
    }
    if (gap_sq > reach * reach) continue;  // apart in the whole box
    // A witness: at the box's centre the capsules meet, so the pair is needed.
    std::array<double, kMaxDofs> mid{};
    for (int k = 0; k < n; ++k) {
      const auto sk = static_cast<std::size_t>(k);
      mid[sk] = 0.5 * (box.lo[sk] + box.hi[sk]);
    }
    if (meet_at(mid)) return true;
    if (n == 0 || depth + 2 > kStack) return true;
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

}  // namespace handplan::detail
