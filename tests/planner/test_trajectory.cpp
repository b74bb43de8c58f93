// Trajectory timing: the double-S profile, limits never exceeded at the
// control period (analytic values and finite differences of the sampled
// positions), every waypoint passed exactly, every sample on its segment,
// controlled stops, bad input, no allocation, collision-free samples.
#include <doctest/doctest.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <vector>

#include "alloc_counter.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/rng.hpp"
#include "handplan/planner/trajectory.hpp"
#include "limits_io.hpp"
#include "robot_io.hpp"
#include "command.hpp"
#include "test_support.hpp"

using namespace handplan;

#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#endif

namespace {

constexpr double kPeriod = 1e-3;
// Tolerances: analytic values may exceed a limit by rounding only; finite
// differences of positions add the rounding of q (~1e-16 rad) divided by
// dt^k, far below these.
constexpr double kRel = 1e-9;
constexpr double kFdRel = 1e-6;

// config/robots/sah_arm3.json; without the generated hand geometry, a copy
// without "hand_geometry" (arm shapes only).
std::unique_ptr<RobotModel> load_robot() {
  const std::string path = test::source_dir() + "/config/robots/sah_arm3.json";
  if (std::filesystem::exists(test::source_dir() + "/config/robots/sah_hand_geometry.json")) return io::load_robot(path);
  nlohmann::json j;
  {
    std::ifstream in(path);
    in >> j;
  }
  j.erase("hand_geometry");
  const std::string copy = test::scratch_path("sah_arm3.json");
  {
    std::ofstream out(copy);
    out << j.dump(2);
  }
  return io::load_robot(copy);
}

MotionLimits robot_limits(const RobotModel& robot) {
  return io::load_limits(test::source_dir() + "/config/robots/sah_arm3_limits.json", robot);
}

DofVector random_config(const RobotModel& robot, Rng& rng) {
  DofVector q(robot.dof_count);
  for (int i = 0; i < robot.dof_count; ++i) {
    const DofModel& d = robot.dofs[static_cast<std::size_t>(i)];
    q[i] = rng.uniform(d.lower, d.upper);
  }
  return q;
}

// Distance of q from the segment a-b, and its parameter.
double segment_distance(const DofVector& a, const DofVector& b, const DofVector& q, double* u) {
  const DofVector d = b - a;
  const double len2 = d.squaredNorm();
  *u = len2 > 0.0 ? std::clamp((q - a).dot(d) / len2, 0.0, 1.0) : 0.0;
  return (a + *u * d - q).norm();
}

struct SampledRun {
  std::vector<TrajectorySample> samples;
};

// Every sample of the cursor, to the end.
std::vector<TrajectorySample> sample_all(const TrajectoryView& view) {
  TrajectoryCursor c;
  REQUIRE(c.start(view, kPeriod) == Status::Ok);
  std::vector<TrajectorySample> out;
  TrajectorySample s;
  Status st = Status::InProgress;
  while (st == Status::InProgress) {
    st = c.next(&s);
    out.push_back(s);
    REQUIRE(out.size() < 10'000'000);
  }
  CHECK(st == Status::Ok);
  return out;
}

// Velocity, acceleration and jerk limits on the samples: analytic values,
// and first, second and third finite differences of the positions (averages
// of the derivative over the stencil, so bounded by the same limits).
void check_limits(const std::vector<TrajectorySample>& s, const MotionLimits& lim, bool check_jerk = true) {
  const int n = lim.dof_count;
  const double dt = kPeriod;
  for (std::size_t k = 0; k < s.size(); ++k) {
    for (int j = 0; j < n; ++j) {
      const auto J = static_cast<std::size_t>(j);
      const double v = lim.velocity[J], a = lim.acceleration[J], jk = lim.jerk[J];
      REQUIRE(std::fabs(s[k].velocity[j]) <= v * (1 + kRel));
      REQUIRE(std::fabs(s[k].acceleration[j]) <= a * (1 + kRel));
      if (k >= 1) {
        REQUIRE(std::fabs(s[k].position[j] - s[k - 1].position[j]) / dt <= v * (1 + kFdRel));
      }
      if (k >= 2) {
        const double d2 = s[k].position[j] - 2 * s[k - 1].position[j] + s[k - 2].position[j];
        REQUIRE(std::fabs(d2) / (dt * dt) <= a * (1 + kFdRel) + 1e-6);
      }
      if (check_jerk && k >= 3) {
        const double d3 = s[k].position[j] - 3 * s[k - 1].position[j] + 3 * s[k - 2].position[j] - s[k - 3].position[j];
        REQUIRE(std::fabs(d3) / (dt * dt * dt) <= jk * (1 + kFdRel) + 1e-3);
        // Jerk from the analytic accelerations too.
        REQUIRE(std::fabs(s[k].acceleration[j] - s[k - 1].acceleration[j]) / dt <= jk * (1 + kFdRel));
      }
    }
  }
}

}  // namespace

