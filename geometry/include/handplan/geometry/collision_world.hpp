// The collision world: one robot against a fixed-capacity scene, plus the
// robot's self-collision. A check can say which pair collided (names via the
// robot's shapes and the scene's obstacles).
//
// Robot shapes are inflated by robot.scene_padding against the scene only;
// self-collision uses the unpadded, tight shapes (adjacent SAH fingers are
// ~4 mm apart). Self pairs whose two frames both lie in the palm's subtree do
// not depend on the arm ("hand pairs"): the planner caches their verdict per
// hand sample.
#pragma once

#include <array>
#include <cstdint>

#include "handplan/config/capacities.hpp"
#include "handplan/config/status.hpp"
#include "handplan/geometry/batch_kinematics.hpp"
#include "handplan/geometry/collision.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/geometry/robot_model.hpp"

namespace handplan {

struct Obstacle {
  Name name;
  Shape shape;   // shape.local: pose in the world
};

struct Scene {
  int count = 0;
  std::array<Obstacle, kMaxObstacles> obstacles{};
};

enum class ContactKind : std::uint8_t { None, Self, Scene };

// What a failed check hit: robot shape `a` against robot shape `b` (Self) or
// obstacle `b` (Scene).
struct Contact {
  ContactKind kind = ContactKind::None;
  int a = -1;
  int b = -1;
};

struct ShapePair {
  std::int16_t a = -1;
  std::int16_t b = -1;
};

// How far a batched check goes (CollisionWorld::batch_free).
enum class BatchMode : std::uint8_t {
  AnyCollision,  // stop at the first lane proven colliding (an edge check)
  EveryLane,     // a verdict and first contact for every lane (a batch of samples)
  // Lane 0 decided as EveryLane decides it, the others as AnyCollision: the
  // batch stops at lane 0's first contact, and a contact in another lane
  // closes every lane but lane 0 (an extension's new configuration and the
  // first points of its segment).
  LeadLane,
};

// What a batched check found. Every lane in use was evaluated (its forward
// kinematics and broad phase computed) and counts as one check.
struct BatchResult {
  int evaluated = 0;
  std::uint32_t colliding = 0;                 // bit i: lane i collides
  std::array<Contact, kBatchLanes> contact{};  // per colliding lane: its first contact
  int first_colliding() const noexcept {
    for (int i = 0; i < kBatchLanes; ++i) {
      if ((colliding >> i) & 1u) return i;
    }
    return -1;
  }
};

class CollisionWorld {
 public:
  // Binds the robot and the scene (both must outlive the world) and builds the
  // self-collision pair lists. InvalidArgument for null pointers or an
  // inconsistent model; CapacityExhausted if the pair lists overflow.
  Status init(const RobotModel* robot, const Scene* scene) noexcept;
  // Replace the scene (same robot).
  Status set_scene(const Scene* scene) noexcept;

  const RobotModel& robot() const noexcept { return *robot_; }
  const Scene& scene() const noexcept { return *scene_; }

  // Everything: forward kinematics, then the scene, the arm's self pairs and
  // the hand's; the contact reported is the first found in that order.
  bool config_free(const DofVector& q, Contact* contact = nullptr) noexcept;
  // Everything on poses computed by forward_kinematics(); the hand's self pairs
  // only when check_hand_self (a caller that knows the verdict skips them).
  // `in_ranges`: the poses come from a q with within_ranges(q); then only the
  // self pairs that can meet somewhere in the joint ranges are tested (the
  // others are proven apart at init: same verdicts, docs/PERFORMANCE.md).
  bool poses_free(const FramePoses& poses, bool check_hand_self, Contact* contact = nullptr,
                  bool in_ranges = false) noexcept;
  // The parts, on poses computed by forward_kinematics().
  bool hand_self_free(const FramePoses& poses, Contact* contact = nullptr, bool in_ranges = false) noexcept;
  bool arm_self_free(const FramePoses& poses, Contact* contact = nullptr, bool in_ranges = false) noexcept;
  bool scene_free(const FramePoses& poses, Contact* contact = nullptr) noexcept;

  // Is every DOF of q inside its range (widened by 1e-6 rad), so that the
  // culled self-pair lists apply?
  bool within_ranges(const DofVector& q) const noexcept;
  // forward_kinematics() of the bound robot, bit for bit, with the constant
  // parts of each frame's pose computed once at init.
  void forward(const DofVector& q, FramePoses& out) const noexcept;

