// ns per configuration check, the reference check against the batched one,
// on the configurations a planner checks: the points of short edges (an
// RRT-Connect extension: 0.1 long in planning coordinates, 16 points at the
// default 0.01 resolution) from around the start-goal line, split into free
// edges and colliding ones.
//   single/ref, single/batched   one configuration per call (config_free,
//                                config_free_batched): every point of the edges
//   raked                        whole edges, kBatchLanes points per batch in
//                                bisection order (end, midpoint, quarters, ...),
//                                stopping at the first colliding batch; the
//                                time per configuration counts the evaluated ones
//
//   build/tools/bench_check [--benchmark_filter=...] [google benchmark options]
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/planning_space.hpp"
#include "handplan/planner/rng.hpp"
#include "scenario_io.hpp"

using namespace handplan;

// GCC 12 -O3 warns that the tail of a fixed-max-size Eigen vector "may be used
// uninitialized" after inlining a vectorized dot product over a short vector
// (a false positive: Eigen reads only size() entries).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace {

constexpr int kEdgePoints = 16;
constexpr int kEdges = 256;

struct EdgeSet {
  io::ScenarioFile scenario;
  std::unique_ptr<CollisionWorld> world;
  std::vector<std::vector<DofVector>> free_edges, colliding_edges;  // joint values, bisection order
};

// The points i/16 of the edge in bisection order: the end, 8, 4, 12, 2, 6, ...
std::vector<int> bisection_order() {
  std::vector<int> order{kEdgePoints};
  for (int step = kEdgePoints / 2; step >= 1; step /= 2) {
    for (int i = step; i < kEdgePoints; i += 2 * step) order.push_back(i);
  }
  return order;
}

EdgeSet make_edges(const std::string& name) {
  EdgeSet set;
  set.scenario = io::load_scenario(std::string(HANDPLAN_BENCH_CONFIG_DIR) + "/scenarios/" + name + ".json");
  set.world = std::make_unique<CollisionWorld>();
  if (set.world->init(set.scenario.robot.get(), set.scenario.scene.get()) != Status::Ok) return set;
  PlanningSpace space(set.scenario.robot.get());
  DofVector xs, xg;
  if (space.from_joints(set.scenario.start.q, xs) != Status::Ok || space.from_joints(set.scenario.goal.q, xg) != Status::Ok) {
    return set;
  }
  Rng rng(42);
  const std::vector<int> order = bisection_order();
  int guard = 0;
  while ((set.free_edges.size() < kEdges || set.colliding_edges.size() < kEdges) && ++guard < 1000000) {
    // An edge starting at a free point near the line, 0.1 long in a random direction.
    DofVector a = xs + rng.uniform() * (xg - xs);
    for (int i = 0; i < a.size(); ++i) a[i] += rng.uniform(-0.1, 0.1);
    DofVector dir(a.size());
    for (int i = 0; i < a.size(); ++i) dir[i] = rng.uniform(-1.0, 1.0);
    const DofVector b = a + (0.1 / dir.norm()) * dir;
    DofVector q;
    if (!space.to_joints(a, q) || !set.world->config_free(q)) continue;
    std::vector<DofVector> points;
    bool inside = true, free = true;
    for (int i : order) {
      if (!space.to_joints(a + (static_cast<double>(i) / kEdgePoints) * (b - a), q) || !set.world->within_ranges(q)) {
        inside = false;
        break;
      }
      free = set.world->config_free(q) && free;
      points.push_back(q);
    }
    if (!inside) continue;
    auto& bucket = free ? set.free_edges : set.colliding_edges;
    if (bucket.size() < kEdges) bucket.push_back(points);
  }
  return set;
}

EdgeSet& edges(const std::string& name) {
  static std::vector<std::unique_ptr<EdgeSet>> cache;
  for (auto& e : cache) {
    if (e->scenario.name == name || e->scenario.path.find(name + ".json") != std::string::npos) return *e;
  }
  cache.push_back(std::make_unique<EdgeSet>(make_edges(name)));
  return *cache.back();
}