TEST_CASE("double-S profile: 0 -> 1 at rest, within v, a, j, monotone, every case of the closed form") {
  Rng rng(test::sweep_seed(3));
  const int runs = test::sweep_count(300);
  int v_reached = 0, a_reached = 0, v_not = 0, a_not = 0;
  for (int r = 0; r < runs; ++r) {
    const double v = std::exp(rng.uniform(-3.0, 3.0));
    const double a = std::exp(rng.uniform(-3.0, 3.0));
    const double j = rng.below(8) == 0 ? std::numeric_limits<double>::infinity() : std::exp(rng.uniform(-3.0, 5.0));
    CAPTURE(v);
    CAPTURE(a);
    CAPTURE(j);
    const SegmentProfile p = plan_segment_profile(v, a, j);
    REQUIRE(p.duration > 0.0);
    REQUIRE(std::isfinite(p.duration));
    CHECK(evaluate_profile(p, 0.0).u == 0.0);
    CHECK(evaluate_profile(p, p.duration).u == 1.0);
    CHECK(evaluate_profile(p, p.duration).du == 0.0);
    CHECK(p.peak_velocity <= v * (1 + kRel));
    CHECK(p.peak_accel <= a * (1 + kRel));
    // The peak reached is one of the limits, or the distance forbids it.
    const bool vr = p.peak_velocity >= v * (1 - 1e-9);
    const bool ar = p.peak_accel >= a * (1 - 1e-9);
    v_reached += vr;
    v_not += !vr;
    a_reached += ar;
    a_not += !ar;
    // Dense samples: within limits, u monotone, continuous.
    const int steps = 2000;
    PathState prev = evaluate_profile(p, 0.0);
    double max_du = 0.0;
    for (int k = 1; k <= steps; ++k) {
      const double t = p.duration * k / steps;
      const PathState s = evaluate_profile(p, t);
      REQUIRE(s.u >= prev.u - 1e-15);
      REQUIRE(s.u <= 1.0);
      REQUIRE(s.du >= -1e-12);
      REQUIRE(s.du <= v * (1 + kRel));
      REQUIRE(std::fabs(s.ddu) <= a * (1 + kRel));
      const double h = p.duration / steps;
      // The mean of u' over [t-h, t] is the difference quotient.
      REQUIRE((s.u - prev.u) / h <= v * (1 + 1e-6));
      if (std::isfinite(j)) REQUIRE(std::fabs(s.ddu - prev.ddu) <= j * h * (1 + 1e-6) + 1e-12);
      max_du = std::max(max_du, s.du);
      prev = s;
    }
    CHECK(max_du == doctest::Approx(p.peak_velocity).epsilon(1e-3));
    // Trapezoid, both limits reached: the textbook duration 1/v + v/a.
    if (std::isinf(j) && vr) CHECK(p.duration == doctest::Approx(1.0 / v + v / a).epsilon(1e-12));
    // A profile can never beat the bang-bang time with unlimited jerk.
    const double bound = vr ? 1.0 / v + v / a : 2.0 * std::sqrt(1.0 / a);
    CHECK(p.duration >= bound * (1 - 1e-12));
  }
  if (runs >= 100) {
    CHECK(v_reached > 0);
    CHECK(v_not > 0);
    CHECK(a_reached > 0);
    CHECK(a_not > 0);
  }
}

