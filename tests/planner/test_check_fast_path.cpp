// The collision world's fast paths (self pairs proven apart over the joint
// ranges and dropped at init, shortcuts before the narrow phase) give the
// same verdict and the same first contact as the reference path
// (CollisionWorld::fast_paths = false: every pair, the plain narrow phase),
// on seeded random configurations of the paper's scenes: uniform in the joint
// ranges (many self contacts), and near the start-goal line (scene contacts).
#include <doctest/doctest.h>

#include <cmath>
#include <memory>
#include <string>

#include "alloc_counter.hpp"
#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/rng.hpp"
#include "random_config.hpp"
#include "scenario_io.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

io::ScenarioFile scenario(const char* name) {
  return io::load_scenario(test::source_dir() + "/config/scenarios/" + name + ".json");
}

// On the start-goal line, every DOF moved by up to `jitter` of its range, clamped.
DofVector near_line(const io::ScenarioFile& s, Rng& rng, double jitter) {
  const RobotModel& r = *s.robot;
  const double t = rng.uniform();
  DofVector q = s.start.q + t * (s.goal.q - s.start.q);
  for (int d = 0; d < r.dof_count; ++d) {
    const DofModel& m = r.dofs[static_cast<std::size_t>(d)];
    const double v = q[d] + jitter * (m.upper - m.lower) * rng.uniform(-1.0, 1.0);
    q[d] = v < m.lower ? m.lower : (v > m.upper ? m.upper : v);
  }
  return q;
}

struct Tally {
  int free = 0, self = 0, scene = 0;
};

void compare(CollisionWorld& fast, CollisionWorld& ref, const DofVector& q, Tally& tally) {
  Contact cf, cr;
  const bool f = fast.config_free(q, &cf);
  const bool r = ref.config_free(q, &cr);
  REQUIRE(f == r);
  CHECK(cf.kind == cr.kind);
  CHECK(cf.a == cr.a);
  CHECK(cf.b == cr.b);
  if (r) {
    ++tally.free;
  } else if (cr.kind == ContactKind::Self) {
    ++tally.self;
  } else {
    ++tally.scene;
  }
}

}  // namespace

TEST_CASE("fast and reference collision checks agree on random configurations of both paper scenes") {
  // And on the 32-obstacle clutter scene (many scene contacts).
  for (const char* name : {"iros09-scenario1", "iros09-scenario2", "clutter-32-seed5"}) {
    CAPTURE(std::string(name));
    const io::ScenarioFile s = scenario(name);
    auto fast = std::make_unique<CollisionWorld>();
    auto ref = std::make_unique<CollisionWorld>();
    REQUIRE(fast->init(s.robot.get(), s.scene.get()) == Status::Ok);
    REQUIRE(ref->init(s.robot.get(), s.scene.get()) == Status::Ok);
    ref->fast_paths = false;
    // The proof drops pairs (the hand's far fingers), never all of them.
    CHECK(fast->hand_live_count() < fast->hand_pair_count());
    CHECK(fast->hand_live_count() > 0);
    CHECK(fast->arm_live_count() <= fast->arm_pair_count());

    Rng rng(test::sweep_seed(1));
    const int n = test::sweep_count(2000);
    Tally uniform, line;
    for (int i = 0; i < n; ++i) compare(*fast, *ref, test::uniform_in_ranges(*s.robot, rng), uniform);
    for (int i = 0; i < n; ++i) compare(*fast, *ref, near_line(s, rng, 0.05), line);
    MESSAGE(std::string(name) << ": uniform free/self/scene " << uniform.free << "/" << uniform.self << "/" << uniform.scene
                 << ", near the line " << line.free << "/" << line.self << "/" << line.scene);
    // The sweeps exercise every outcome, and the fast paths the reference lacks.
    CHECK(uniform.self > 0);
    CHECK(line.free > 0);
    CHECK(line.scene > 0);
    MESSAGE(std::string(name) << ": line rejects " << fast->stats.line_rejects << ", axis rejects "
                              << fast->stats.axis_rejects);
    CHECK(fast->stats.line_rejects > 0);
    CHECK(fast->stats.axis_rejects > 0);
    CHECK(ref->stats.line_rejects == 0);
    CHECK(ref->stats.axis_rejects == 0);
  }
}

TEST_CASE("a configuration outside the joint ranges is checked against every self pair") {
  const io::ScenarioFile s = scenario("iros09-scenario1");
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
  DofVector q = s.start.q;
  CHECK(world->within_ranges(q));
  const int d = s.robot->arm_dofs + 1;
  q[d] = s.robot->dofs[static_cast<std::size_t>(d)].upper + 1e-3;
  CHECK_FALSE(world->within_ranges(q));
  q[d] = std::nan("");
  CHECK_FALSE(world->within_ranges(q));
  CHECK_FALSE(world->within_ranges(DofVector::Zero(s.robot->dof_count - 1)));
}

TEST_CASE("the fast check allocates nothing") {
  const io::ScenarioFile s = scenario("iros09-scenario1");
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
  Rng rng(3);
  REQUIRE(test::allocation_counting_available());
  int free = 0;
  {
    test::CountAllocations count;
    for (int i = 0; i < 200; ++i) free += world->config_free(near_line(s, rng, 0.05)) ? 1 : 0;
    CHECK(count.count() == 0);
  }
  CHECK(free >= 0);
}

TEST_CASE("the world's forward kinematics equals forward_kinematics bit for bit") {
  const io::ScenarioFile s = scenario("iros09-scenario1");
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
  Rng rng(test::sweep_seed(1) + 7);
  FramePoses a, b;
  const int n = test::sweep_count(2000);
  int differing = 0;
  for (int i = 0; i < n; ++i) {
    const DofVector q = test::uniform_in_ranges(*s.robot, rng);
    world->forward(q, a);
    forward_kinematics(*s.robot, q, b);
    REQUIRE(a.count == b.count);
    for (int f = 0; f < a.count; ++f) {
      const auto fi = static_cast<std::size_t>(f);
      if (a.world[fi].R != b.world[fi].R || a.world[fi].t != b.world[fi].t) ++differing;
    }
  }
  CHECK(differing == 0);
}
