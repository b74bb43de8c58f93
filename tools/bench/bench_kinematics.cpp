// Micro-benchmarks of the geometry core on sah_arm3: forward kinematics of the
// whole tree, and one full-configuration collision check (self + scene) on the
// paper's scene (config/scenarios/iros09-scenario1.json).
//   build/tools/bench_kinematics [--benchmark_repetitions=10 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>

#include <memory>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/geometry/kinematics.hpp"
#include "handplan/planner/rng.hpp"
#include "scenario_io.hpp"

using namespace handplan;

namespace {

const io::ScenarioFile& scenario() {
  static const io::ScenarioFile s = io::load_scenario(std::string(HANDPLAN_BENCH_CONFIG_DIR) + "/scenarios/iros09-scenario1.json");
  return s;
}

// Random configurations inside the joint ranges, fixed seed.
std::vector<DofVector> random_configs(const RobotModel& robot, int n) {
  Rng rng(42);
  std::vector<DofVector> out;
  for (int i = 0; i < n; ++i) {
    DofVector q(robot.dof_count);
    for (int d = 0; d < robot.dof_count; ++d) {
      q[d] = rng.uniform(robot.dofs[static_cast<std::size_t>(d)].lower, robot.dofs[static_cast<std::size_t>(d)].upper);
    }
    out.push_back(q);
  }
  return out;
}

void BM_ForwardKinematics(benchmark::State& state) {
  const RobotModel& robot = *scenario().robot;
  const auto qs = random_configs(robot, 256);
  FramePoses poses;
  std::size_t i = 0;
  for (auto _ : state) {
    forward_kinematics(robot, qs[i++ & 255], poses);
    benchmark::DoNotOptimize(poses.world[static_cast<std::size_t>(robot.frame_count - 1)].t);
  }
}
BENCHMARK(BM_ForwardKinematics);

void BM_FullConfigurationCheck(benchmark::State& state) {
  const io::ScenarioFile& s = scenario();
  auto world = std::make_unique<CollisionWorld>();
  if (world->init(s.robot.get(), s.scene.get()) != Status::Ok) {
    state.SkipWithError("collision world init failed");
    return;
  }
  // Configurations on the start-goal line (what the planner checks most).
  std::vector<DofVector> qs;
  for (int i = 0; i < 256; ++i) {
    const double t = i / 255.0;
    qs.push_back(s.start.q + t * (s.goal.q - s.start.q));
  }
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    free += world->config_free(qs[i++ & 255]) ? 1 : 0;
  }
  benchmark::DoNotOptimize(free);
  state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FullConfigurationCheck);

void BM_FullConfigurationCheckRandom(benchmark::State& state) {
  const io::ScenarioFile& s = scenario();
  auto world = std::make_unique<CollisionWorld>();
  if (world->init(s.robot.get(), s.scene.get()) != Status::Ok) {
    state.SkipWithError("collision world init failed");
    return;
  }
  const auto qs = random_configs(*s.robot, 256);
  std::size_t i = 0, free = 0;
  for (auto _ : state) {
    free += world->config_free(qs[i++ & 255]) ? 1 : 0;
  }
  benchmark::DoNotOptimize(free);
  state.counters["free_fraction"] = static_cast<double>(free) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_FullConfigurationCheckRandom);

}  // namespace

BENCHMARK_MAIN();