TEST_CASE("trajectory sweep on sah_arm3's limits: limits at 1 ms, waypoints exact, samples on their segments") {
  const auto robot = load_robot();
  const MotionLimits limits = robot_limits(*robot);
  REQUIRE(limits.dof_count == robot->dof_count);
  Rng rng(test::sweep_seed(7));
  const int runs = test::sweep_count(12);
  auto traj = std::make_unique<Trajectory<16>>();
  double longest = 0.0;
  for (int r = 0; r < runs; ++r) {
    CAPTURE(r);
    std::vector<DofVector> wps;
    const int count = 2 + static_cast<int>(rng.below(5));
    for (int i = 0; i < count; ++i) wps.push_back(random_config(*robot, rng));
    // Sometimes a repeated waypoint, or one joint only moving.
    if (rng.below(3) == 0) wps.insert(wps.begin() + 1, wps[1]);
    if (rng.below(3) == 0) {
      DofVector q = wps.back();
      const auto j = rng.below(static_cast<std::uint32_t>(robot->dof_count));
      const DofModel& d = robot->dofs[j];
      q[static_cast<int>(j)] = d.lower + 0.5 * (d.upper - d.lower);
      wps.push_back(q);
    }
    REQUIRE(traj->compute(wps.data(), wps.size(), limits, kPeriod) == Status::Ok);
    const TrajectoryView& view = traj->view();
    REQUIRE(traj->waypoint_count() == static_cast<int>(wps.size()));
    longest = std::max(longest, traj->duration());
    const std::vector<TrajectorySample> s = sample_all(view);
    // One sample per period, from 0 to the duration.
    CHECK(s.size() == static_cast<std::size_t>(std::llround(traj->duration() / kPeriod)) + 1);
    CHECK(s.front().time == 0.0);
    CHECK(s.back().time == doctest::Approx(traj->duration()).epsilon(1e-12));
    check_limits(s, limits);

    // Every waypoint is a sample, exactly, at rest.
    for (int i = 0; i < traj->waypoint_count(); ++i) {
      const double t = traj->waypoint_time(i);
      const auto k = static_cast<std::size_t>(std::llround(t / kPeriod));
      REQUIRE(k < s.size());
      CHECK(s[k].position == wps[static_cast<std::size_t>(i)]);
      CHECK(s[k].velocity.cwiseAbs().maxCoeff() == 0.0);
      TrajectorySample e;
      REQUIRE(traj->evaluate(t, &e) == Status::Ok);
      CHECK(e.position == wps[static_cast<std::size_t>(i)]);
    }
    // Every sample on its segment; u increases along it; velocity along it.
    for (std::size_t k = 0; k < s.size(); ++k) {
      const int seg = s[k].segment;
      REQUIRE(seg >= 0);
      REQUIRE(seg < std::max(1, traj->segment_count()));
      const DofVector& a = wps[static_cast<std::size_t>(seg)];
      const DofVector& b = wps[static_cast<std::size_t>(seg + 1)];
      double u = 0.0;
      const double dist = segment_distance(a, b, s[k].position, &u);
      CHECK(dist <= 1e-12 * (1.0 + (b - a).norm()));
      CHECK(s[k].u >= 0.0);
      CHECK(s[k].u <= 1.0);
      if (k > 0 && s[k - 1].segment == seg) CHECK(s[k].u >= s[k - 1].u);
      // Synchronized: the velocity is parallel to the segment, never against it.
      const DofVector d = b - a;
      const double dn = d.norm();
      if (dn > 0.0) {
        const double along = s[k].velocity.dot(d) / dn;
        CHECK((s[k].velocity - along * d / dn).norm() <= 1e-9 * (1.0 + s[k].velocity.norm()));
        CHECK(along >= -1e-12);
      }
    }
    // Each segment is as fast as its limits allow (up to the rounding of its
    // duration to whole periods): some joint reaches a velocity, acceleration
    // or jerk limit.
    for (int i = 0; i < traj->segment_count(); ++i) {
      const SegmentProfile& p = traj->segment(i);
      if (p.duration == 0.0) continue;
      double ratio = 0.0;
      const DofVector d = wps[static_cast<std::size_t>(i + 1)] - wps[static_cast<std::size_t>(i)];
      for (int j = 0; j < robot->dof_count; ++j) {
        const auto J = static_cast<std::size_t>(j);
        const double ts = p.time_scale;
        ratio = std::max({ratio, std::fabs(d[j]) * p.peak_velocity * ts / limits.velocity[J],
                          std::fabs(d[j]) * p.peak_accel * ts * ts / limits.acceleration[J],
                          std::fabs(d[j]) * p.jerk * ts * ts * ts / limits.jerk[J]});
      }
      CHECK(ratio >= 1.0 - kPeriod / p.duration * 3.0 - 1e-9);
    }
  }
  MESSAGE("longest random trajectory: " << longest << " s");
}

