// Reading a "planner" block onto PlannerParams: a scenario's (docs/FORMATS.md)
// or a robot file's defaults (its own "planner" block, which a scenario's
// block overrides key by key). Host only; throws LoadError naming the key, or
// CapacityError for a value beyond a compiled capacity (n_per_dim above
// kMaxHandSet, max_nodes above kRoadmapNodes, k_neighbors above
// kNearestCapacity - 1). Every key's range is in docs/FORMATS.md.
#pragma once

#include <cstdint>
#include <string>

#include "handplan/planner/params.hpp"
#include "json_reader.hpp"

namespace handplan::io {

// The bounds of two keys that are not compile-time: they depend on the robot.
struct PlannerBlockLimits {
  int pmd_dims = 0;                  // H: max_dimension and layer_trial_budget_dims are 0 .. H
  double max_edge_resolution = 0.0;  // the robot's bound on edge_resolution; 0: none (the robot's own block)
  std::string robot_name;            // for the message
};

// max_trials: T resampling trials per (θ_k, s). A million already takes
// minutes per blocked hand of S; more only makes a hopeless query run for
// hours (max_checks bounds any query).
inline constexpr std::int64_t kMaxTrials = 1'000'000;
// smoothing_attempts: a draw that cuts nothing costs no check, so the
// attempts, not max_checks, bound such draws; 10^5 is 20,000 times the default.
inline constexpr std::int64_t kMaxSmoothingAttempts = 100'000;

// The edge modes' names in every format and option ("paper", "lazy").
inline const char* edge_mode_name(EdgeMode mode) { return mode == EdgeMode::Paper ? "paper" : "lazy"; }
// False for a name that is neither.
inline bool parse_edge_mode(const std::string& name, EdgeMode& mode) {
  if (name != "paper" && name != "lazy") return false;
  mode = name == "paper" ? EdgeMode::Paper : EdgeMode::Lazy;
  return true;
}

// Reads the keys present in `block` onto `params`; absent keys keep their
// values. `seed` is accepted only when seed_given is not null (a seed belongs
// to a query, not to a robot); *seed_given is set when it was read.
void read_planner_block(JsonObject& block, PlannerParams& params, bool* seed_given, const PlannerBlockLimits& limits);

}  // namespace handplan::io
