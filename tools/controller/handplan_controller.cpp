// handplan-controller: a real 1 kHz controller process on the host, with the
// SIL mock for devices. Each period (absolute deadlines, clock_nanosleep):
// handplan_tick(), then the mock moves one period, then — while a plan is in
// progress — handplan_plan_step() with a bounded check budget. It plans the
// scenario incrementally inside the loop, executes the path, and prints the
// tracking error, the deadline misses and the tick and plan-step times.
// Exit 0 when the goal is reached at rest, within --goal-tolerance, without
// contact; 1 otherwise; 2 for bad arguments or files, or a lost write to
// stdout; 3 for a file beyond a compiled capacity (docs/FORMATS.md).
#include <sys/mman.h>
#include <sched.h>
#include <time.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <exception>
#include <string>
#include <vector>

#include "output_file.hpp"
#include "range_options.hpp"
#include "sil_rig.hpp"

namespace {

using Clock = std::int64_t;  // ns, CLOCK_MONOTONIC

Clock now_ns() {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<Clock>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

timespec to_timespec(Clock t) {
  timespec ts{};
  ts.tv_sec = static_cast<time_t>(t / 1'000'000'000);
  ts.tv_nsec = static_cast<long>(t % 1'000'000'000);
  return ts;
}

// Median and maximum of a sample of durations (ns), in microseconds.
struct Summary {
  double median_us = 0.0;
  double max_us = 0.0;
  std::size_t count = 0;
};
Summary summarize(std::vector<Clock> v) {
  Summary s;
  s.count = v.size();
  if (v.empty()) return s;
  std::sort(v.begin(), v.end());
  s.median_us = static_cast<double>(v[v.size() / 2]) / 1000.0;
  s.max_us = static_cast<double>(v.back()) / 1000.0;
  return s;
}


// The option ranges (docs/FORMATS.md): the loop reserves its statistics for
// max_seconds of periods up front (24 B per period: 86 MB at the bound).
constexpr double kMaxLoopSeconds = 3600.0;
constexpr std::int64_t kMaxPlanBudget = 1'000'000'000;

int run(int argc, char** argv) {
  namespace options = handplan::options;
  CLI::App app{"handplan-controller: plan and execute a scenario in a 1 kHz loop on the SIL mock"};
  std::string scenario = std::string(HANDPLAN_CONTROLLER_CONFIG_DIR) + "/scenarios/iros09-scenario2.json";
  std::uint64_t seed = 0;
  bool seed_given = false;
  std::int64_t budget = 40;
  double max_seconds = 60.0;
  bool no_noise = false;
  bool realtime = true;
  double goal_tolerance = 0.01;
  std::string planner = handplan_planner_name(HANDPLAN_PLANNER_PMD_CONNECT);
  app.add_option("scenario", scenario, "scenario file (default: iros09-scenario2)");
  app.add_option("--planner", planner, "the firmware's planner: pmd-connect (the default) or pmd (the paper's FIND PATH)")
      ->check(CLI::IsMember(std::vector<std::string>{handplan_planner_name(HANDPLAN_PLANNER_PMD_CONNECT),
                                                     handplan_planner_name(HANDPLAN_PLANNER_PMD)}));
  options::add_unsigned_option(app, "--seed", seed, "planner seed (default: the scenario's planner.seed)")
      ->each([&seed_given](const std::string&) { seed_given = true; });
  options::add_integer_option(app, "--plan-budget", budget, 1, kMaxPlanBudget,
                              "collision checks per plan step, one step per period (default 40)");
  options::add_real_option(app, "--max-seconds", max_seconds, options::RealRange{0.0, kMaxLoopSeconds, true, false},
                           "give up after this much loop time, s (default 60)");
  options::add_real_option(app, "--goal-tolerance", goal_tolerance, options::RealRange{0.0, 1.0, true, false},
                           "rad, per joint, for 'goal reached' (default 0.01)");
  app.add_flag("--no-noise", no_noise, "switch the mock's sensor noise off");
  app.add_flag("!--no-realtime", realtime, "do not ask for SCHED_FIFO and locked memory");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // --help: 0; bad arguments: 2
    return rc == 0 ? 0 : 2;
  }

  std::unique_ptr<handplan::controller::SilRig> rig;
  try {
    handplan::controller::RigOptions opt;
    opt.scenario = scenario;
    opt.noise = !no_noise;
    rig = std::make_unique<handplan::controller::SilRig>(opt);
  } catch (const handplan::io::CapacityError& e) {
    std::fprintf(stderr, "handplan-controller: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handplan-controller: %s\n", e.what());
    return 2;
  }
  if (!seed_given) seed = rig->scenario().params.seed;
  const int n = rig->dof_count();

  // Real-time set-up where the machine allows it (not required: the loop
  // counts its deadline misses either way).
  bool got_fifo = false, got_lock = false;
  if (realtime) {
    sched_param sp{};
    sp.sched_priority = 80;
    got_fifo = sched_setscheduler(0, SCHED_FIFO, &sp) == 0;
    got_lock = mlockall(MCL_CURRENT | MCL_FUTURE) == 0;
  }

  handplan_config config = rig->config();
  config.planner = planner == handplan_planner_name(HANDPLAN_PLANNER_PMD) ? HANDPLAN_PLANNER_PMD : HANDPLAN_PLANNER_PMD_CONNECT;
  handplan_status st = handplan_init(&config);
  if (st != HANDPLAN_OK) {
    std::fprintf(stderr, "handplan-controller: init: %s\n", handplan_status_name(st));
    return 1;
  }
  const auto& obstacles = rig->obstacles();
  st = handplan_set_scene(obstacles.data(), static_cast<int>(obstacles.size()));
  if (st != HANDPLAN_OK) {
    std::fprintf(stderr, "handplan-controller: set_scene: %s\n", handplan_status_name(st));
    return 1;
  }
  const handplan_plan_request request = rig->request(seed);

  const Clock period = static_cast<Clock>(std::llround(config.period * 1e9));
  const std::int64_t max_cycles = static_cast<std::int64_t>(max_seconds / config.period);
  std::vector<Clock> tick_times, plan_times, cycle_work;
  std::vector<double> following;
  tick_times.reserve(static_cast<std::size_t>(max_cycles));
  cycle_work.reserve(static_cast<std::size_t>(max_cycles));
  plan_times.reserve(100000);
  following.reserve(static_cast<std::size_t>(max_cycles));

  enum class Phase { Plan, Execute, Done, Failed } phase = Phase::Plan;
  std::int64_t misses = 0, plan_misses = 0, cycles = 0, plan_begin_cycle = 0, plan_end_cycle = -1, exec_begin_cycle = -1;
  handplan_status final_status = HANDPLAN_OK;
  std::int64_t max_step_checks = 0, worst_step_checks = 0;
  Clock worst_step_time = 0;
  handplan_execution_info info{};

  Clock deadline = now_ns();
  for (; cycles < max_cycles && phase != Phase::Done && phase != Phase::Failed; ++cycles) {
    deadline += period;
    const Clock t0 = now_ns();
    const handplan_status tick = handplan_tick();
    const Clock t1 = now_ns();
    tick_times.push_back(t1 - t0);
    rig->step();  // the devices move for one period

    if (phase == Phase::Plan) {
      if (cycles == 0) {
        st = handplan_plan_begin(&request);
        if (st != HANDPLAN_OK) {
          std::fprintf(stderr, "handplan-controller: plan_begin: %s\n", handplan_status_name(st));
          final_status = st;
          phase = Phase::Failed;
          continue;
        }
      }
      handplan_plan_info before{};
      handplan_get_plan_info(&before);
      const Clock p0 = now_ns();
      st = handplan_plan_step(budget);
      const Clock step_time = now_ns() - p0;
      plan_times.push_back(step_time);
      handplan_plan_info after{};
      handplan_get_plan_info(&after);
      const std::int64_t spent = after.collision_checks - before.collision_checks;
      if (spent > max_step_checks) max_step_checks = spent;
      if (step_time > worst_step_time) {
        worst_step_time = step_time;
        worst_step_checks = spent;
      }
      if (st == HANDPLAN_OK) {
        plan_end_cycle = cycles;
        st = handplan_execute();
        if (st != HANDPLAN_OK) {
          std::fprintf(stderr, "handplan-controller: execute: %s\n", handplan_status_name(st));
          final_status = st;
          phase = Phase::Failed;
        } else {
          exec_begin_cycle = cycles;
          phase = Phase::Execute;
        }
      } else if (st != HANDPLAN_IN_PROGRESS) {
        std::fprintf(stderr, "handplan-controller: planning ended: %s\n", handplan_status_name(st));
        final_status = st;
        phase = Phase::Failed;
      }
    } else if (phase == Phase::Execute) {
      handplan_get_execution(&info);
      if (info.state == HANDPLAN_STATE_EXECUTING) following.push_back(info.following_error);
      if (tick < 0) {
        final_status = tick;
        phase = Phase::Failed;
      } else if (tick == HANDPLAN_OK && info.goal_reached) {
        phase = Phase::Done;
      }
    }

    const Clock end = now_ns();
    cycle_work.push_back(end - t0);
    if (end > deadline) {  // this cycle's work ran past its deadline
      ++misses;
      if (phase == Phase::Plan || plan_end_cycle == cycles) ++plan_misses;
    }
    const timespec wake = to_timespec(deadline);
    while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &wake, nullptr) != 0) {
    }
  }

  handplan_get_execution(&info);
  handplan_plan_info pinfo{};
  handplan_get_plan_info(&pinfo);
  std::vector<double> truth(static_cast<std::size_t>(n));
  rig->mock().true_positions(truth.data(), n);
  const std::vector<double> goal = rig->goal();
  const double goal_error = handplan::controller::max_joint_difference(truth.data(), goal.data(), n);
  const bool contact = rig->mock().contact_cycle() >= 0;
  handplan_shutdown();

  const Summary ticks = summarize(tick_times);
  const Summary plans = summarize(plan_times);
  const Summary work = summarize(cycle_work);
  std::sort(following.begin(), following.end());
  const double fe_median = following.empty() ? 0.0 : following[following.size() / 2];
  const double fe_max = following.empty() ? 0.0 : following.back();

  std::printf("handplan-controller: %s, %s, seed %llu, period %.3f ms, plan budget %lld checks/step\n",
              rig->scenario().name.c_str(), handplan_planner_name(config.planner), static_cast<unsigned long long>(seed),
              config.period * 1e3, static_cast<long long>(budget));
  std::printf("  real-time: SCHED_FIFO %s, memory locked %s\n", got_fifo ? "yes" : "no (not permitted)",
              got_lock ? "yes" : "no");
  std::printf("  planning: %s at j = %d, %d nodes, %lld checks, %zu plan steps over %lld cycles\n",
              handplan_status_name(pinfo.status), pinfo.dimension, pinfo.nodes,
              static_cast<long long>(pinfo.collision_checks), plans.count,
              static_cast<long long>(plan_end_cycle >= 0 ? plan_end_cycle - plan_begin_cycle + 1 : cycles));
  std::printf("  execution: %d waypoints, %.3f s trajectory, %lld cycles\n", pinfo.waypoint_count,
              info.trajectory_duration, static_cast<long long>(exec_begin_cycle >= 0 ? cycles - exec_begin_cycle : 0));
  std::printf("  tracking (following) error: median %.3g mrad, max %.3g mrad over %zu executing ticks\n",
              fe_median * 1e3, fe_max * 1e3, following.size());
  std::printf("  tick time: median %.2f us, worst %.2f us (%zu ticks)\n", ticks.median_us, ticks.max_us, ticks.count);
  std::printf("  plan-step time: median %.2f us, worst %.2f us (%zu steps)\n", plans.median_us, plans.max_us,
              plans.count);
  std::printf("  plan-step checks: at most %lld in one step; the slowest step did %lld\n",
              static_cast<long long>(max_step_checks), static_cast<long long>(worst_step_checks));
  std::printf("  cycle work (tick + mock + plan step): median %.2f us, worst %.2f us\n", work.median_us, work.max_us);
  std::printf("  deadline misses: %lld of %lld cycles (%lld while planning)\n", static_cast<long long>(misses),
              static_cast<long long>(cycles), static_cast<long long>(plan_misses));
  const bool ok = phase == Phase::Done && goal_error <= goal_tolerance && !contact;
  // "goal reached" only for exit 0; otherwise what stopped it.
  const char* outcome = "goal reached";
  if (!ok) {
    if (phase == Phase::Failed) {
      outcome = handplan_status_name(final_status);
    } else if (phase != Phase::Done) {
      outcome = phase == Phase::Plan ? "time up while planning" : "time up while executing";
    } else if (contact) {
      outcome = "contact";
    } else {
      outcome = "not at the goal (error above --goal-tolerance)";
    }
  }
  std::printf("  final: %s, goal error %.3g mrad (true positions), contact %s\n", outcome, goal_error * 1e3,
              contact ? "YES" : "none");
  return ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
  int code = 2;
  try {
    code = run(argc, argv);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "handplan-controller: %s\n", e.what());
    code = 2;
  }
  if (!handplan::io::flush_stdout()) {
    std::fprintf(stderr, "handplan-controller: cannot write the output to stdout\n");
    return 2;
  }
  return code;
}
