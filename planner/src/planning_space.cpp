#include "handplan/planner/planning_space.hpp"

#include <cmath>

namespace handplan {

bool PlanningSpace::to_joints(const DofVector& x, DofVector& q) const noexcept {
  const RobotModel& r = *robot_;
  q.resize(r.dof_count);
  for (int i = 0; i < r.arm_dofs; ++i) q[i] = denormalize(r.dofs[static_cast<std::size_t>(i)], x[i]);
  if (r.hand_dofs == 0) return true;  // an arm-only robot: no hand coordinates
  HandVector hand;
  hand_normalized(x, hand);
  bool inside = true;
  for (int d = 0; d < kHandDofs; ++d) {
    // A hair of slack: start and goal postures on a joint limit map back there with rounding.
    inside = inside && hand[d] >= -1e-12 && hand[d] <= 1.0 + 1e-12;
    q[r.arm_dofs + d] = denormalize(r.dofs[static_cast<std::size_t>(r.arm_dofs + d)], hand[d]);
  }
  return inside;
}

static_assert(kBatchLanes <= 32, "to_joint_lanes keeps one bit per lane in 32 bits");

std::uint32_t PlanningSpace::to_joint_lanes(const DofVector* xs, int n, JointBatch& batch) const noexcept {
  const RobotModel& r = *robot_;
  batch.count = n;
  for (int i = 0; i < r.arm_dofs; ++i) {
    const DofModel& dof = r.dofs[static_cast<std::size_t>(i)];
    LaneRow& row = batch.q[static_cast<std::size_t>(i)];
    for (int l = 0; l < n; ++l) row[static_cast<std::size_t>(l)] = denormalize(dof, xs[l][i]);
  }
  if (r.hand_dofs == 0) return 0u;
  // to_joints' arithmetic per lane: hand_from_glove, the range test with its
  // slack, then denormalize.
  std::uint32_t outside = 0;
  const PmdModel& pmd = r.pmd;
  for (int d = 0; d < kHandDofs; ++d) {
    const auto i = static_cast<std::size_t>(d);
    const int c = pmd.coordinate[i];
    const DofModel& dof = r.dofs[static_cast<std::size_t>(r.arm_dofs + d)];
    LaneRow& row = batch.q[static_cast<std::size_t>(r.arm_dofs + d)];
    for (int l = 0; l < n; ++l) {
      const double hand = pmd.offset[i] + (c >= 0 ? pmd.gain[i] * xs[l][r.arm_dofs + c] : 0.0);
      if (!(hand >= -1e-12 && hand <= 1.0 + 1e-12)) outside |= 1u << l;
      row[static_cast<std::size_t>(l)] = denormalize(dof, hand);
    }
  }
  return outside;
}

void PlanningSpace::hand_normalized(const DofVector& x, HandVector& hand) const noexcept {
  const int a = robot_->arm_dofs;
  const PmdVector glove = x.segment(a, robot_->pmd.dims);
  hand_from_glove(robot_->pmd, glove, hand);
}

Status PlanningSpace::from_joints(const DofVector& q, DofVector& x, int* bad_dof) const noexcept {
  const RobotModel& r = *robot_;
  if (bad_dof != nullptr) *bad_dof = -1;
  if (q.size() != r.dof_count) return Status::InvalidArgument;
  for (int i = 0; i < r.dof_count; ++i) {
    if (!std::isfinite(q[i])) {
      if (bad_dof != nullptr) *bad_dof = i;
      return Status::InvalidArgument;
    }
    const DofModel& d = r.dofs[static_cast<std::size_t>(i)];
    const double slack = 1e-9 * (d.upper - d.lower);
    if (q[i] < d.lower - slack || q[i] > d.upper + slack) {
      if (bad_dof != nullptr) *bad_dof = i;
      return Status::OutOfRange;
    }
  }
  x.resize(dims());
  for (int i = 0; i < r.arm_dofs; ++i) x[i] = normalize(r.dofs[static_cast<std::size_t>(i)], q[i]);
  if (r.hand_dofs == 0) return Status::Ok;
  HandVector hand;
  for (int d = 0; d < kHandDofs; ++d) hand[d] = normalize(r.dofs[static_cast<std::size_t>(r.arm_dofs + d)], q[r.arm_dofs + d]);
  PmdVector glove;
  int broken = -1;
  const Status st = glove_from_hand(r.pmd, hand, glove, &broken);
  if (st != Status::Ok) {
    if (bad_dof != nullptr) *bad_dof = broken >= 0 ? r.arm_dofs + broken : -1;
    return st;
  }
  x.segment(r.arm_dofs, r.pmd.dims) = glove;
  return Status::Ok;
}

double PlanningSpace::joint_distance(const DofVector& a, const DofVector& b) const noexcept {
  const int n = robot_->arm_dofs;
  double sum = (a.head(n) - b.head(n)).squaredNorm();
  if (robot_->hand_dofs == 0) return std::sqrt(sum);
  HandVector ha, hb;
  hand_normalized(a, ha);
  hand_normalized(b, hb);
  sum += (ha - hb).squaredNorm();
  return std::sqrt(sum);
}

const char* rejection_name(Rejection r) noexcept {
  switch (r) {
    case Rejection::None: return "none";
    case Rejection::JointRange: return "joint_range";
    case Rejection::HandSelf: return "hand_self_collision";
    case Rejection::ArmSelf: return "arm_self_collision";
    case Rejection::Scene: return "scene_collision";
  }
  return "unknown";
}

namespace {
// Counts one more for pair i and keeps `top` the lowest index of the largest
// count: only pair i's count changed, and counts only grow.
void count_pair(std::int32_t* counts, std::size_t i, int& top) noexcept {
  const std::int32_t c = ++counts[i];
  const int index = static_cast<int>(i);
  if (top < 0 || c > counts[static_cast<std::size_t>(top)] || (c == counts[static_cast<std::size_t>(top)] && index < top)) {
    top = index;
  }
}
}  // namespace

void RejectionStats::note(Rejection why, const Contact& c) noexcept {
  by_reason[static_cast<std::size_t>(why)] += 1;
  if (c.a < 0 || c.b < 0) return;
  if (c.kind == ContactKind::Scene) {
    count_pair(scene_pairs.data(), static_cast<std::size_t>(c.a * kMaxObstacles + c.b), top_scene_);
  } else if (c.kind == ContactKind::Self) {
    count_pair(self_pairs.data(), static_cast<std::size_t>(c.a * kMaxRobotShapes + c.b), top_self_);
  }
}

Contact RejectionStats::most_frequent(ContactKind kind, std::int32_t* count) const noexcept {
  Contact best;
  std::int32_t best_count = 0;
  if (kind == ContactKind::Scene && top_scene_ >= 0) {
    best_count = scene_pairs[static_cast<std::size_t>(top_scene_)];
    best = Contact{ContactKind::Scene, top_scene_ / kMaxObstacles, top_scene_ % kMaxObstacles};
  } else if (kind == ContactKind::Self && top_self_ >= 0) {
    best_count = self_pairs[static_cast<std::size_t>(top_self_)];
    best = Contact{ContactKind::Self, top_self_ / kMaxRobotShapes, top_self_ % kMaxRobotShapes};
  }
  if (count != nullptr) *count = best_count;
  return best;
}

Status ConfigChecker::init(const RobotModel* robot, const Scene* scene) noexcept {
  if (robot == nullptr || scene == nullptr) return Status::InvalidArgument;
  space_.bind(robot);
  checks_ = 0;
  return world_.init(robot, scene);
}

bool ConfigChecker::hand_self_valid(const DofVector& x, Contact* contact) noexcept {
  space_.to_joints(x, q_);
  world_.forward(q_, poses_);
  return world_.hand_self_free(poses_, contact, world_.within_ranges(q_));
}

bool ConfigChecker::valid(const DofVector& x, Rejection* why, Contact* contact, HandSelfVerdict hand_self) noexcept {
  ++checks_;
  return decide(x, why, contact, hand_self);
}

bool ConfigChecker::decide(const DofVector& x, Rejection* why, Contact* contact, HandSelfVerdict hand_self) noexcept {
  Contact local;
  Contact* c = contact != nullptr ? contact : &local;
  *c = Contact{};
  auto reject = [&](Rejection r) {
    if (why != nullptr) *why = r;
    return false;
  };
  if (!space_.to_joints(x, q_)) return reject(Rejection::JointRange);
  if (hand_self == HandSelfVerdict::Colliding) {
    ++world_.checks;
    return reject(Rejection::HandSelf);
  }
  // One configuration: the one-configuration check in both kinds (a batch of
  // one costs more than it: docs/COLLISION.md, "Batched checks").
  world_.forward(q_, poses_);
  ++world_.checks;
  const bool free = world_.poses_free(poses_, hand_self == HandSelfVerdict::Unknown, c, world_.within_ranges(q_));
  if (!free) return reject(rejection_of(*c));
  if (why != nullptr) *why = Rejection::None;
  return true;
}

Rejection ConfigChecker::rejection_of(const Contact& c) const noexcept {
  if (c.kind == ContactKind::Scene) return Rejection::Scene;
  const RobotModel& r = space_.robot();
  const bool hand_pair = r.shapes[static_cast<std::size_t>(c.a)].hand && r.shapes[static_cast<std::size_t>(c.b)].hand;
  return hand_pair ? Rejection::HandSelf : Rejection::ArmSelf;
}

void ConfigChecker::valid_lanes(const DofVector* xs, int n, LaneVerdicts& out,
                                const HandSelfVerdict* hand_self) noexcept {
  out = LaneVerdicts{};
  if (n <= 0) return;
  if (n > kBatchLanes) n = kBatchLanes;
  auto verdict_of = [hand_self](int l) {
    return hand_self != nullptr ? hand_self[l] : HandSelfVerdict::Unknown;
  };
  if (kind_ == CheckerKind::Reference) {
    for (int l = 0; l < n; ++l) {
      const auto i = static_cast<std::size_t>(l);
      if (valid(xs[l], &out.why[i], &out.contact[i], verdict_of(l))) out.valid |= 1u << l;
    }
    return;
  }
  checks_ += n;
  // As in valid(): a hand outside its ranges is JointRange without a
  // collision check, a hand known to collide with itself HandSelf without
  // geometry; the other lanes move down into a batch of their own, those
  // whose hand is known free skipping the hand's self pairs.
  const std::uint32_t outside = space_.to_joint_lanes(xs, n, batch_);
  std::array<int, kBatchLanes> lane_of{};
  std::uint32_t skip_hand_self = 0;
  int k = 0;
  for (int l = 0; l < n; ++l) {
    const auto i = static_cast<std::size_t>(l);
    if ((outside >> l) & 1u) {
      out.why[i] = Rejection::JointRange;
      continue;
    }
    const HandSelfVerdict known = verdict_of(l);
    if (known == HandSelfVerdict::Colliding) {
      ++world_.checks;
      out.why[i] = Rejection::HandSelf;
      continue;
    }
    if (known == HandSelfVerdict::Free) skip_hand_self |= 1u << k;
    if (k != l) {
      for (int d = 0; d < space_.robot().dof_count; ++d) {
        batch_.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(k)] = batch_.q[static_cast<std::size_t>(d)][i];
      }
    }
    lane_of[static_cast<std::size_t>(k++)] = l;
  }
  batch_.count = k;
  if (k == 0) return;
  BatchResult r;
  world_.batch_free(batch_, BatchMode::EveryLane, skip_hand_self, r);
  for (int j = 0; j < k; ++j) {
    const int l = lane_of[static_cast<std::size_t>(j)];
    const auto i = static_cast<std::size_t>(l);
    if ((r.colliding >> j) & 1u) {
      out.contact[i] = r.contact[static_cast<std::size_t>(j)];
      out.why[i] = rejection_of(out.contact[i]);
    } else {
      out.valid |= 1u << l;
    }
  }
}

