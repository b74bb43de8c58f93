// The planners' coordinates: the arm joints normalized over their ranges
// ([0,1] each, chain order), then the hand's H PMD-model ("glove") coordinates
// in normalized joint units. Straight lines here are straight lines in joint
// space (the glove -> 13 DOF map is affine), so the local planner's segments
// are the executed ones.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/status.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/robot_model.hpp"
#include "handplan/planner/params.hpp"
#include "handplan/planner/validity.hpp"

namespace handplan {

class PlanningSpace {
 public:
  explicit PlanningSpace(const RobotModel* robot = nullptr) noexcept : robot_(robot) {}
  void bind(const RobotModel* robot) noexcept { robot_ = robot; }
  const RobotModel& robot() const noexcept { return *robot_; }

  int arm_dims() const noexcept { return robot_->arm_dofs; }
  // H glove coordinates; 0 for an arm-only robot (hand_dofs 0).
  int hand_dims() const noexcept { return robot_->hand_dofs == 0 ? 0 : robot_->pmd.dims; }
  int dims() const noexcept { return arm_dims() + hand_dims(); }

  // Planning coordinates -> joint values (rad, arm then the 13 hand DOF if the
  // robot has them). Returns
  // false (q still filled) when a hand DOF leaves its joint range.
  bool to_joints(const DofVector& x, DofVector& q) const noexcept;
  // to_joints for n (1 .. kBatchLanes) points at once, into lanes [0, n) of
  // `batch` (its count set to n), the same bits per lane. Returns the lanes
  // whose hand leaves its joint range, lane i at bit i. One pass per DOF
  // without the per-point vector copies.
  std::uint32_t to_joint_lanes(const DofVector* xs, int n, JointBatch& batch) const noexcept;
  // The 13 hand DOF, normalized, for planning coordinates x.
  void hand_normalized(const DofVector& x, HandVector& hand) const noexcept;
  // Joint values -> planning coordinates. OutOfRange / NotInPmdMap (with the
  // offending DOF index in *bad_dof) / InvalidArgument for NaN or infinities.
  Status from_joints(const DofVector& q, DofVector& x, int* bad_dof = nullptr) const noexcept;
  // Length of the segment a-b in normalized joint units over the arm joints and
  // the 13 hand DOF (path_length, docs/FORMATS.md).
  double joint_distance(const DofVector& a, const DofVector& b) const noexcept;

 private:
  const RobotModel* robot_;
};

// Why a configuration was rejected.
enum class Rejection : std::uint8_t { None, JointRange, HandSelf, ArmSelf, Scene };
inline constexpr int kRejectionKinds = 5;
const char* rejection_name(Rejection r) noexcept;

// What a caller already knows of the hand's self-collision (among the hand's
// own shapes; the arm does not change it), so that a check need not redo it.
enum class HandSelfVerdict : std::int8_t {
  Unknown,    // not known: the check tests the hand's self pairs
  Free,       // known free: the check skips the hand's self pairs
  Colliding,  // known colliding: rejected as HandSelf without any geometry
};

// Counts of rejections and the most frequent colliding pairs (per shape pair
// for self, per shape x obstacle for the scene).
struct RejectionStats {
  std::array<std::int64_t, kRejectionKinds> by_reason{};
  std::array<std::int32_t, kMaxRobotShapes * kMaxObstacles> scene_pairs{};
  std::array<std::int32_t, kMaxRobotShapes * kMaxRobotShapes> self_pairs{};
  void clear() noexcept { *this = RejectionStats{}; }
  void note(Rejection why, const Contact& c) noexcept;
  // The most frequent scene (or self) pair: a = robot shape, b = obstacle (or
  // shape), the lowest index among equals; count 0 if none. Kept up to date
  // by note(), so that asking costs nothing.
  Contact most_frequent(ContactKind kind, std::int32_t* count) const noexcept;

 private:
  // Index into scene_pairs / self_pairs of the most frequent pair (-1: none).
  int top_scene_ = -1, top_self_ = -1;
};

// Validity of planning configurations: joint ranges, then the scene, the
// arm's self-collision, and the hand's (optionally answered from a cache by
// the caller). Counts every check.
class ConfigChecker {
 public:
  Status init(const RobotModel* robot, const Scene* scene) noexcept;
  Status set_scene(const Scene* scene) noexcept { return world_.set_scene(scene); }
  // The check the next queries use (PlannerParams::checker).
  void use(CheckerKind kind) noexcept { kind_ = kind; }
  CheckerKind kind() const noexcept { return kind_; }

  // One configuration (the one-configuration check, whatever the kind: a
  // batch of one costs more). hand_self: what is known of the hand's
  // self-collision at x (HandSelfVerdict).
  bool valid(const DofVector& x, Rejection* why = nullptr, Contact* contact = nullptr,
             HandSelfVerdict hand_self = HandSelfVerdict::Unknown) noexcept;
  // n configurations (n > 0) in the order given, for an edge: with the
  // batched check, kBatchLanes at a time, stopping after the first batch in
  // which one is invalid (every configuration of the batches evaluated
  // counts; first_invalid is the lowest invalid one found in that batch);
  // with the reference check, one at a time up to the first invalid one.
  BatchVerdict valid_batch(const DofVector* xs, int n) noexcept;
  // n configurations (1 .. kBatchLanes), every one decided, for samplers
  // that draw a batch: lane i's verdict, reason and contact are valid()'s
  // for xs[i] (the batched check's EveryLane mode, or valid() one at a time
  // with the reference check). Each of the n counts as a check. hand_self:
  // null, or lane i's HandSelfVerdict at hand_self[i] (valid()'s argument).
  struct LaneVerdicts {
    std::uint32_t valid = 0;  // lane i at bit i
    std::array<Rejection, kBatchLanes> why{};
    std::array<Contact, kBatchLanes> contact{};
  };
  void valid_lanes(const DofVector* xs, int n, LaneVerdicts& out,
                   const HandSelfVerdict* hand_self = nullptr) noexcept;
  // An extension's new configuration and the first points of its segment in
  // one batch (n in 1 .. kBatchLanes): xs[0] is decided as valid(xs[0])
  // decides it (false, its reason into *why and first contact into *contact
  // when it is invalid); while it is valid, xs[1 .. n-1] are decided as
  // valid_batch decides them (*rest: their verdict, indices from 1). The
  // batched check evaluates the n together (BatchMode::LeadLane); the
  // reference check one at a time. Every configuration evaluated counts.
  bool valid_lead(const DofVector* xs, int n, Rejection* why, Contact* contact, BatchVerdict* rest) noexcept;
  // The hand alone (self-collision among hand shapes): arm-independent.
  bool hand_self_valid(const DofVector& x, Contact* contact = nullptr) noexcept;

  const PlanningSpace& space() const noexcept { return space_; }
  CollisionWorld& world() noexcept { return world_; }
  // The reason valid() gives for a colliding configuration with this first contact.
  Rejection rejection_of(const Contact& c) const noexcept;
  std::int64_t checks() const noexcept { return checks_; }
  void reset_counters() noexcept { checks_ = 0; }

 private:
  PlanningSpace space_;
  CollisionWorld world_;
  // valid()'s verdict without counting the check.
  bool decide(const DofVector& x, Rejection* why, Contact* contact, HandSelfVerdict hand_self) noexcept;

  CheckerKind kind_ = CheckerKind::Batched;
  FramePoses poses_;
  DofVector q_;
  JointBatch batch_;
  std::int64_t checks_ = 0;
};

}  // namespace handplan
