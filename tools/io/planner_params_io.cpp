#include "planner_params_io.hpp"

#include <array>
#include <string>
#include <utility>

namespace handplan::io {
namespace {

// A key naming one of an enum's values; absent: `current` stays.
template <class E>
E one_of(JsonObject& p, const std::string& key, E current, const std::array<std::pair<const char*, E>, 2>& names,
         const char* expected) {
  const char* fallback = names[0].second == current ? names[0].first : names[1].first;
  const std::string value = p.string_or(key, fallback);
  for (const auto& [name, e] : names) {
    if (value == name) return e;
  }
  p.fail(key, expected);  // throws
}

}  // namespace

void read_planner_block(JsonObject& p, PlannerParams& pp, bool* seed_given) {
  auto positive = [&](const std::string& key, double fallback) {
    const double v = p.number_or(key, fallback);
    if (!(v > 0.0)) p.fail(key, "a positive number");
    return v;
  };
  auto positive_int = [&](const std::string& key, long fallback) {
    const long v = p.integer_or(key, fallback);
    if (v <= 0) p.fail(key, "a positive integer");
    return v;
  };
  pp.delta = positive("delta", pp.delta);
  pp.n_per_dim = static_cast<int>(positive_int("n_per_dim", pp.n_per_dim));
  if (pp.n_per_dim % 2 != 0) p.fail("n_per_dim", "an even number (N/2 hand configurations at the start, N/2 at the goal)");
  pp.rho = p.number_or("rho", pp.rho);
  if (pp.rho < 0.0) p.fail("rho", "a non-negative radius");
  pp.max_trials = static_cast<int>(positive_int("max_trials", pp.max_trials));
  pp.layer_trial_budget = static_cast<int>(p.integer_or("layer_trial_budget", pp.layer_trial_budget));
  if (pp.layer_trial_budget < 0) p.fail("layer_trial_budget", "a non-negative trial count (0: no limit, the paper)");
  pp.layer_trial_budget_dims = static_cast<int>(p.integer_or("layer_trial_budget_dims", pp.layer_trial_budget_dims));
  if (pp.layer_trial_budget_dims < 0) {
    p.fail("layer_trial_budget_dims", "a non-negative dimension (the budget applies at j up to it; 0: at every j)");
  }
  if (p.has("seed")) {
    if (seed_given == nullptr) p.fail("seed", "no seed here (a seed belongs to a scenario or the command line)");
    const long seed = p.integer("seed");
    if (seed < 0) p.fail("seed", "a non-negative integer");
    pp.seed = static_cast<std::uint64_t>(seed);
    *seed_given = true;
  }
  pp.max_nodes = static_cast<int>(p.integer_or("max_nodes", pp.max_nodes));
  if (pp.max_nodes < 0) p.fail("max_nodes", "a non-negative node cap (0: the compiled capacity)");
  pp.k_neighbors = static_cast<int>(positive_int("k_neighbors", pp.k_neighbors));
  pp.edge_resolution = positive("edge_resolution", pp.edge_resolution);
  pp.mode = one_of(p, "mode", pp.mode, {{{"paper", EdgeMode::Paper}, {"lazy", EdgeMode::Lazy}}}, "\"paper\" or \"lazy\"");
  pp.lazy_order = one_of(p, "lazy_order", pp.lazy_order,
                         {{{"coarse_to_fine", LazyOrder::CoarseToFine}, {"edge_by_edge", LazyOrder::EdgeByEdge}}},
                         "\"coarse_to_fine\" (every edge's midpoint first) or \"edge_by_edge\"");
  pp.ordering = one_of(p, "ordering", pp.ordering,
                       {{{"projection", PmdOrdering::ByProjection}, {"box_size", PmdOrdering::ByBoxSize}}},
                       "\"projection\" (the paper's |p·e_i| criterion) or \"box_size\"");
  pp.smoothing = p.boolean_or("smoothing", pp.smoothing);
  pp.smoothing_attempts = static_cast<int>(p.integer_or("smoothing_attempts", pp.smoothing_attempts));
  // (integer_or takes a long: 32 bits on armhf; the value came from one or is 0.)
  pp.max_checks = p.integer_or("max_checks", static_cast<long>(pp.max_checks));
  if (pp.max_checks < 0) p.fail("max_checks", "a non-negative check budget (0: unlimited)");
  pp.max_dimension = static_cast<int>(p.integer_or("max_dimension", pp.max_dimension));
  if (pp.max_dimension < 0) p.fail("max_dimension", "a non-negative dimension cap (0: all H)");
  // The full-space baselines' steps, in the same normalized units (a robot with
  // wide joint ranges wants them smaller, like delta and rho).
  pp.prm_radius = p.number_or("prm_radius", pp.prm_radius);
  if (pp.prm_radius < 0.0) p.fail("prm_radius", "a non-negative radius (0: k nearest only)");
  pp.prm_batch = static_cast<int>(positive_int("prm_batch", pp.prm_batch));
  pp.rrt_step = positive("rrt_step", pp.rrt_step);
  pp.connect_stall = static_cast<int>(positive_int("connect_stall", pp.connect_stall));
  pp.connect_shortcut_gain = p.number_or("connect_shortcut_gain", pp.connect_shortcut_gain);
  if (!(pp.connect_shortcut_gain >= 0.0)) p.fail("connect_shortcut_gain", "a non-negative fraction of the path's length");
  p.reject_unknown_keys();
}

}  // namespace handplan::io