TEST_CASE("trapezoidal profiles (jerk unlimited) keep velocity and acceleration limits") {
  const auto robot = load_robot();
  MotionLimits limits = robot_limits(*robot);
  for (auto& j : limits.jerk) j = std::numeric_limits<double>::infinity();
  Rng rng(test::sweep_seed(8));
  auto traj = std::make_unique<Trajectory<8>>();
  for (int r = 0; r < test::sweep_count(4); ++r) {
    std::vector<DofVector> wps{random_config(*robot, rng), random_config(*robot, rng), random_config(*robot, rng)};
    REQUIRE(traj->compute(wps.data(), wps.size(), limits, kPeriod) == Status::Ok);
    const auto s = sample_all(traj->view());
    check_limits(s, limits, false);
    CHECK(s.back().position == wps.back());
  }
}

TEST_CASE("jerk-limited timing is slower than trapezoidal, and unquantized timing is not slower than quantized") {
  const auto robot = load_robot();
  const MotionLimits limits = robot_limits(*robot);
  MotionLimits trap = limits;
  for (auto& j : trap.jerk) j = std::numeric_limits<double>::infinity();
  Rng rng(test::sweep_seed(9));
  auto a = std::make_unique<Trajectory<8>>();
  auto b = std::make_unique<Trajectory<8>>();
  auto c = std::make_unique<Trajectory<8>>();
  for (int r = 0; r < test::sweep_count(20); ++r) {
    std::vector<DofVector> wps{random_config(*robot, rng), random_config(*robot, rng)};
    REQUIRE(a->compute(wps.data(), 2, limits, kPeriod) == Status::Ok);
    REQUIRE(b->compute(wps.data(), 2, trap, kPeriod) == Status::Ok);
    REQUIRE(c->compute(wps.data(), 2, limits, 0.0) == Status::Ok);
    CHECK(a->duration() >= b->duration() - kPeriod);
    CHECK(c->duration() <= a->duration());
    CHECK(a->duration() < c->duration() + kPeriod + 1e-12);
  }
}

TEST_CASE("controlled stop: decelerates along the current segment within its limits and ends at rest on it") {
  const auto robot = load_robot();
  const MotionLimits limits = robot_limits(*robot);
  Rng rng(test::sweep_seed(13));
  auto traj = std::make_unique<Trajectory<8>>();
  const int runs = test::sweep_count(40);
  double longest_stop = 0.0;
  for (int r = 0; r < runs; ++r) {
    CAPTURE(r);
    std::vector<DofVector> wps{random_config(*robot, rng), random_config(*robot, rng), random_config(*robot, rng)};
    REQUIRE(traj->compute(wps.data(), wps.size(), limits, kPeriod) == Status::Ok);
    TrajectoryCursor c;
    REQUIRE(c.start(traj->view(), kPeriod) == Status::Ok);
    const auto stop_at = static_cast<std::int64_t>(rng.uniform(0.0, traj->duration() / kPeriod));
    std::vector<TrajectorySample> s;
    TrajectorySample x;
    Status st = Status::InProgress;
    std::size_t stop_index = 0;
    while (st == Status::InProgress) {
      if (c.cycle() == stop_at && !c.stopping()) {
        REQUIRE(c.request_stop() == Status::Ok);
        stop_index = s.size();
      }
      st = c.next(&x);
      s.push_back(x);
    }
    REQUIRE(st == Status::Ok);
    CHECK(c.finished());
    check_limits(s, limits);  // across the switch to the stop profile too
    if (!c.stopping()) continue;
    const int seg = s.back().segment;
    CHECK(seg == s[stop_index > 0 ? stop_index - 1 : 0].segment);
    // At rest, on the segment, not beyond its end, no later than the plan would have.
    CHECK(s.back().velocity.cwiseAbs().maxCoeff() == 0.0);
    const DofVector& a = wps[static_cast<std::size_t>(seg)];
    const DofVector& b = wps[static_cast<std::size_t>(seg + 1)];
    for (std::size_t k = stop_index; k < s.size(); ++k) {
      double u = 0.0;
      CHECK(segment_distance(a, b, s[k].position, &u) <= 1e-12 * (1.0 + (b - a).norm()));
      CHECK(s[k].segment == seg);
      if (k > stop_index) CHECK(s[k].u >= s[k - 1].u);
    }
    CHECK(s.back().u <= 1.0);
    CHECK(s.back().time <= traj->segment(seg).start + traj->segment(seg).duration + 1e-9);
    longest_stop = std::max(longest_stop, c.stop_duration());
    // Stopping again, or after the end, changes nothing.
    CHECK(c.request_stop() == Status::Ok);
    TrajectorySample again;
    CHECK(c.next(&again) == Status::Ok);
    CHECK(again.position == s.back().position);
  }
  MESSAGE("longest controlled stop: " << longest_stop << " s");
}

