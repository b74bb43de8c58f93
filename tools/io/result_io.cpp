#include "result_io.hpp"

#include "contact_text.hpp"
#include "planner_names.hpp"

namespace handplan::io {

nlohmann::json path_json(const ScenarioFile& s, const DofVector* waypoints, std::size_t count) {
  const PlanningSpace space(s.robot.get());
  const double f = 1.0 / angle_to_rad(s);
  nlohmann::json path = nlohmann::json::array();
  for (std::size_t i = 0; i < count; ++i) {
    nlohmann::json wp;
    if (i == 0 || i + 1 == count) {
      const GivenConfig& g = i == 0 ? s.start : s.goal;
      wp["arm"] = g.arm;
      if (s.robot->hand_dofs > 0) wp["hand"] = g.hand;
    } else {
      DofVector q;
      space.to_joints(waypoints[i], q);
      std::vector<double> arm, hand;
      for (int d = 0; d < s.robot->arm_dofs; ++d) arm.push_back(q[d] * f);
      for (int d = 0; d < s.robot->hand_dofs; ++d) hand.push_back(q[s.robot->arm_dofs + d] * f);
      wp["arm"] = arm;
      if (s.robot->hand_dofs > 0) wp["hand"] = hand;
    }
    path.push_back(wp);
  }
  return path;
}

nlohmann::json result_json(const ScenarioFile& s, const CollisionWorld& world, const PlanResult& r,
                           const ResultMeta& meta) {
  nlohmann::json out;
  out["scenario"] = s.name;
  out["planner"] = meta.planner;
  out["mode"] = meta.mode;
  out["seed"] = meta.seed;
  out["solved"] = r.solved;
  out["status"] = status_name(r.status);
  out["dimension"] = (reports_dimension(meta.planner) && r.solved) ? nlohmann::json(r.dimension) : nlohmann::json(nullptr);
  out["nodes"] = r.nodes;
  out["edges"] = r.edges;
  out["collision_checks"] = r.collision_checks;
  out["time_us"] = meta.time_us;
  out["path_length"] = r.path_length;
  out["k_max"] = r.k_max;
  out["box_grown"] = r.box_grown;
  out["smoothed"] = r.smoothed;

  nlohmann::json path = path_json(s, r.path.data(), r.path.size());
  out["path"] = path;
  // The DOF names of a waypoint's values, in order: "arm" then "hand".
  nlohmann::json arm_names = nlohmann::json::array(), hand_names = nlohmann::json::array();
  for (int d = 0; d < s.robot->dof_count; ++d) {
    (d < s.robot->arm_dofs ? arm_names : hand_names).push_back(s.robot->dofs[static_cast<std::size_t>(d)].name.c_str());
  }
  out["joints"] = {{"arm", arm_names}, {"hand", hand_names}};

  nlohmann::json dims = nlohmann::json::array();
  for (int j = 0; j < r.dims_tried; ++j) {
    const DimensionReport& d = r.per_dim[static_cast<std::size_t>(j)];
    nlohmann::json rej;
    for (int k = 1; k < kRejectionKinds; ++k) rej[rejection_name(static_cast<Rejection>(k))] = d.rejected[static_cast<std::size_t>(k)];
    dims.push_back({{"j", d.j},
                    {"samples", d.samples},
                    {"rejected", rej},
                    {"top_scene_contact", contact_json(world, d.top_scene_pair)},
                    {"top_scene_count", d.top_scene_count},
                    {"top_self_contact", contact_json(world, d.top_self_pair)},
                    {"top_self_count", d.top_self_count},
                    {"hand_set", d.set_size},
                    {"nodes_added", d.nodes_added},
                    {"edges_added", d.edges_added},
                    {"components", d.components},
                    {"start_goal_connected", d.start_goal_connected}});
  }
  out["diagnostics"] = {{"per_dimension", dims}};
  if (r.k_max > 0) {
    std::vector<int> layers(r.nodes_per_layer.begin(), r.nodes_per_layer.begin() + r.k_max);
    out["diagnostics"]["nodes_per_layer"] = layers;
  }
  if (r.status == Status::ArmTubeBlocked) {
    out["diagnostics"]["blocked_layer"] = r.blocked_layer;
    out["diagnostics"]["blocked_by"] = contact_json(world, r.blocked_contact);
    // Every arm configuration within rho of that layer collides through the
    // rigid shape blocked_by.a, whatever the hand does (docs/PLANNER.md).
    out["diagnostics"]["arm_must_leave_line"] = true;
  }
  return out;
}

std::vector<DofVector> read_result_path(const std::string& file, const ScenarioFile& s) {
  return result_path_from_json(read_json_file(file), file, s);
}

std::vector<DofVector> result_path_from_json(const nlohmann::json& doc, const std::string& file, const ScenarioFile& s) {
  if (!doc.is_object() || !doc.contains("path") || !doc["path"].is_array()) {
    throw LoadError(file + ": key 'path': expected an array of waypoints");
  }
  const double to_rad = angle_to_rad(s);
  std::vector<DofVector> out;
  const auto& path = doc["path"];
  for (std::size_t i = 0; i < path.size(); ++i) {
    const std::string where = "path[" + std::to_string(i) + "]";
    // An arm-only robot's waypoints have no "hand" (or an empty one).
    const bool hand_needed = s.robot->hand_dofs > 0;
    if (!path[i].is_object() || !path[i].contains("arm") || (hand_needed && !path[i].contains("hand"))) {
      throw LoadError(file + ": key '" + where + "': expected {\"arm\": [...]" +
                      (hand_needed ? ", \"hand\": [...]}" : "}"));
    }
    const auto arm = as_numbers(path[i]["arm"], file, where + ".arm", static_cast<std::size_t>(s.robot->arm_dofs));
    std::vector<double> hand;
    if (hand_needed) {
      hand = as_numbers(path[i]["hand"], file, where + ".hand", static_cast<std::size_t>(s.robot->hand_dofs));
    } else if (path[i].contains("hand") && !(path[i]["hand"].is_array() && path[i]["hand"].empty())) {
      throw LoadError(file + ": key '" + where + ".hand': expected no hand values (the robot has no hand DOF)");
    }
    DofVector q(s.robot->dof_count);
    for (int d = 0; d < s.robot->arm_dofs; ++d) q[d] = arm[static_cast<std::size_t>(d)] * to_rad;
    for (int d = 0; d < s.robot->hand_dofs; ++d) q[s.robot->arm_dofs + d] = hand[static_cast<std::size_t>(d)] * to_rad;
    out.push_back(q);
  }
  return out;
}

}  // namespace handplan::io