BatchVerdict ConfigChecker::valid_batch(const DofVector* xs, int n) noexcept {
  BatchVerdict v;
  if (kind_ == CheckerKind::Reference || n <= 0) {
    for (int i = 0; i < n; ++i) {
      ++v.evaluated;
      if (!valid(xs[i])) {
        v.first_invalid = i;
        return v;
      }
    }
    return v;
  }
  for (int first = 0; first < n; first += kBatchLanes) {
    const int count = n - first < kBatchLanes ? n - first : kBatchLanes;
    v.evaluated += count;
    checks_ += count;
    // A configuration outside the hand's joint ranges is invalid without a collision check.
    const std::uint32_t outside = space_.to_joint_lanes(xs + first, count, batch_);
    if (outside != 0u) {
      const int out_of_range = __builtin_ctz(outside);
      world_.checks += static_cast<std::uint64_t>(count);
      v.first_invalid = first + out_of_range;
      v.prefix_valid = false;
      return v;
    }
    BatchResult r;
    world_.batch_free(batch_, BatchMode::AnyCollision, 0u, r);
    if (r.colliding != 0u) {
      v.first_invalid = first + r.first_colliding();
      v.prefix_valid = false;
      return v;
    }
  }
  return v;
}

bool ConfigChecker::valid_lead(const DofVector* xs, int n, Rejection* why, Contact* contact,
                               BatchVerdict* rest) noexcept {
  *rest = BatchVerdict{};
  if (n > kBatchLanes) n = kBatchLanes;
  if (kind_ == CheckerKind::Reference || n <= 1) {
    rest->evaluated = 1;
    if (!valid(xs[0], why, contact)) return false;
    if (n <= 1) return true;
    const BatchVerdict v = valid_batch(xs + 1, n - 1);
    rest->evaluated += v.evaluated;
    rest->first_invalid = v.first_invalid < 0 ? -1 : v.first_invalid + 1;
    rest->prefix_valid = v.prefix_valid;
    return true;
  }
  rest->evaluated = n;
  checks_ += n;
  Contact local;
  Contact* c = contact != nullptr ? contact : &local;
  *c = Contact{};
  const std::uint32_t outside = space_.to_joint_lanes(xs, n, batch_);
  if (outside != 0u) {
    // As valid_batch: a point outside the hand's ranges is invalid without a
    // collision check; the lead is then decided alone, as valid() decides it.
    world_.checks += static_cast<std::uint64_t>(n - 1);
    if ((outside & 1u) != 0u) {
      if (why != nullptr) *why = Rejection::JointRange;
      return false;
    }
    rest->first_invalid = __builtin_ctz(outside);
    rest->prefix_valid = false;
    return decide(xs[0], why, c, HandSelfVerdict::Unknown);
  }
  BatchResult r;
  world_.batch_free(batch_, BatchMode::LeadLane, 0u, r);
  if ((r.colliding & 1u) != 0u) {
    *c = r.contact[0];
    if (why != nullptr) *why = rejection_of(*c);
    return false;
  }
  if (why != nullptr) *why = Rejection::None;
  if (r.colliding != 0u) {
    rest->first_invalid = r.first_colliding();
    rest->prefix_valid = false;
  }
  return true;
}

}  // namespace handplan
