// The one translation unit that includes OMPL (see ompl_query.hpp).
#include "ompl_query.hpp"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <memory>
#include <mutex>
#include <stdexcept>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/PlannerTerminationCondition.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/config.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/SimpleSetup.h>
#include <ompl/geometric/planners/kpiece/KPIECE1.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/geometric/planners/prm/PRM.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "handplan/planner/query.hpp"
#include "naturalness.hpp"
#include "result_io.hpp"

#include <fstream>

namespace ob = ompl::base;
namespace og = ompl::geometric;

namespace handplan::ompl_bench {
namespace {

// handplan's checker behind OMPL's interface. OMPL's PRM runs a second
// thread (it looks for a solution while the first grows the roadmap); that
// thread only adds goal states when the goal can sample more than one, which a
// single goal state cannot, but the checker is not thread-safe, so a lock
// serializes every call anyway (uncontended: tens of ns on a check of µs).
class CheckerValidity final : public ob::StateValidityChecker {
 public:
  CheckerValidity(const ob::SpaceInformationPtr& si, ConfigChecker& checker, int dims)
      : ob::StateValidityChecker(si), checker_(checker), dims_(dims) {}

  bool isValid(const ob::State* state) const override {
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    std::lock_guard<std::mutex> lock(mutex_);
    ++calls_;
    x_.resize(dims_);
    for (int i = 0; i < dims_; ++i) x_[i] = values[i];
    return checker_.valid(x_);
  }

  std::int64_t calls() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return calls_;
  }

 private:
  ConfigChecker& checker_;
  int dims_;
  mutable std::mutex mutex_;
  mutable std::int64_t calls_ = 0;
  mutable DofVector x_;
};

// handplan's edge check behind OMPL's MotionValidator: the segment's end,
// then its bisection points (the order of OMPL's DiscreteMotionValidator and
// of handplan's local planner), handed to ConfigChecker::valid_batch a batch
// at a time: raked through the batched checker (or one at a time with the
// reference one). Every configuration evaluated is counted.
class BatchedMotionValidator final : public ob::MotionValidator {
 public:
  BatchedMotionValidator(const ob::SpaceInformationPtr& si, ConfigChecker& checker, int dims, double resolution)
      : ob::MotionValidator(si), checker_(checker), dims_(dims), resolution_(resolution) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    to_vector(s1, from_);
    to_vector(s2, to_);
    LocalPlanner<handplan::CheckerValidity> local(handplan::CheckerValidity{&checker_}, resolution_);
    const bool ok = local.check_segment(from_, to_, true);
    calls_ += local.checks();
    ok ? ++valid_ : ++invalid_;
    return ok;
  }
  // The last valid state is not searched for: on a blocked motion, the start.
  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const bool ok = checkMotion(s1, s2);
    if (!ok) {
      if (last_valid.first != nullptr) si_->copyState(last_valid.first, s1);
      last_valid.second = 0.0;
    }
    return ok;
  }

  std::int64_t calls() const { return calls_; }

 private:
  void to_vector(const ob::State* state, DofVector& x) const {
    const auto* values = state->as<ob::RealVectorStateSpace::StateType>()->values;
    x.resize(dims_);
    for (int i = 0; i < dims_; ++i) x[i] = values[i];
  }

  ConfigChecker& checker_;
  int dims_;
  double resolution_;
  mutable DofVector from_, to_;
  mutable std::int64_t calls_ = 0;
};

ob::PlannerPtr make_planner(const std::string& name, const ob::SpaceInformationPtr& si) {
  if (name == "ompl-prm") return std::make_shared<og::PRM>(si);
  if (name == "ompl-lazyprm") return std::make_shared<og::LazyPRM>(si);
  if (name == "ompl-rrtconnect" || name == "ompl-rrtconnect-batched") return std::make_shared<og::RRTConnect>(si);
  if (name == "ompl-kpiece") return std::make_shared<og::KPIECE1>(si);
  throw std::invalid_argument("unknown OMPL planner '" + name + "'");
}