TEST_CASE("degenerate and bad input") {
  const auto robot = load_robot();
  const MotionLimits limits = robot_limits(*robot);
  auto traj = std::make_unique<Trajectory<4>>();
  Rng rng(test::sweep_seed(17));
  const DofVector q = random_config(*robot, rng);

  // One waypoint: zero duration, the cursor ends at once there.
  REQUIRE(traj->compute(&q, 1, limits, kPeriod) == Status::Ok);
  CHECK(traj->duration() == 0.0);
  CHECK(traj->segment_count() == 0);
  TrajectoryCursor c;
  REQUIRE(c.start(traj->view(), kPeriod) == Status::Ok);
  TrajectorySample s;
  CHECK(c.next(&s) == Status::Ok);
  CHECK(s.position == q);
  CHECK(s.velocity.cwiseAbs().maxCoeff() == 0.0);

  // The same waypoint twice: no time, no motion.
  const DofVector two[2] = {q, q};
  REQUIRE(traj->compute(two, 2, limits, kPeriod) == Status::Ok);
  CHECK(traj->duration() == 0.0);
  REQUIRE(traj->evaluate(0.0, &s) == Status::Ok);
  CHECK(s.position == q);

  // Errors leave the trajectory empty.
  DofVector five[5] = {q, q, q, q, q};
  CHECK(traj->compute(five, 5, limits, kPeriod) == Status::CapacityExhausted);
  CHECK(traj->empty());
  CHECK(traj->compute(five, 0, limits, kPeriod) == Status::InvalidArgument);
  CHECK(traj->compute(nullptr, 2, limits, kPeriod) == Status::InvalidArgument);
  DofVector nan = q;
  nan[3] = std::nan("");
  const DofVector bad[2] = {q, nan};
  CHECK(traj->compute(bad, 2, limits, kPeriod) == Status::InvalidArgument);
  DofVector shorter(q.size() - 1);
  shorter.setZero();
  const DofVector mixed[2] = {q, shorter};
  CHECK(traj->compute(mixed, 2, limits, kPeriod) == Status::InvalidArgument);
  CHECK(traj->compute(two, 2, limits, -1.0) == Status::InvalidArgument);
  CHECK(traj->compute(two, 2, limits, std::nan("")) == Status::InvalidArgument);
  MotionLimits broken = limits;
  broken.velocity[2] = 0.0;
  CHECK(validate_limits(broken) == Status::InvalidArgument);
  CHECK(traj->compute(two, 2, broken, kPeriod) == Status::InvalidArgument);
  broken = limits;
  broken.jerk[0] = std::nan("");
  CHECK(validate_limits(broken) == Status::InvalidArgument);
  broken = limits;
  broken.dof_count = 0;
  CHECK(validate_limits(broken) == Status::InvalidArgument);
  CHECK(validate_limits(limits) == Status::Ok);

  // The cursor and evaluate on an empty trajectory, or with bad arguments.
  CHECK(traj->evaluate(0.0, &s) == Status::InvalidArgument);
  TrajectoryCursor idle;
  CHECK(idle.next(&s) == Status::InvalidArgument);
  CHECK(idle.request_stop() == Status::InvalidArgument);
  CHECK(idle.start(traj->view(), kPeriod) == Status::InvalidArgument);
  REQUIRE(traj->compute(two, 2, limits, kPeriod) == Status::Ok);
  CHECK(idle.start(traj->view(), 0.0) == Status::InvalidArgument);
  CHECK(idle.start(traj->view(), kPeriod) == Status::Ok);
  CHECK(idle.next(nullptr) == Status::InvalidArgument);
  CHECK(traj->evaluate(std::nan(""), &s) == Status::InvalidArgument);
  // Times outside [0, duration] clamp.
  const DofVector ends[2] = {q, random_config(*robot, rng)};
  REQUIRE(traj->compute(ends, 2, limits, kPeriod) == Status::Ok);
  REQUIRE(traj->evaluate(-5.0, &s) == Status::Ok);
  CHECK(s.position == ends[0]);
  REQUIRE(traj->evaluate(traj->duration() + 5.0, &s) == Status::Ok);
  CHECK(s.position == ends[1]);
}

