// Self-collision of the fitted SAH hand: the open hand is free; the sweep
// along PMD 1 and 2 is reported (the PMD mean itself has the thumb inside the
// index on the meshes, and the hulls agree).
#include <doctest/doctest.h>

#include <memory>

#include "handplan/geometry/collision_world.hpp"
#include "robot_io.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {
std::unique_ptr<RobotModel> sah() { return io::load_robot(test::source_dir() + "/config/robots/sah_arm3.json"); }

DofVector hand_posture(const RobotModel& r, const HandVector& hand_norm) {
  DofVector q = DofVector::Zero(r.dof_count);
  for (int d = 0; d < kHandDofs; ++d) {
    q[r.arm_dofs + d] = denormalize(r.dofs[static_cast<std::size_t>(r.arm_dofs + d)], hand_norm[d]);
  }
  return q;
}
}  // namespace

TEST_CASE("the open hand (proximal 0, medial 4, abductions 0, thumb rotation 45 deg) is free of self-collision") {
  auto robot = sah();
  Scene empty;
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(robot.get(), &empty) == Status::Ok);
  DofVector q = DofVector::Zero(robot->dof_count);
  for (const char* f : {"thumb", "index", "middle", "ring"}) {
    q[find_dof(*robot, (std::string(f) + "_medial").c_str())] = deg_to_rad(4.0);
  }
  q[find_dof(*robot, "thumb_rotation")] = deg_to_rad(45.0);
  Contact c;
  CHECK(world->config_free(q, &c));
  // ... and a hand that closes the index onto the thumb is not (the check can fail).
  DofVector pinch = q;
  q[find_dof(*robot, "thumb_rotation")] = deg_to_rad(90.0);
  pinch[find_dof(*robot, "thumb_rotation")] = deg_to_rad(90.0);
  pinch[find_dof(*robot, "thumb_abduction")] = deg_to_rad(-15.0);
  pinch[find_dof(*robot, "thumb_proximal")] = deg_to_rad(40.0);
  pinch[find_dof(*robot, "thumb_medial")] = deg_to_rad(40.0);
  pinch[find_dof(*robot, "index_proximal")] = deg_to_rad(60.0);
  pinch[find_dof(*robot, "index_medial")] = deg_to_rad(60.0);
  CHECK_FALSE(world->config_free(pinch, &c));
  CHECK(c.kind == ContactKind::Self);
}

TEST_CASE("the PMD mean posture has the thumb inside the index finger") {
  auto robot = sah();
  Scene empty;
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(robot.get(), &empty) == Status::Ok);
  HandVector hand;
  hand_from_glove(robot->pmd, robot->pmd.mean, hand);
  Contact c;
  REQUIRE_FALSE(world->config_free(hand_posture(*robot, hand), &c));
  const std::string a = robot->shapes[static_cast<std::size_t>(c.a)].name.c_str();
  const std::string b = robot->shapes[static_cast<std::size_t>(c.b)].name.c_str();
  MESSAGE("PMD mean: " << a << " vs " << b);
  CHECK(((a.rfind("thumb", 0) == 0 && b.rfind("index", 0) == 0) || (a.rfind("index", 0) == 0 && b.rfind("thumb", 0) == 0)));
}

TEST_CASE("report: which postures of a sweep along PMD 1 and PMD 2 collide") {
  auto robot = sah();
  Scene empty;
  auto world = std::make_unique<CollisionWorld>();
  REQUIRE(world->init(robot.get(), &empty) == Status::Ok);
  const PmdModel& pmd = robot->pmd;
  int colliding = 0, total = 0;
  for (int dir = 0; dir < 2; ++dir) {
    for (int k = -4; k <= 4; ++k) {
      PmdVector e = PmdVector::Zero(pmd.dims);
      e[dir] = 0.25 * k * pmd.half_side[dir];
      HandVector hand;
      hand_from_glove(pmd, pmd.mean + pmd.basis * e, hand);
      Contact c;
      const bool free = world->config_free(hand_posture(*robot, hand), &c);
      ++total;
      colliding += free ? 0 : 1;
      MESSAGE("PMD " << dir + 1 << " at " << 0.25 * k << " (λ-scaled): "
                     << (free ? std::string("free")
                              : std::string(robot->shapes[static_cast<std::size_t>(c.a)].name.c_str()) + " vs " +
                                    robot->shapes[static_cast<std::size_t>(c.b)].name.c_str()));
    }
  }
  // The glove data include pinches: part of each sweep collides, and part is free.
  CHECK(colliding > 0);
  CHECK(colliding < total);
}
