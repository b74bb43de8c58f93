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
  w.key("kind");
  w.value(c.kind == ContactKind::Scene ? "scene" : "self");
  w.key("a");
  w.value(world.robot().shapes[static_cast<std::size_t>(c.a)].name.c_str());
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
  PlanSummary s;
  s.solved = r.solved;
  s.status = r.status;
  s.dimension = r.dimension;
  s.nodes = r.nodes;
  s.edges = r.edges;
  s.collision_checks = r.collision_checks;
  s.path_length = r.path_length;
  s.k_max = r.k_max;
  s.full = &r;
  s.world = &world;
  return s;
}

void write_plan_members(JsonWriter& w, const embedded::ScenarioInfo& s, const PlanSummary& p, const PathView& path,
                        const PlanJsonMeta& meta) noexcept {
  w.key("scenario");
  w.value(s.name);
  w.key("planner");
  w.value(meta.planner);
  w.key("mode");
  w.value(meta.mode);
  w.key("seed");
  w.value(meta.seed);
  w.key("solved");
  w.value(p.solved);
  w.key("status");
  w.value(status_name(p.status));
  w.key("dimension");
  if (p.solved) {
    w.value(p.dimension);
  } else {
    w.null();
  }
  w.key("nodes");
  w.value(p.nodes);
  w.key("edges");
  w.value(p.edges);
  w.key("collision_checks");
  w.value(static_cast<long long>(p.collision_checks));
  w.key("time_us");
  w.value(meta.time_us);
  w.key("path_length");
  w.value(p.path_length);
  w.key("k_max");
  w.value(p.k_max);
  if (p.full != nullptr) {
    w.key("box_grown");
    w.value(p.full->box_grown);
    w.key("smoothed");
    w.value(p.full->smoothed);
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
    w.key("j");
    w.value(d.j);
    w.key("samples");
    w.value(static_cast<long long>(d.samples));
    w.key("rejected");
    w.begin_object();
    for (int k = 1; k < kRejectionKinds; ++k) {
      w.key(rejection_name(static_cast<Rejection>(k)));
      w.value(static_cast<long long>(d.rejected[static_cast<std::size_t>(k)]));
    }
    w.end_object();
    w.key("top_scene_contact");
    write_contact(w, world, d.top_scene_pair);
    w.key("top_scene_count");
    w.value(d.top_scene_count);
    w.key("top_self_contact");
    write_contact(w, world, d.top_self_pair);
    w.key("top_self_count");
    w.value(d.top_self_count);
    w.key("hand_set");
    w.value(d.set_size);
    w.key("nodes_added");
    w.value(d.nodes_added);
    w.key("edges_added");
    w.value(d.edges_added);
    w.key("components");
    w.value(d.components);
    w.key("start_goal_connected");
    w.value(d.start_goal_connected);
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
    w.key("blocked_layer");
    w.value(r.blocked_layer);
    w.key("blocked_by");
    write_contact(w, world, r.blocked_contact);
    w.key("arm_must_leave_line");
    w.value(true);
  }
  w.end_object();
}

}  // namespace handplan::board