TEST_CASE("no allocation in computing, evaluating and stepping a trajectory") {
  REQUIRE(test::allocation_counting_available());
  const auto robot = load_robot();
  const MotionLimits limits = robot_limits(*robot);
  Rng rng(test::sweep_seed(19));
  std::vector<DofVector> wps;
  for (int i = 0; i < 6; ++i) wps.push_back(random_config(*robot, rng));
  auto traj = std::make_unique<DefaultTrajectory>();
  TrajectoryCursor c;
  TrajectorySample s;
  long allocations = 0;
  int samples = 0;
  {
    test::CountAllocations count;
    REQUIRE(traj->compute(wps.data(), wps.size(), limits, kPeriod) == Status::Ok);
    REQUIRE(c.start(traj->view(), kPeriod) == Status::Ok);
    Status st = Status::InProgress;
    while (st == Status::InProgress) {
      st = c.next(&s);
      ++samples;
      if (samples == 500) REQUIRE(c.request_stop() == Status::Ok);
    }
    for (int k = 0; k < 1000; ++k) (void)traj->evaluate(k * 0.013, &s);
    allocations = count.count();
  }
  CHECK(allocations == 0);
  CHECK(samples > 500);
}

TEST_CASE("samples of a collision-free path are collision-free (sah_arm3, synthetic scene)") {
  auto robot = load_robot();
  const MotionLimits limits = robot_limits(*robot);
  // Obstacles around the arm's workspace.
  Scene scene;
  scene.count = 3;
  const Vec3 centres[3] = {Vec3(0.25, -0.25, 0.35), Vec3(-0.2, 0.3, 0.5), Vec3(0.0, 0.0, -0.1)};
  const double radii[3] = {0.08, 0.1, 0.05};
  for (int i = 0; i < 3; ++i) {
    Obstacle& o = scene.obstacles[static_cast<std::size_t>(i)];
    o.shape.type = ShapeType::Sphere;
    o.shape.radius = radii[i];
    o.shape.local.t = centres[i];
  }
  // The planner's padded check validates the path; the samples are checked
  // against the real (unpadded) scene surfaces. A validation step that moves
  // no point of the robot by more than the padding makes the padded check of
  // the steps cover the whole segment against the scene. Self pairs are
  // checked alike in both worlds (the arm's against the hand at validation
  // steps of 0.25 mrad, four times finer than the arm's 1 mrad per sample).
  REQUIRE(robot->scene_padding > 0.0);
  RobotModel unpadded = *robot;
  unpadded.scene_padding = 0.0;
  CollisionWorld padded_world, real_world;
  REQUIRE(padded_world.init(robot.get(), &scene) == Status::Ok);
  REQUIRE(real_world.init(&unpadded, &scene) == Status::Ok);
  const double reach = 1.0;  // m: a generous bound on any robot point's distance from a joint axis
  const double step = std::min(0.5 * robot->scene_padding / reach, 2.5e-4);  // rad, max joint change per validation step

  Rng rng(test::sweep_seed(23));
  auto traj = std::make_unique<Trajectory<8>>();
  int paths = 0, samples = 0;
  for (int attempt = 0; attempt < 400 && paths < test::sweep_count(3); ++attempt) {
    std::vector<DofVector> wps;
    bool ok = true;
    for (int i = 0; i < 4 && ok; ++i) {
      // The arm anywhere in its range; the hand in one open posture, slightly
      // flexed, away from the tight self-collisions of the fingers (the hand
      // pairs' verdict is then the same all along the path).
      DofVector q = random_config(*robot, rng);
      for (int h = 0; h < kHandDofs; ++h) {
        const DofModel& d = robot->dofs[static_cast<std::size_t>(robot->arm_dofs + h)];
        q[robot->arm_dofs + h] = d.lower + 0.15 * (d.upper - d.lower);
      }
      if (!padded_world.config_free(q)) {
        ok = false;
        break;
      }
      if (!wps.empty()) {
        const DofVector& a = wps.back();
        const int n = static_cast<int>(std::ceil((q - a).cwiseAbs().maxCoeff() / step));
        for (int k = 1; k < n && ok; ++k) ok = padded_world.config_free(a + (q - a) * (static_cast<double>(k) / n));
      }
      wps.push_back(q);
    }
    if (!ok) continue;
    ++paths;
    REQUIRE(traj->compute(wps.data(), wps.size(), limits, kPeriod) == Status::Ok);
    const auto s = sample_all(traj->view());
    for (const TrajectorySample& x : s) {
      Contact contact;
      CHECK(real_world.config_free(x.position, &contact));
      ++samples;
    }
  }
  CHECK(paths >= 1);
  MESSAGE(paths << " collision-free paths, " << samples << " samples at 1 ms checked");
}