  // Batched: the lanes [0, batch.count) of `batch` at once, structure of
  // arrays and SIMD from forward kinematics through the broad phase, the
  // exact narrow phase per lane for the pairs the bounds cannot decide
  // (docs/COLLISION.md, "Batched checks"). The verdicts and first contacts
  // are config_free's wherever a pair is farther than ~1e-9 m from contact
  // (the poses differ from config_free's by rounding: simd::sincos, the
  // rewritten tree). Lanes outside the joint ranges take config_free. The
  // rows of the lanes past `count` in the last SIMD group are overwritten
  // (padding). skip_hand_self, bit i: lane i's hand self pairs are known free.
  void batch_free(JointBatch& batch, BatchMode mode, std::uint32_t skip_hand_self, BatchResult& out) noexcept;
  // One configuration through the batched path (a batch of one lane).
  bool config_free_batched(const DofVector& q, Contact* contact = nullptr) noexcept;

  // First frame index of the hand (the palm's first child); frames before it
  // depend on the arm DOF only.
  int first_hand_frame() const noexcept { return first_hand_frame_; }
  int hand_pair_count() const noexcept { return hand_pair_count_; }
  int arm_pair_count() const noexcept { return arm_pair_count_; }
  const ShapePair& hand_pair(int i) const noexcept { return hand_pairs_[static_cast<std::size_t>(i)]; }
  const ShapePair& arm_pair(int i) const noexcept { return arm_pairs_[static_cast<std::size_t>(i)]; }
  // The pairs left after the init-time proof (the ones that can meet).
  int hand_live_count() const noexcept { return hand_live_count_; }
  int arm_live_count() const noexcept { return arm_live_count_; }
  const ShapePair& hand_live(int i) const noexcept { return hand_live_[static_cast<std::size_t>(i)]; }
  const ShapePair& arm_live(int i) const noexcept { return arm_live_[static_cast<std::size_t>(i)]; }

  // false: the reference path (every self pair, no shortcuts before the
  // narrow phase): the tests compare it with the default on random sweeps.
  bool fast_paths = true;
  CollisionStats stats;          // narrow-phase counters, accumulated
  std::uint64_t checks = 0;      // config_free calls

 private:
  // World pose of every shape and its broad-phase capsule, once per check.
  void place_shapes(const FramePoses& poses) noexcept;
  // A separating direction found last time for a pair (world frame, float:
  // any direction is a valid candidate, its precision does not matter).
  struct AxisHint {
    float x = 0.0f, y = 0.0f, z = 0.0f;
  };
  bool pair_free(int sa, int sb, AxisHint* hint) noexcept;
  bool pairs_free(const ShapePair* pairs, int count, AxisHint* hints, Contact* contact) noexcept;
  // The narrow phase of a pair that passed the broad phase; with a hint, a
  // separating axis is tried first (the hint, then the line of centres).
  bool narrow_intersect(const PlacedShape& a, const Vec3& centre_a, const PlacedShape& b, const Vec3& centre_b,
                        AxisHint* hint) noexcept;
  // Batched stages (collision_batch.cpp).
  Status bind_batch() noexcept;
  void place_lanes(int lanes) noexcept;
  PlacedShape placed_lane(int shape, int lane, double margin) const noexcept;
  // The narrow phase of one pair (robot shape a against robot shape b, or
  // obstacle b when `scene`) in the candidate lanes: the colliding lanes
  // (with AnyCollision, at most the first).
  std::uint32_t narrow_lanes(int a, int b, bool scene, std::uint32_t candidates, AxisHint* hint, BatchMode mode) noexcept;
  struct NarrowPair {
    std::size_t ia = 0, ib = 0;
    bool scene = false;
    const Shape* sa = nullptr;
    const Shape* sb = nullptr;
    double ma = 0.0;          // a's margin (the padding)
    double band_reach = 0.0;  // separated_along's band times the pair's reach
    const PoseLanes* frame_a = nullptr;
    const PoseLanes* frame_b = nullptr;  // null for an obstacle
  };
  std::uint32_t axis_proves_apart(const NarrowPair& p, std::uint32_t lanes, const Vec3& u) const noexcept;
  // near_obstacle_ for this check's lanes.
  void near_obstacles(int lanes, std::uint32_t open) noexcept;
  // A stage over pairs; returns true when the check is over (AnyCollision found one).
  bool scene_lanes(int lanes, std::uint32_t& open, BatchMode mode, BatchResult& out) noexcept;
  bool self_lanes(const ShapePair* pairs, int count, AxisHint* hints, int lanes, std::uint32_t open_mask,
                  std::uint32_t& open, BatchMode mode, BatchResult& out) noexcept;
  bool hand_self_placed(Contact* contact, bool in_ranges) noexcept;
  bool arm_self_placed(Contact* contact, bool in_ranges) noexcept;
  void near_obstacles_placed() noexcept;
  bool scene_pair_touches(int a, int o) noexcept;
  bool scene_placed(Contact* contact) noexcept;

