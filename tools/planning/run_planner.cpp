#include "run_planner.hpp"

#include <time.h>

#include <chrono>
#include <cmath>
#include <memory>
#include <sstream>

#include "contact_text.hpp"
#include "handplan/planner/pmd_connect.hpp"
#include "handplan/planner/pmd_planner.hpp"
#include "handplan/planner/prm_planner.hpp"
#include "handplan/planner/rrt_connect.hpp"

namespace handplan::io {
namespace {

// This process's CPU time, to the nanosecond.
double process_cpu_us() {
  timespec t{};
  if (clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

template <class Planner>
PlanRun& run_one(const ScenarioFile& s, const std::string& name, const PlannerParams& params) {
  static std::unique_ptr<Planner> planner;
  static PlanRun run;
  if (!planner) planner = std::make_unique<Planner>();
  run = PlanRun{};
  run.planner = name;
  run.params = params;
  const Status init = planner->init(s.robot.get(), s.scene.get());
  run.world = &planner->checker().world();
  if (init != Status::Ok) {
    run.init_failed = true;
    run.result.status = init;
    return run;
  }
  PlanRequest req;
  req.start = s.start.q;
  req.goal = s.goal.q;
  req.params = params;
  const double cpu0 = process_cpu_us();
  const auto t0 = std::chrono::steady_clock::now();
  planner->plan(req, run.result);
  const auto t1 = std::chrono::steady_clock::now();
  run.cpu_us = process_cpu_us() - cpu0;
  run.time_us = std::chrono::duration<double, std::micro>(t1 - t0).count();
  if (is_error(run.result.status)) {
    DofVector xs, xg;
    Contact c;
    prepare_query(planner->checker(), req, xs, xg, &run.bad_dof, &c);
  }
  return run;
}

// Which compiled capacity a query ran out of, and the key that sizes it.
std::string capacity_cause(const ScenarioFile& s, const PlanRun& run) {
  const PlanResult& r = run.result;
  const PlannerParams& p = run.params;
  const RobotModel& robot = *s.robot;
  if (run.init_failed) {
    return "the collision world's self pairs (more than kMaxSelfPairs = " + std::to_string(kMaxSelfPairs) +
           " per kind)";
  }
  if (r.dims_tried == 0) {
    if (run.planner == "pmd") {
      // FIND PATH step 1 (pmd_planner.hpp): k_max = floor(L / delta) + 2 arm layers.
      double l2 = 0.0;
      for (int i = 0; i < robot.arm_dofs; ++i) {
        const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
        const double dx = normalize(d, s.goal.q[i]) - normalize(d, s.start.q[i]);
        l2 += dx * dx;
      }
      const double k = std::floor(std::sqrt(l2) / p.delta) + 2.0;
      if (k > kMaxLayers) {
        std::ostringstream m;
        m << "planner.delta = " << p.delta << " puts k_max = " << k << " arm layers on the line, more than kMaxLayers = "
          << kMaxLayers;
        return m.str();
      }
    }
  }
  if (run.planner == "pmd") {
    const int j = r.dims_tried;
    if (static_cast<long>(p.n_per_dim) * j > kMaxHandSet) {
      return "planner.n_per_dim * j = " + std::to_string(p.n_per_dim) + " * " + std::to_string(j) +
             " hand configurations, more than kMaxHandSet = " + std::to_string(kMaxHandSet);
    }
  }
  const int cap = p.max_nodes > 0 ? p.max_nodes : kRoadmapNodes;
  if (r.nodes >= cap) {
    return "the roadmap's " + std::to_string(r.nodes) + " nodes (" +
           (p.max_nodes > 0 ? "planner.max_nodes = " + std::to_string(p.max_nodes)
                            : "kRoadmapNodes = " + std::to_string(kRoadmapNodes)) + ")";
  }
  if (r.edges >= kRoadmapEdges) return "the roadmap's edges (kRoadmapEdges = " + std::to_string(kRoadmapEdges) + ")";
  return "a path longer than kPathCapacity = " + std::to_string(kPathCapacity) + " waypoints, or another buffer";
}

}  // namespace

std::string planner_refusal(const ScenarioFile& s, const std::string& planner) {
  const bool pmd_based = planner.compare(0, 3, "pmd") == 0;
  if (pmd_based && s.robot->hand_dofs == 0) {
    return "the PMD planners plan in the hand's PMD space; robot '" + std::string(s.robot->name.c_str()) +
           "' has no hand DOF (an arm-only robot): plan it with rrtc or prm";
  }
  return std::string();
}

PlanRun& run_planner(const ScenarioFile& s, const std::string& planner, const PlannerParams& params) {
  if (planner == "prm") return run_one<PrmPlanner<>>(s, planner, params);
  if (planner == "rrtc") return run_one<RrtConnectPlanner<>>(s, planner, params);
  if (planner == "pmd-connect") return run_one<PmdConnectPlanner<>>(s, planner, params);
  return run_one<PmdPlanner<>>(s, "pmd", params);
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
  } else if (st == Status::CapacityExhausted) {
    msg += ": " + capacity_cause(s, run);
  } else if (st == Status::InvalidArgument) {
    msg += ": a planner parameter outside what this planner accepts (docs/FORMATS.md, the planner block)";
  } else if (st == Status::ArmTubeBlocked && run.world != nullptr) {
    msg += ": at arm layer " + std::to_string(run.result.blocked_layer) + " every arm configuration within rho of the"
           " start-goal line collides (" + contact_text(*run.world, run.result.blocked_contact) +
           ") whatever the hand does: the arm must leave the line (--planner pmd-connect)";
  }
  return msg;
}

}  // namespace handplan::io
