#include "planner_params_io.hpp"

#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <string>
#include <utility>

#include "handplan/config/capacities.hpp"
#include "handplan/planner/plan_result.hpp"

namespace handplan::io {
namespace {

constexpr std::int64_t kIntMax = std::numeric_limits<int>::max();
constexpr std::int64_t kInt64Max = std::numeric_limits<std::int64_t>::max();

// A key naming one of an enum's values; absent: `current` stays.
template <class E>
E one_of(JsonObject& p, const std::string& key, E current, const std::array<std::pair<const char*, E>, 2>& names,
         const char* expected) {
  const char* fallback = names[0].second == current ? names[0].first : names[1].first;
  const std::string value = p.string_or(key, fallback);
  for (const auto& [name, e] : names) {
    if (value == name) return e;
  }
  p.fail(key, std::string(expected) + ", got " + printable(value));
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

}  // namespace

void read_planner_block(JsonObject& p, PlannerParams& pp, bool* seed_given, const PlannerBlockLimits& limits) {
  const std::int64_t h = limits.pmd_dims;
  auto finite_above = [&](const std::string& key, double fallback, bool zero_allowed, const char* what) {
    const double v = p.number_or(key, fallback);  // finite (number() refuses the rest)
    if (zero_allowed ? !(v >= 0.0) : !(v > 0.0)) p.fail(key, std::string(what) + ", got " + number_text(v));
    return v;
  };
  pp.delta = finite_above("delta", pp.delta, false, "a positive finite spacing (normalized units)");
  {
    // N = n_per_dim * j hand configurations must fit the hand set already at j = 1.
    const std::int64_t n = p.integer_or("n_per_dim", 1, kInt64Max, pp.n_per_dim);
    if (n > kMaxHandSet) {
      p.fail_capacity("n_per_dim", "at most " + std::to_string(kMaxHandSet) +
                                       " (kMaxHandSet: N = n_per_dim * j hand configurations), got " + std::to_string(n));
    }
    if (n % 2 != 0) p.fail("n_per_dim", "an even number (N/2 hand configurations at the start, N/2 at the goal)");
    pp.n_per_dim = static_cast<int>(n);
  }
  pp.rho = finite_above("rho", pp.rho, true, "a non-negative finite radius (normalized units)");
  // T * N/2 trials per half of S are counted in an int: T up to 2^31 / kMaxHandSet.
  pp.max_trials = static_cast<int>(p.integer_or("max_trials", 1, kMaxTrials, pp.max_trials));
  pp.layer_trial_budget = static_cast<int>(p.integer_or("layer_trial_budget", 0, kIntMax, pp.layer_trial_budget));
  pp.layer_trial_budget_dims =
      static_cast<int>(p.integer_or("layer_trial_budget_dims", 0, h, pp.layer_trial_budget_dims));
  if (p.has("seed")) {
    if (seed_given == nullptr) p.fail("seed", "no seed here (a seed belongs to a scenario or the command line)");
    pp.seed = static_cast<std::uint64_t>(p.integer("seed", 0, kInt64Max));
    *seed_given = true;
  }
  {
    const std::int64_t n = p.integer_or("max_nodes", 0, kInt64Max, pp.max_nodes);
    if (n > kRoadmapNodes) {
      p.fail_capacity("max_nodes", "at most " + std::to_string(kRoadmapNodes) +
                                       " (kRoadmapNodes, the roadmap's capacity; 0 = all of it), got " + std::to_string(n));
    }
    if (n == 1) p.fail("max_nodes", "0 (the capacity) or at least 2 (start and goal take two nodes), got 1");
    pp.max_nodes = static_cast<int>(n);
  }
  {
    // A k-nearest query returns at most kNearestCapacity nodes, FIND PATH's
    // count the node itself: K up to kNearestCapacity - 1 for every planner.
    const std::int64_t k = p.integer_or("k_neighbors", 1, kInt64Max, pp.k_neighbors);
    if (k > kNearestCapacity - 1) {
      p.fail_capacity("k_neighbors", "at most " + std::to_string(kNearestCapacity - 1) +
                                         " (kNearestCapacity - 1: a k-nearest query's capacity), got " + std::to_string(k));
    }
    pp.k_neighbors = static_cast<int>(k);
  }
  pp.edge_resolution = finite_above("edge_resolution", pp.edge_resolution, false,
                                    "a positive finite step (normalized units)");
  if (limits.max_edge_resolution > 0.0 && pp.edge_resolution > limits.max_edge_resolution) {
    p.fail("edge_resolution", "at most " + number_text(limits.max_edge_resolution) + ", the robot " +
                                  limits.robot_name + "'s bound (its default edge resolution, for which its paddings "
                                  "are sized: docs/PLANNER.md), got " + number_text(pp.edge_resolution));
  }
  pp.checker = one_of(p, "checker", pp.checker,
                      {{{"batched", CheckerKind::Batched}, {"reference", CheckerKind::Reference}}},
                      "\"batched\" (the SIMD batch check) or \"reference\" (one configuration at a time)");
  pp.mode = one_of(p, "mode", pp.mode, {{{"paper", EdgeMode::Paper}, {"lazy", EdgeMode::Lazy}}}, "\"paper\" or \"lazy\"");
  pp.lazy_order = one_of(p, "lazy_order", pp.lazy_order,
                         {{{"coarse_to_fine", LazyOrder::CoarseToFine}, {"edge_by_edge", LazyOrder::EdgeByEdge}}},
                         "\"coarse_to_fine\" (every edge's midpoint first) or \"edge_by_edge\"");
  pp.ordering = one_of(p, "ordering", pp.ordering,
                       {{{"projection", PmdOrdering::ByProjection}, {"box_size", PmdOrdering::ByBoxSize}}},
                       "\"projection\" (the paper's |p·e_i| criterion) or \"box_size\"");
  pp.smoothing = p.boolean_or("smoothing", pp.smoothing);
  pp.smoothing_attempts =
      static_cast<int>(p.integer_or("smoothing_attempts", 0, kMaxSmoothingAttempts, pp.smoothing_attempts));
  pp.max_checks = p.integer_or("max_checks", 0, kInt64Max, pp.max_checks);
  pp.max_dimension = static_cast<int>(p.integer_or("max_dimension", 0, h, pp.max_dimension));
  // The full-space baselines' steps, in the same normalized units (a robot with
  // wide joint ranges wants them smaller, like delta and rho).
  pp.prm_radius = finite_above("prm_radius", pp.prm_radius, true, "a non-negative finite radius (0: k nearest only)");
  pp.prm_batch = static_cast<int>(p.integer_or("prm_batch", 1, kRoadmapNodes, pp.prm_batch));
  pp.rrt_step = finite_above("rrt_step", pp.rrt_step, false, "a positive finite step (normalized units)");
  pp.connect_stall = static_cast<int>(p.integer_or("connect_stall", 1, kIntMax, pp.connect_stall));
  pp.connect_shortcut_gain = finite_above("connect_shortcut_gain", pp.connect_shortcut_gain, true,
                                          "a non-negative finite fraction of the path's length");
  p.reject_unknown_keys();
}

}  // namespace handplan::io