  const RobotModel* robot_ = nullptr;
  const Scene* scene_ = nullptr;
  int first_hand_frame_ = 0;
  int hand_pair_count_ = 0;
  int arm_pair_count_ = 0;
  std::array<ShapePair, kMaxSelfPairs> hand_pairs_{};
  std::array<ShapePair, kMaxSelfPairs> arm_pairs_{};
  // The same lists without the pairs proven never to meet within the ranges.
  int hand_live_count_ = 0;
  int arm_live_count_ = 0;
  std::array<ShapePair, kMaxSelfPairs> hand_live_{};
  std::array<ShapePair, kMaxSelfPairs> arm_live_{};
  std::array<double, kMaxDofs> range_lo_{}, range_hi_{};
  // Per frame, for forward(): cos/sin of alpha, whether `pre` is the identity,
  // and the whole local pose of a frame without a DOF.
  struct FrameTrig {
    double ca = 1.0, sa = 0.0;
    bool pre_identity = false;
    bool fixed = false;
    Pose local;
  };
  std::array<FrameTrig, kMaxFrames> trig_{};
  bool proof_valid_ = false;
  std::uint64_t proof_fingerprint_ = 0;
  std::array<AxisHint, kMaxSelfPairs> hand_hints_{}, arm_hints_{};   // per live pair
  std::array<AxisHint, kMaxRobotShapes * kMaxObstacles> scene_hints_{};
  std::array<BoundingSphere, kMaxRobotShapes> robot_bounds_{};    // in shape frames
  std::array<BoundingSphere, kMaxObstacles> obstacle_bounds_{};   // in the world
  std::array<Vec3, kMaxObstacles> obstacle_box_center_{};         // an AABB in each obstacle's own frame
  std::array<Vec3, kMaxObstacles> obstacle_box_half_{};
  std::array<bool, kMaxRobotShapes> local_identity_{};              // shape.local is the identity
  std::array<double, kMaxRobotShapes> capsule_reach_{};           // half length + radius of each bound capsule
  // Per check: shape poses and bound capsules in the world.
  std::array<Pose, kMaxRobotShapes> shape_world_{};
  std::array<Vec3, kMaxRobotShapes> bound_w0_{}, bound_w1_{};
  std::array<Vec3, kMaxRobotShapes> box_lo_{}, box_hi_{};          // world boxes of the bound capsules
  std::array<Vec3, kMaxObstacles> world_lo_{}, world_hi_{};        // world boxes of the obstacles
  FramePoses poses_;
  // Batched checks: the rewritten tree, each shape's pose and bound capsule
  // in its frame's internal frame, and per lane the frames' internal world
  // poses and each bound capsule's ends and world box.
  BatchKinematics batch_kin_;
  std::array<Pose, kMaxRobotShapes> batch_local_{};
  std::array<bool, kMaxRobotShapes> batch_local_identity_{};
  std::array<Vec3, kMaxRobotShapes> batch_p0_{}, batch_p1_{};
  struct CapsuleLanes {
    alignas(32) std::array<LaneRow, 12> m{};  // rows: p0 xyz, p1 xyz, box lo xyz, box hi xyz
  };
  // The frames whose subtree boxes cull the scene pairs (bind_batch): the
  // roots and the heads of branches (a finger's first frame, say); a frame
  // inside a chain mostly repeats its neighbour's test. cull_of_[f]: the
  // nearest of them at or above frame f (an index into the lists below);
  // cull_parent_[c]: the next one above c, -1 at the top. Parents precede
  // children in these lists, as in the robot's frames.
  int cull_count_ = 0;
  std::array<std::int8_t, kMaxFrames> cull_of_{};
  std::array<std::int8_t, kMaxFrames> cull_parent_{};
  // The one-configuration check's: each cull frame's world box and the
  // obstacles near it (bit o: obstacle o).
  std::array<Vec3, kMaxFrames> cull_lo_{}, cull_hi_{};
  std::array<std::uint64_t, kMaxFrames> cull_near_{};
  // Per check and lane: each cull frame's world box over the bound capsules
  // on it and below it (rows lo xyz, hi xyz), and the lanes in which that box
  // may touch each obstacle (bit i: lane i).
  struct BoxLanes {
    alignas(32) std::array<LaneRow, 6> m{};
  };
  std::array<BoxLanes, kMaxFrames> subtree_box_{};
  std::array<std::uint32_t, kMaxFrames * kMaxObstacles> near_obstacle_{};
  std::array<std::uint64_t, kMaxFrames> near_any_{};  // bit o: obstacle o is near in some lane
  static_assert(kMaxObstacles <= 64, "near_any_ holds one bit per obstacle");
  std::array<PoseLanes, kMaxFrames> frame_lanes_{};
  std::array<CapsuleLanes, kMaxRobotShapes> capsule_lanes_{};
  JointBatch single_;  // config_free_batched's batch of one
};

// Is frame `f` the frame `root` or one of its descendants?
bool frame_in_subtree(const RobotModel& robot, int f, int root) noexcept;
// Is the pair of frames exempt from self-collision?
bool frames_allowed(const RobotModel& robot, int fa, int fb) noexcept;

}  // namespace handplan
