#include "plan_json.hpp"

#include <cstddef>

#include "handplan/planner/planning_space.hpp"

namespace handplan::board {
namespace {

void write_numbers(JsonWriter& w, const double* v, int n) noexcept {
  w.begin_array();
  for (int i = 0; i < n; ++i) w.value(v[i]);
  w.end_array();
}

void write_contact(JsonWriter& w, const CollisionWorld& world, const Contact& c) noexcept {
  if (c.kind == ContactKind::None) {
    w.null();
    return;
  }
  w.begin_object();
  w.member("kind", c.kind == ContactKind::Scene ? "scene" : "self");
  w.member("a", world.robot().shapes[static_cast<std::size_t>(c.a)].name.c_str());
  w.key("b");
  w.value(c.kind == ContactKind::Scene ? world.scene().obstacles[static_cast<std::size_t>(c.b)].name.c_str()
                                       : world.robot().shapes[static_cast<std::size_t>(c.b)].name.c_str());
  w.end_object();
}

void write_waypoint(JsonWriter& w, const double* arm, int arm_n, const double* hand) noexcept {
  w.newline();
  w.begin_object();
  w.key("arm");
  write_numbers(w, arm, arm_n);
  w.key("hand");
  write_numbers(w, hand, kHandDofs);
  w.end_object();
}

}  // namespace

PlanSummary summary_of(const PlanResult& r, const CollisionWorld& world) noexcept {
  return {r.solved, r.status, r.dimension, r.nodes, r.edges, r.collision_checks, r.path_length, r.k_max, &r, &world};
}

void write_plan_members(JsonWriter& w, const embedded::ScenarioInfo& s, const PlanSummary& p, const PathView& path,
                        const PlanJsonMeta& meta) noexcept {
  w.member("scenario", s.name);
  w.member("planner", meta.planner);
  w.member("mode", meta.mode);
  w.member("seed", meta.seed);
  w.member("solved", p.solved);
  w.member("status", status_name(p.status));
  w.key("dimension");
  if (p.solved) {
    w.value(p.dimension);
  } else {
    w.null();
  }
  w.member("nodes", p.nodes);
  w.member("edges", p.edges);
  w.member("collision_checks", static_cast<long long>(p.collision_checks));
  w.member("time_us", meta.time_us);
  w.member("path_length", p.path_length);
  w.member("k_max", p.k_max);
  if (p.full != nullptr) {
    w.member("box_grown", p.full->box_grown);
    w.member("smoothed", p.full->smoothed);
  }

  // Waypoints in the file's angle unit; the first and last repeat the
  // scenario's start and goal as written (as the CLI does).
  const int arm = s.arm_dofs;
  w.key("path");
  w.begin_array();
  for (int i = 0; i < path.waypoints; ++i) {
    if (i == 0) {
      write_waypoint(w, s.start_arm, arm, s.start_hand);
    } else if (i + 1 == path.waypoints) {
      write_waypoint(w, s.goal_arm, arm, s.goal_hand);
    } else {
      const double* q = path.q_rad + static_cast<std::ptrdiff_t>(i) * path.dof_count;
      double a[kMaxArmJoints];
      double h[kHandDofs];
      for (int d = 0; d < arm; ++d) a[d] = q[d] * s.from_rad;
      for (int d = 0; d < kHandDofs; ++d) h[d] = q[arm + d] * s.from_rad;
      write_waypoint(w, a, arm, h);
    }
  }
  w.end_array();
  w.newline();
  if (p.full == nullptr || p.world == nullptr) return;

  const PlanResult& r = *p.full;
  const CollisionWorld& world = *p.world;
  w.key("diagnostics");
  w.begin_object();
  w.key("per_dimension");
  w.begin_array();
  for (int j = 0; j < r.dims_tried; ++j) {
    const DimensionReport& d = r.per_dim[static_cast<std::size_t>(j)];
    w.begin_object();
    w.member("j", d.j);
    w.member("samples", static_cast<long long>(d.samples));
    w.key("rejected");
    w.begin_object();
    for (int k = 1; k < kRejectionKinds; ++k) {
      const auto count = static_cast<long long>(d.rejected[static_cast<std::size_t>(k)]);
      w.member(rejection_name(static_cast<Rejection>(k)), count);
    }
    w.end_object();
    w.key("top_scene_contact");
    write_contact(w, world, d.top_scene_pair);
    w.member("top_scene_count", d.top_scene_count);
    w.key("top_self_contact");
    write_contact(w, world, d.top_self_pair);
    w.member("top_self_count", d.top_self_count);
    w.member("hand_set", d.set_size);
    w.member("nodes_added", d.nodes_added);
    w.member("edges_added", d.edges_added);
    w.member("components", d.components);
    w.member("start_goal_connected", d.start_goal_connected);
    w.end_object();
  }
  w.end_array();
  if (r.k_max > 0) {
    w.key("nodes_per_layer");
    w.begin_array();
    for (int k = 0; k < r.k_max; ++k) w.value(r.nodes_per_layer[static_cast<std::size_t>(k)]);
    w.end_array();
  }
  if (r.status == Status::ArmTubeBlocked) {
    w.member("blocked_layer", r.blocked_layer);
    w.key("blocked_by");
    write_contact(w, world, r.blocked_contact);
    w.member("arm_must_leave_line", true);
  }
  w.end_object();
}

}  // namespace handplan::board
