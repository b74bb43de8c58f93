// OMPL's planners on a handplan scenario: the only part of handplan-ompl-bench
// that includes OMPL (its headers pull in much of boost).
//
// The space: ompl::base::RealVectorStateSpace over [0,1]^n, n = arm joints +
// H glove coordinates: handplan's planning coordinates, the same full space
// its PRM and RRT-Connect baselines sample (planner/full_space.hpp).
// Validity: handplan::ConfigChecker behind an ompl::base::StateValidityChecker
// (joint ranges of the 13 hand DOF, hand and arm self-collision, the scene),
// every call counted.
// Edge resolution: OMPL's DiscreteMotionValidator cuts a motion of length L
// into ceil(L / s) segments, s = getMaximumExtent() * fraction; the maximum
// extent of [0,1]^n is sqrt(n), so fraction = edge_resolution / sqrt(n) makes
// s = PlannerParams::edge_resolution in the same Euclidean metric as
// handplan's local planner (0.01 by default; fraction 0.01 / sqrt(14) =
// 0.002673 for sah_arm3). Both check the motion's end first, then bisect.
// ompl-rrtconnect-batched: OMPL's RRTConnect with a MotionValidator that
// checks each motion as handplan's local planner does (the end, then the
// bisection points), through ConfigChecker::valid_batch: raked through the
// batched checker. The other rows use OMPL's DiscreteMotionValidator, one
// StateValidityChecker call per point: handplan's fastest one-configuration
// check (ConfigChecker::valid).
// Simplification: ompl::geometric::PathSimplifier::shortcutPath with
// PlannerParams::smoothing_attempts (5) attempts, range ratio 1 (any two
// points of the path), as handplan's shortcut smoothing draws two points
// uniformly by arc length along the whole path.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "handplan/planner/params.hpp"
#include "run_record.hpp"
#include "scenario_io.hpp"

namespace handplan::ompl_bench {

struct OmplSettings {
  double time_limit_s = 10.0;  // per query (solve only; setup and shortcutting come on top)
  bool simplify = true;        // shortcut a found path (PlannerParams::smoothing decides for handplan's)
  std::string path_file;       // non-empty: a solved query's path is written there ({"path": [...]}, the result's waypoints)
};

// ompl-prm, ompl-lazyprm, ompl-rrtconnect, ompl-rrtconnect-batched, ompl-kpiece.
const std::vector<std::string>& ompl_planner_names();
bool is_ompl_planner(const std::string& name);

// "1.5.2" (the headers' version numbers; Debian's OMPL_VERSION string is empty).
std::string ompl_version();
// OMPL's PlannerStatus texts, by value (the benchmark log's status enum).
std::vector<std::string> ompl_status_names();
int ompl_exact_solution_status();  // index of "Exact solution"
int ompl_abort_status();           // index of "Abort"
int ompl_crash_status();           // index of "Crash"

// One query of `planner` on `s` with `seed`: sets OMPL's global seed first, so
// call it in a fresh process (child_process.hpp) in which no OMPL RNG exists
// yet. Times SimpleSetup::setup() + solve() + shortcutting (wall and CPU).
RunRecord run_ompl_query(const io::ScenarioFile& s, const PlannerParams& params, const std::string& planner,
                         std::uint64_t seed, const OmplSettings& settings);

}  // namespace handplan::ompl_bench
