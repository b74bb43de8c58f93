// Planner parameters: the scenario's "planner" block. Defaults are the paper's
// (Section IV): Δ = 0.04, N = 8j, ρ = 0.05, T = 100, in normalized joint units.
#pragma once

#include <cstdint>

namespace handplan {

enum class EdgeMode : std::uint8_t {
  Paper,  // every edge checked when added (the paper's step 2c)
  Lazy,   // edges checked only along candidate paths
};

enum class PmdOrdering : std::uint8_t {
  ByProjection,  // the paper's criterion: |p·ê_i|, smallest first
  ByBoxSize,     // the paper's alternative: the box size λ_i, largest first
};

// The order in which a lazy search checks a candidate path's edges
// (docs/PLANNER.md, "Lazy edge order"): FIND PATH and the full-space PRM.
enum class LazyOrder : std::uint8_t {
  CoarseToFine,  // every edge's midpoint, then every edge's quarter points, ... (path_sweep.hpp)
  EdgeByEdge,    // each edge in full, from the start side, as plain lazy A* (edge_walk.hpp)
};

// Which collision check the planners use (docs/COLLISION.md, "Batched checks").
enum class CheckerKind : std::uint8_t {
  Batched,    // CollisionWorld::batch_free: edges raked kBatchLanes points at a time, SIMD
  Reference,  // CollisionWorld's one-configuration check, edges point by point
};

struct PlannerParams {
  double delta = 0.04;          // Δ: spacing of the arm configurations along the line
  int n_per_dim = 8;            // N = n_per_dim * j hand configurations in S
  double rho = 0.05;            // ρ: radius of the arm neighbourhood for resampling
  int max_trials = 100;         // T: resampling trials per failed (θ_k, s)
  // Not the paper's (docs/PLANNER.md, "Deviation: the per-layer trial budget"):
  // once this many resampling trials in a row have failed at a layer, its
  // remaining hands of S get no trials there (a trial's draw does not depend
  // on the hand of S). 0 = no limit, the paper's T trials for every hand of S.
  int layer_trial_budget = 100;
  // The budget applies while j <= this; 0 = at every j. Default 1: at higher
  // j the budget costs solutions on the cluttered scenes (docs/PLANNER.md).
  int layer_trial_budget_dims = 1;
  std::uint64_t seed = 1;
  int max_nodes = 0;            // run-time roadmap cap; 0 = the compiled capacity
  int k_neighbors = 10;         // K: nearest nodes tried per node in layers k-1, k, k+1
  double edge_resolution = 0.01;  // local planner step (normalized units)
  CheckerKind checker = CheckerKind::Batched;
  EdgeMode mode = EdgeMode::Lazy;
  LazyOrder lazy_order = LazyOrder::CoarseToFine;
  PmdOrdering ordering = PmdOrdering::ByProjection;
  bool smoothing = true;
  int smoothing_attempts = 5;  // few: each costs a long segment check (docs/PLANNER.md)
  std::int64_t max_checks = 0;  // collision-check budget; 0 = unlimited
  int max_dimension = 0;        // FIND PATH stops after this j; 0 = H (the paper: all of them)
  // Full-space baselines (prm_planner.hpp, rrt_connect.hpp); FIND PATH ignores these.
  double prm_radius = 0.0;      // PRM: longest edge tried (normalized units); 0 = no limit, k nearest only
  int prm_batch = 50;           // PRM: nodes added between two searches
  double rrt_step = 0.1;        // RRT-Connect and pmd-connect: extension step (normalized units)
  // pmd-connect (pmd_connect.hpp): stage j ends after connect_stall * j * L /
  // rrt_step iterations stalled by the hand since the trees last came closer
  // (docs/PLANNER.md, "pmd-connect: raising j").
  int connect_stall = 10;
  // pmd-connect: a shortcut of the found path is checked only if it saves at
  // least this fraction of the path's length (docs/PLANNER.md).
  double connect_shortcut_gain = 0.03;
};

}  // namespace handplan