void single(benchmark::State& state, const std::string& name, bool colliding, bool batched) {
  EdgeSet& set = edges(name);
  const auto& bucket = colliding ? set.colliding_edges : set.free_edges;
  if (bucket.empty()) {
    state.SkipWithError("no edges");
    return;
  }
  std::vector<DofVector> qs;
  for (const auto& e : bucket) qs.insert(qs.end(), e.begin(), e.end());
  std::size_t i = 0;
  long free = 0;
  for (auto _ : state) {
    const DofVector& q = qs[i];
    free += batched ? set.world->config_free_batched(q) : set.world->config_free(q);
    i = i + 1 == qs.size() ? 0 : i + 1;
  }
  benchmark::DoNotOptimize(free);
  state.counters["free_share"] = static_cast<double>(free) / static_cast<double>(state.iterations());
}

void raked(benchmark::State& state, const std::string& name, bool colliding) {
  EdgeSet& set = edges(name);
  const auto& bucket = colliding ? set.colliding_edges : set.free_edges;
  if (bucket.empty()) {
    state.SkipWithError("no edges");
    return;
  }
  const int dofs = set.scenario.robot->dof_count;
  // Each edge as its batches of kBatchLanes points.
  std::vector<std::vector<JointBatch>> batches;
  for (const auto& e : bucket) {
    std::vector<JointBatch> edge;
    for (std::size_t first = 0; first < e.size(); first += kBatchLanes) {
      JointBatch b;
      b.count = static_cast<int>(std::min<std::size_t>(kBatchLanes, e.size() - first));
      for (int l = 0; l < b.count; ++l) {
        for (int d = 0; d < dofs; ++d) b.q[static_cast<std::size_t>(d)][static_cast<std::size_t>(l)] = e[first + l][d];
      }
      edge.push_back(b);
    }
    batches.push_back(edge);
  }
  std::size_t i = 0;
  std::int64_t evaluated = 0;
  long blocked = 0;
  set.world->stats = CollisionStats{};
  for (auto _ : state) {
    for (JointBatch& b : batches[i]) {
      BatchResult r;
      set.world->batch_free(b, BatchMode::AnyCollision, 0u, r);
      evaluated += r.evaluated;
      if (r.colliding != 0u) {
        ++blocked;
        break;
      }
    }
    i = i + 1 == batches.size() ? 0 : i + 1;
  }
  benchmark::DoNotOptimize(blocked);
  const CollisionStats& st = set.world->stats;
  const double per = 1.0 / static_cast<double>(evaluated);
  state.counters["narrow_per_config"] = static_cast<double>(st.tests + st.axis_rejects) * per;
  state.counters["axis_per_config"] = static_cast<double>(st.axis_rejects) * per;
  state.counters["ccd_per_config"] = static_cast<double>(st.ccd_calls) * per;
  state.counters["lane_narrow_per_config"] = static_cast<double>(st.lane_narrow) * per;
  state.counters["configs_per_edge"] = static_cast<double>(evaluated) / static_cast<double>(state.iterations());
  // Time per evaluated configuration, in ns.
  state.counters["ns_per_config"] = benchmark::Counter(static_cast<double>(evaluated), benchmark::Counter::kIsRate |
                                                                                          benchmark::Counter::kInvert);
}

}  // namespace

int main(int argc, char** argv) {
  // HANDPLAN_BENCH_ITERATIONS=N: a fixed iteration count (for callgrind's instruction counts).
  const char* fixed = std::getenv("HANDPLAN_BENCH_ITERATIONS");
  const long iterations = fixed != nullptr ? std::atol(fixed) : 0;
  for (const std::string name : {"iros09-scenario1", "iros09-scenario2", "clutter-32-seed5"}) {
    for (const bool colliding : {false, true}) {
      const std::string kind = colliding ? "/colliding" : "/free";
      benchmark::internal::Benchmark* b[3] = {
          benchmark::RegisterBenchmark(("single/ref/" + name + kind).c_str(), single, name, colliding, false),
          benchmark::RegisterBenchmark(("single/batched/" + name + kind).c_str(), single, name, colliding, true),
          benchmark::RegisterBenchmark(("raked/" + name + kind).c_str(), raked, name, colliding)};
      if (iterations > 0) {
        for (auto* x : b) x->Iterations(iterations);
      }
    }
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
