#include "handplan/geometry/collision_world.hpp"

#include <cmath>

namespace handplan {
namespace {

// Squared distance from point x to segment [p0, p1].
double point_segment_distance_sq(const Vec3& x, const Vec3& p0, const Vec3& p1) noexcept {
  const Vec3 d = p1 - p0;
  const double len_sq = d.squaredNorm();
  double t = len_sq > 0.0 ? (x - p0).dot(d) / len_sq : 0.0;
  t = t < 0.0 ? 0.0 : (t > 1.0 ? 1.0 : t);
  return (p0 + t * d - x).squaredNorm();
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
  return set_scene(scene);
}

Status CollisionWorld::set_scene(const Scene* scene) noexcept {
  if (scene == nullptr || scene->count < 0 || scene->count > kMaxObstacles) return Status::InvalidArgument;
  scene_ = scene;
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
  }
  return Status::Ok;
}

void CollisionWorld::place_shapes(const FramePoses& poses) noexcept {
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto i = static_cast<std::size_t>(a);
    const RobotShape& rs = robot_->shapes[i];
    const Pose& frame = poses.world[static_cast<std::size_t>(rs.frame)];
    shape_world_[i] = frame * rs.shape.local;
    bound_w0_[i] = frame.apply(rs.bound_p0);
    bound_w1_[i] = frame.apply(rs.bound_p1);
  }
}

bool CollisionWorld::pair_free(int a, int b) noexcept {
  const auto ia = static_cast<std::size_t>(a), ib = static_cast<std::size_t>(b);
  const RobotShape& sa = robot_->shapes[ia];
  const RobotShape& sb = robot_->shapes[ib];
  // Self pairs keep a small clearance (robot.self_padding) between the planner's samples.
  const double pad = robot_->self_padding;
  // Broad phase: the capsules' bounding spheres, then the capsules themselves.
  const double sphere_reach = capsule_reach_[ia] + capsule_reach_[ib] + pad;
  if ((0.5 * (bound_w0_[ia] + bound_w1_[ia]) - 0.5 * (bound_w0_[ib] + bound_w1_[ib])).squaredNorm() >
      sphere_reach * sphere_reach) {
    ++stats.bound_rejects;
    return true;
  }
  const double reach = sa.bound_radius + sb.bound_radius + pad;
  if (segment_segment_distance_sq(bound_w0_[ia], bound_w1_[ia], bound_w0_[ib], bound_w1_[ib]) > reach * reach) {
    ++stats.bound_rejects;
    return true;
  }
  const PlacedShape pa{&sa.shape, shape_world_[ia], pad};
  const PlacedShape pb{&sb.shape, shape_world_[ib], 0.0};
  return !shapes_intersect(pa, pb, &stats);
}

bool CollisionWorld::hand_self_placed(Contact* contact) noexcept {
  for (int i = 0; i < hand_pair_count_; ++i) {
    const ShapePair& p = hand_pairs_[static_cast<std::size_t>(i)];
    if (!pair_free(p.a, p.b)) {
      if (contact != nullptr) *contact = Contact{ContactKind::Self, p.a, p.b};
      return false;
    }
  }
  return true;
}

bool CollisionWorld::arm_self_placed(Contact* contact) noexcept {
  for (int i = 0; i < arm_pair_count_; ++i) {
    const ShapePair& p = arm_pairs_[static_cast<std::size_t>(i)];
    if (!pair_free(p.a, p.b)) {
      if (contact != nullptr) *contact = Contact{ContactKind::Self, p.a, p.b};
      return false;
    }
  }
  return true;
}

bool CollisionWorld::scene_placed(Contact* contact) noexcept {
  const double pad = robot_->scene_padding;
  for (int a = 0; a < robot_->shape_count; ++a) {
    const auto ia = static_cast<std::size_t>(a);
    const RobotShape& sa = robot_->shapes[ia];
    for (int o = 0; o < scene_->count; ++o) {
      const BoundingSphere& ob = obstacle_bounds_[static_cast<std::size_t>(o)];
      const double reach = sa.bound_radius + pad + ob.radius;
      if (point_segment_distance_sq(ob.center, bound_w0_[ia], bound_w1_[ia]) > reach * reach) {
        ++stats.bound_rejects;
        continue;
      }
      const Obstacle& obstacle = scene_->obstacles[static_cast<std::size_t>(o)];
      {
        // The bound capsule's box in the obstacle's frame against the obstacle's box.
        const Pose& op = obstacle.shape.local;
        const Vec3 a0 = op.R.transpose() * (bound_w0_[ia] - op.t) - obstacle_box_center_[static_cast<std::size_t>(o)];
        const Vec3 a1 = op.R.transpose() * (bound_w1_[ia] - op.t) - obstacle_box_center_[static_cast<std::size_t>(o)];
        const Vec3 grow = Vec3::Constant(sa.bound_radius + pad) + obstacle_box_half_[static_cast<std::size_t>(o)];
        if ((a0.cwiseMin(a1).array() > grow.array()).any() || (a0.cwiseMax(a1).array() < -grow.array()).any()) {
          ++stats.bound_rejects;
          continue;
        }
      }
      const PlacedShape pa{&sa.shape, shape_world_[ia], pad};
      const PlacedShape pb{&obstacle.shape, obstacle.shape.local, 0.0};
      if (shapes_intersect(pa, pb, &stats)) {
        if (contact != nullptr) *contact = Contact{ContactKind::Scene, a, o};
        return false;
      }
    }
  }
  return true;
}

bool CollisionWorld::hand_self_free(const FramePoses& poses, Contact* contact) noexcept {
  place_shapes(poses);
  return hand_self_placed(contact);
}

bool CollisionWorld::arm_self_free(const FramePoses& poses, Contact* contact) noexcept {
  place_shapes(poses);
  return arm_self_placed(contact);
}

bool CollisionWorld::scene_free(const FramePoses& poses, Contact* contact) noexcept {
  place_shapes(poses);
  return scene_placed(contact);
}

bool CollisionWorld::poses_free(const FramePoses& poses, bool check_hand_self, Contact* contact) noexcept {
  place_shapes(poses);
  return (!check_hand_self || hand_self_placed(contact)) && arm_self_placed(contact) && scene_placed(contact);
}

bool CollisionWorld::config_free(const DofVector& q, Contact* contact) noexcept {
  ++checks;
  if (contact != nullptr) *contact = Contact{};
  forward_kinematics(*robot_, q, poses_);
  return poses_free(poses_, true, contact);
}

}  // namespace handplan