struct CpuTimes {
  double process_us = 0.0;  // every thread of this process
  double thread_us = 0.0;   // the calling thread
};

// The kernel's per-thread run time, to the nanosecond (getrusage's user/system
// split is tick-sampled and can be off by a tick on a query of a few ms).
double clock_us(clockid_t clock) {
  timespec t{};
  if (clock_gettime(clock, &t) != 0) return 0.0;
  return static_cast<double>(t.tv_sec) * 1e6 + static_cast<double>(t.tv_nsec) * 1e-3;
}

CpuTimes cpu_now() { return CpuTimes{clock_us(CLOCK_PROCESS_CPUTIME_ID), clock_us(CLOCK_THREAD_CPUTIME_ID)}; }

double us_between(std::chrono::steady_clock::time_point a, std::chrono::steady_clock::time_point b) {
  return std::chrono::duration<double, std::micro>(b - a).count();
}

}  // namespace

const std::vector<std::string>& ompl_planner_names() {
  static const std::vector<std::string> names{"ompl-prm", "ompl-lazyprm", "ompl-rrtconnect", "ompl-rrtconnect-batched",
                                              "ompl-kpiece"};
  return names;
}

bool is_ompl_planner(const std::string& name) {
  const auto& names = ompl_planner_names();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string ompl_version() {
  return std::to_string(OMPL_MAJOR_VERSION) + "." + std::to_string(OMPL_MINOR_VERSION) + "." +
         std::to_string(OMPL_PATCH_VERSION);
}

std::vector<std::string> ompl_status_names() {
  std::vector<std::string> names;
  for (int i = 0; i < ob::PlannerStatus::TYPE_COUNT; ++i) {
    names.push_back(ob::PlannerStatus(static_cast<ob::PlannerStatus::StatusType>(i)).asString());
  }
  // OMPL 1.5's asString has no text for ABORT (it says "Unknown status").
  if (names[ob::PlannerStatus::ABORT] == names[ob::PlannerStatus::UNKNOWN]) names[ob::PlannerStatus::ABORT] = "Abort";
  return names;
}

int ompl_exact_solution_status() { return ob::PlannerStatus::EXACT_SOLUTION; }
int ompl_abort_status() { return ob::PlannerStatus::ABORT; }
int ompl_crash_status() { return ob::PlannerStatus::CRASH; }

RunRecord run_ompl_query(const io::ScenarioFile& s, const PlannerParams& params, const std::string& planner,
                         std::uint64_t seed, const OmplSettings& settings) {
  // First of all: no OMPL RNG may exist before the seed is set.
  ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed));
  ompl::msg::setLogLevel(ompl::msg::LOG_WARN);

  RunRecord rec;
  rec.planner = planner;
  rec.seed = seed;

  auto checker = std::make_unique<ConfigChecker>();
  if (checker->init(s.robot.get(), s.scene.get()) != Status::Ok) throw std::runtime_error("ConfigChecker::init failed");
  checker->use(params.checker);
  // The same front door as handplan's planners (start and goal into planning
  // coordinates, both checked); its checks are not counted here, OMPL checks
  // start and goal again inside solve().
  PlanRequest request;
  request.start = s.start.q;
  request.goal = s.goal.q;
  request.params = params;
  DofVector x_start, x_goal;
  const Status front = prepare_query(*checker, request, x_start, x_goal, nullptr, nullptr);
  if (front != Status::Ok) {
    rec.status = status_name(front);
    rec.status_enum = front == Status::GoalInCollision ? ob::PlannerStatus::INVALID_GOAL : ob::PlannerStatus::INVALID_START;
    return rec;
  }

  const int dims = checker->space().dims();
  auto space = std::make_shared<ob::RealVectorStateSpace>(static_cast<unsigned int>(dims));
  space->setBounds(0.0, 1.0);
  og::SimpleSetup ss(space);
  const ob::SpaceInformationPtr si = ss.getSpaceInformation();
  auto validity = std::make_shared<CheckerValidity>(si, *checker, dims);
  ss.setStateValidityChecker(validity);
  si->setStateValidityCheckingResolution(params.edge_resolution / space->getMaximumExtent());
  std::shared_ptr<BatchedMotionValidator> motions;
  if (planner == "ompl-rrtconnect-batched") {
    motions = std::make_shared<BatchedMotionValidator>(si, *checker, dims, params.edge_resolution);
    si->setMotionValidator(motions);
  }
  ob::ScopedState<> start(space), goal(space);
  for (int i = 0; i < dims; ++i) {
    start[static_cast<unsigned int>(i)] = x_start[i];
    goal[static_cast<unsigned int>(i)] = x_goal[i];
  }
  ss.setStartAndGoalStates(start, goal);
  ss.setPlanner(make_planner(planner, si));

  const auto t0 = std::chrono::steady_clock::now();
  const CpuTimes c0 = cpu_now();
  ss.setup();
  const auto t_setup = std::chrono::steady_clock::now();
  const ob::PlannerStatus status = ss.solve(ob::timedPlannerTerminationCondition(settings.time_limit_s));
  const bool exact = status == ob::PlannerStatus::EXACT_SOLUTION;
  const auto t_solved = std::chrono::steady_clock::now();
  if (exact && settings.simplify && params.smoothing && params.smoothing_attempts > 0) {
    og::PathSimplifier simplifier(si);
    const auto attempts = static_cast<unsigned int>(params.smoothing_attempts);
    simplifier.shortcutPath(ss.getSolutionPath(), attempts, attempts, 1.0);
  }
  const auto t1 = std::chrono::steady_clock::now();
  const CpuTimes c1 = cpu_now();

  rec.time_us = us_between(t0, t1);
  rec.setup_us = us_between(t0, t_setup);
  rec.simplify_us = us_between(t_solved, t1);
  rec.cpu_us = c1.process_us - c0.process_us;
  rec.main_cpu_us = c1.thread_us - c0.thread_us;
  rec.checks = validity->calls() + (motions != nullptr ? motions->calls() : 0);
  rec.status = status.asString();
  rec.status_enum = static_cast<int>(ob::PlannerStatus::StatusType(status));
  rec.solved = exact;

  ob::PlannerData data(si);
  ss.getPlannerData(data);
  rec.nodes = static_cast<double>(data.numVertices());
  ss.getPlanner()->params().getParams(rec.settings);
  si->params().getParams(rec.settings);
  rec.settings["longest_valid_segment_length"] = std::to_string(space->getLongestValidSegmentLength());
  rec.settings["time_limit"] = std::to_string(settings.time_limit_s);
  rec.settings["shortcut_attempts"] = std::to_string(settings.simplify && params.smoothing ? params.smoothing_attempts : 0);

  if (exact) {
    const og::PathGeometric& path = ss.getSolutionPath();
    std::vector<DofVector> waypoints;
    for (std::size_t i = 0; i < path.getStateCount(); ++i) {
      const auto* values = path.getState(static_cast<unsigned int>(i))->as<ob::RealVectorStateSpace::StateType>()->values;
      DofVector x(dims);
      for (int d = 0; d < dims; ++d) x[d] = values[d];
      waypoints.push_back(x);
    }
    double length = 0.0;
    for (std::size_t i = 1; i < waypoints.size(); ++i) length += checker->space().joint_distance(waypoints[i - 1], waypoints[i]);
    rec.path_length = length;
    const io::Naturalness n = io::path_naturalness(*s.robot, waypoints);
    rec.naturalness_mean = n.mean;
    rec.naturalness_max = n.max;
    rec.pmd_radius_mean = n.radius_mean;
    if (!settings.path_file.empty()) {
      std::ofstream f(settings.path_file);
      f << nlohmann::json{{"scenario", s.name}, {"planner", planner}, {"seed", seed},
                          {"path", io::path_json(s, waypoints.data(), waypoints.size())}}
               .dump(1)
        << "\n";
      if (!f) throw std::runtime_error("cannot write the path file " + settings.path_file);
    }
  }
  return rec;
}

}  // namespace handplan::ompl_bench
