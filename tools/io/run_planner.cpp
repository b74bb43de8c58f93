#include "run_planner.hpp"

#include <chrono>
#include <memory>

#include "contact_text.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/prm_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"

namespace handplan::io {
namespace {

template <class Planner>
PlanRun& run_one(const ScenarioFile& s, const PlannerParams& params) {
  static std::unique_ptr<Planner> planner;
  static PlanRun run;
  if (!planner) planner = std::make_unique<Planner>();
  run = PlanRun{};
  const Status init = planner->init(s.robot.get(), s.scene.get());
  run.world = &planner->checker().world();
  if (init != Status::Ok) {
    run.result.status = init;
    return run;
  }
  PlanRequest req;
  req.start = s.start.q;
  req.goal = s.goal.q;
  req.params = params;
  const auto t0 = std::chrono::steady_clock::now();
  planner->plan(req, run.result);
  const auto t1 = std::chrono::steady_clock::now();
  run.time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  if (is_error(run.result.status)) {
    DofVector xs, xg;
    Contact c;
    prepare_query(planner->checker(), req, xs, xg, &run.bad_dof, &c);
  }
  return run;
}

}  // namespace

bool known_planner(const std::string& name) { return name == "pmd" || name == "prm" || name == "rrtc"; }
const char* planner_names() { return "pmd, prm, rrtc"; }

std::vector<std::string> planner_list() {
  std::vector<std::string> out;
  const std::string names = planner_names();
  std::size_t pos = 0;
  while (pos <= names.size()) {
    std::size_t comma = names.find(',', pos);
    if (comma == std::string::npos) comma = names.size();
    std::string name = names.substr(pos, comma - pos);
    name.erase(0, name.find_first_not_of(' '));
    name.erase(name.find_last_not_of(' ') + 1);
    if (!name.empty()) out.push_back(name);
    pos = comma + 1;
  }
  return out;
}

PlanRun& run_planner(const ScenarioFile& s, const std::string& planner, const PlannerParams& params) {
  if (planner == "prm") return run_one<PrmPlanner<>>(s, params);
  if (planner == "rrtc") return run_one<RrtConnectPlanner<>>(s, params);
  return run_one<PmdPlanner<>>(s, params);
}

std::string explain_status(const ScenarioFile& s, const PlanRun& run) {
  const Status st = run.result.status;
  std::string msg = status_name(st);
  if (st == Status::OutOfRange || st == Status::NotInPmdMap || st == Status::InvalidArgument) {
    for (const auto& [which, cfg] : {std::pair{"start", &s.start}, std::pair{"goal", &s.goal}}) {
      std::string p = range_violation(s, *cfg, which);
      if (p.empty()) p = pmd_map_violation(s, *cfg, which);
      if (!p.empty()) return msg + ": " + p;
    }
    if (run.bad_dof >= 0) msg += std::string(": DOF ") + s.robot->dofs[static_cast<std::size_t>(run.bad_dof)].name.c_str();
  } else if (st == Status::StartInCollision || st == Status::GoalInCollision) {
    auto world = std::make_unique<CollisionWorld>();
    world->init(s.robot.get(), s.scene.get());
    Contact c;
    world->config_free(st == Status::StartInCollision ? s.start.q : s.goal.q, &c);
    msg += ": " + contact_text(*world, c);
  } else if (st == Status::ArmPathBlocked && run.world != nullptr) {
    msg += ": at arm layer " + std::to_string(run.result.blocked_layer) + ", " +
           contact_text(*run.world, run.result.blocked_contact);
  }
  return msg;
}

}  // namespace handplan::io
