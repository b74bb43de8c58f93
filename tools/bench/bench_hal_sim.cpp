// Micro-benchmarks of the execution side on sah_arm3: one SIL control cycle
// (robot HAL read + write through the driver tables, then the mock's step,
// with and without its contact check), the cost of the table's indirect call
// against a direct call, trajectory timing and one cursor sample.
//   build/tools/bench_hal_sim [--benchmark_repetitions=10 --benchmark_report_aggregates_only=true]
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <vector>

#include "handplan/hal/robot_hal.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/trajectory.hpp"
#include "handplan/sim/mock_robot.hpp"
#include "limits_io.hpp"
#include "robot_io.hpp"

using namespace handplan;

namespace {

// The robot file; without the generated hand geometry, a copy without it.
const RobotModel& robot() {
  static const std::unique_ptr<RobotModel> r = [] {
    const std::string dir = std::string(HANDPLAN_BENCH_CONFIG_DIR) + "/robots";
    if (std::filesystem::exists(dir + "/sah_hand_geometry.json")) return io::load_robot(dir + "/sah_arm3.json");
    nlohmann::json j;
    std::ifstream(dir + "/sah_arm3.json") >> j;
    j.erase("hand_geometry");
    const auto p = std::filesystem::temp_directory_path() / ("handplan_bench_" + std::to_string(::getpid()) + ".json");
    std::ofstream(p) << j.dump();
    auto loaded = io::load_robot(p.string());
    std::filesystem::remove(p);
    return loaded;
  }();
  return *r;
}

const MotionLimits& limits() {
  static const MotionLimits l =
      io::load_limits(std::string(HANDPLAN_BENCH_CONFIG_DIR) + "/robots/sah_arm3_limits.json", robot());
  return l;
}

DofVector rest(const RobotModel& r) {
  DofVector q(r.dof_count);
  for (int i = 0; i < r.dof_count; ++i) {
    const DofModel& d = r.dofs[static_cast<std::size_t>(i)];
    q[i] = d.lower + 0.3 * (d.upper - d.lower);
  }
  return q;
}

std::unique_ptr<sim::MockRobot> active_mock(bool contact, const Scene& scene) {
  sim::MockConfig c;
  sim::default_mock_config(robot(), &c);
  c.contact_check_every = contact ? 1 : 0;
  auto m = std::make_unique<sim::MockRobot>();
  const DofVector q = rest(robot());
  if (m->init(c, &robot(), &scene, q.data(), robot().dof_count) != Status::Ok) return nullptr;
  hal::RobotHal h = m->robot_hal();
  hal::robot_transition(h, hal::Transition::Configure);
  hal::robot_transition(h, hal::Transition::Activate);
  return m;
}

Scene one_ball() {
  Scene s;
  s.count = 1;
  s.obstacles[0].shape.type = ShapeType::Sphere;
  s.obstacles[0].shape.radius = 0.05;
  s.obstacles[0].shape.local.t = Vec3(0.3, -0.4, 0.2);
  return s;
}

void BM_SilCycle(benchmark::State& state) {
  const Scene scene = one_ball();
  auto m = active_mock(state.range(0) != 0, scene);
  if (!m) {
    state.SkipWithError("mock init failed");
    return;
  }
  hal::RobotHal h = m->robot_hal();
  hal::RobotState st;
  hal::RobotCommand cmd;
  DofVector q = rest(robot());
  const DofVector q0 = q;
  std::int64_t k = 0;
  for (auto _ : state) {
    hal::robot_read(h, &st);
    q[0] = q0[0] + 0.05 * std::sin(1e-3 * static_cast<double>(k++));
    hal::set_robot_command(&cmd, m->arm_joints(), q.data(), nullptr, static_cast<int>(q.size()),
                           hal::ControlMode::Position);
    hal::robot_write(h, &cmd);
    m->step();
    benchmark::DoNotOptimize(st);
  }
  state.SetLabel(state.range(0) != 0 ? "contact check every step" : "no contact check");
}
BENCHMARK(BM_SilCycle)->Arg(0)->Arg(1);

// The hand read through the driver table (one indirect call) and directly.
void BM_HandRead(benchmark::State& state) {
  const Scene scene;
  auto m = active_mock(false, scene);
  hal::HandDriverTable t = hal::make_hand_driver_table(m->hand());
  hal::HandState s;
  const bool table = state.range(0) != 0;
  for (auto _ : state) {
    if (table) {
      benchmark::DoNotOptimize(t.read(t.self, &s));
    } else {
      benchmark::DoNotOptimize(m->hand().read(&s));
    }
    benchmark::ClobberMemory();
  }
  state.SetLabel(table ? "through the table" : "direct");
}
BENCHMARK(BM_HandRead)->Arg(0)->Arg(1);

std::vector<DofVector> waypoints(int n) {
  Rng rng(7);
  std::vector<DofVector> w;
  for (int i = 0; i < n; ++i) {
    DofVector q(robot().dof_count);
    for (int d = 0; d < robot().dof_count; ++d) {
      const DofModel& m = robot().dofs[static_cast<std::size_t>(d)];
      q[d] = rng.uniform(m.lower, m.upper);
    }
    w.push_back(q);
  }
  return w;
}

void BM_TrajectoryCompute(benchmark::State& state) {
  const auto w = waypoints(static_cast<int>(state.range(0)));
  auto traj = std::make_unique<DefaultTrajectory>();
  for (auto _ : state) {
    benchmark::DoNotOptimize(traj->compute(w.data(), w.size(), limits(), 1e-3));
  }
  state.SetLabel(std::to_string(state.range(0)) + " waypoints");
}
BENCHMARK(BM_TrajectoryCompute)->Arg(8)->Arg(64);

void BM_CursorNext(benchmark::State& state) {
  const auto w = waypoints(8);
  auto traj = std::make_unique<DefaultTrajectory>();
  traj->compute(w.data(), w.size(), limits(), 1e-3);
  TrajectoryCursor c;
  c.start(traj->view(), 1e-3);
  TrajectorySample s;
  for (auto _ : state) {
    if (c.next(&s) == Status::Ok) c.start(traj->view(), 1e-3);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_CursorNext);

}  // namespace

BENCHMARK_MAIN();
