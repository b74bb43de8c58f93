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

namespace {

// Joint values uniform in the ranges, each DOF at one of its range ends a
// quarter of the time (the proofs' boxes are tightest there).
DofVector range_or_end(const RobotModel& r, Rng& rng) {
  DofVector q = test::uniform_in_ranges(r, rng);
  for (int d = 0; d < r.dof_count; ++d) {
    const DofModel& m = r.dofs[static_cast<std::size_t>(d)];
    const double u = rng.uniform();
    if (u < 0.125) q[d] = m.lower;
    else if (u < 0.25) q[d] = m.upper;
  }
  return q;
}

bool is_live(const CollisionWorld& w, const ShapePair& p, bool hand) {
  const int n = hand ? w.hand_live_count() : w.arm_live_count();
  for (int i = 0; i < n; ++i) {
    const ShapePair& l = hand ? w.hand_live(i) : w.arm_live(i);
    if (l.a == p.a && l.b == p.b) return true;
  }
  return false;
}

}  // namespace

TEST_CASE("every self pair the init-time proofs drop stays apart on seeded configurations") {
  // The pairs dropped although their bound capsules meet (the shape proof's
  // work: a finger's distal and proximal links) are counted apart; on the
  // SAH there must be some, and every dropped pair's exact narrow phase must
  // answer "apart" in every sampled configuration, range ends included.
  for (const char* name : {"iros09-scenario1", "tx90-scenario1", "sah-panda-bookshelf-0034", "sah-ur5-table-pick-0009"}) {
    CAPTURE(std::string(name));
    const io::ScenarioFile s = scenario(name);
    const RobotModel& r = *s.robot;
    auto world = std::make_unique<CollisionWorld>();
    REQUIRE(world->init(s.robot.get(), s.scene.get()) == Status::Ok);
    Rng rng(test::sweep_seed(1) + 11);
    const int n = test::sweep_count(2000);
    FramePoses poses;
    int dropped = 0, capsules_meet = 0;
    for (const bool hand : {true, false}) {
      const int count = hand ? world->hand_pair_count() : world->arm_pair_count();
      for (int i = 0; i < count; ++i) {
        const ShapePair& p = hand ? world->hand_pair(i) : world->arm_pair(i);
        if (is_live(*world, p, hand)) continue;
        ++dropped;
        const RobotShape& sa = r.shapes[static_cast<std::size_t>(p.a)];
        const RobotShape& sb = r.shapes[static_cast<std::size_t>(p.b)];
        CAPTURE(std::string(sa.name.c_str()) + " / " + sb.name.c_str());
        bool meet = false;
        for (int k = 0; k < n; ++k) {
          forward_kinematics(r, range_or_end(r, rng), poses);
          const Pose& fa = poses.world[static_cast<std::size_t>(sa.frame)];
          const Pose& fb = poses.world[static_cast<std::size_t>(sb.frame)];
          const PlacedShape pa{&sa.shape, fa * sa.shape.local, r.self_padding};
          const PlacedShape pb{&sb.shape, fb * sb.shape.local, 0.0};
          REQUIRE_FALSE(shapes_intersect(pa, pb));
          const double reach = sa.bound_radius + sb.bound_radius + r.self_padding;
          meet = meet || segment_segment_distance_sq(fa.apply(sa.bound_p0), fa.apply(sa.bound_p1), fb.apply(sb.bound_p0),
                                                     fb.apply(sb.bound_p1)) <= reach * reach;
        }
        capsules_meet += meet ? 1 : 0;
      }
    }
    MESSAGE(std::string(name) << ": " << world->hand_live_count() << " of " << world->hand_pair_count()
                              << " hand pairs live, " << world->arm_live_count() << " of " << world->arm_pair_count()
                              << " arm pairs; " << dropped << " dropped, " << capsules_meet
                              << " of them with meeting bound capsules (the shape proof's)");
    CHECK(dropped > 0);
    CHECK(capsules_meet > 0);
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
