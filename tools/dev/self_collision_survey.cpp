// Developer tool: which self-collision pairs of the hand collide, and how often.
//   self_collision_survey ROBOT.json [--samples N] [--seed S]
// 1. the open hand (proximal 0, medial 4, abductions 0, thumb rotation 45 deg):
//    every colliding shape pair;
// 2. N random postures uniform in the joint ranges: per pair, the fraction in
//    collision (pairs at ~100% are structural contacts of the mechanism: the
//    candidates for extra_allowed_collisions);
// 3. a sweep along PMD 1 and PMD 2 (λ-scaled coordinate -1..1 in steps of 0.25):
//    which postures collide, and with which pair.
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <memory>

#include "handplan/geometry/collision_world.hpp"
#include "handplan/planner/rng.hpp"
#include "robot_io.hpp"

using namespace handplan;

namespace {

struct Survey {
  const RobotModel* robot;
  std::unique_ptr<CollisionWorld> world;
  Scene scene;
  FramePoses poses;

  // All colliding hand pairs for joint values q.
  std::vector<std::pair<int, int>> colliding(const DofVector& q) {
    std::vector<std::pair<int, int>> out;
    forward_kinematics(*robot, q, poses);
    for (int i = 0; i < world->hand_pair_count(); ++i) {
      const ShapePair& p = world->hand_pair(i);
      const RobotShape& a = robot->shapes[static_cast<std::size_t>(p.a)];
      const RobotShape& b = robot->shapes[static_cast<std::size_t>(p.b)];
      const PlacedShape pa{&a.shape, poses.world[static_cast<std::size_t>(a.frame)] * a.shape.local, 0.0};
      const PlacedShape pb{&b.shape, poses.world[static_cast<std::size_t>(b.frame)] * b.shape.local, 0.0};
      if (shapes_intersect(pa, pb)) out.emplace_back(p.a, p.b);
    }
    return out;
  }
  std::string name(int s) const { return robot->shapes[static_cast<std::size_t>(s)].name.c_str(); }
};

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Survey the hand's self-collisions"};
  std::string robot_path;
  int samples = 2000;
  std::uint64_t seed = 1;
  app.add_option("robot", robot_path, "Robot file")->required();
  app.add_option("--samples", samples, "Random postures");
  app.add_option("--seed", seed, "Seed");
  CLI11_PARSE(app, argc, argv);

  io::RobotInfo info;
  auto robot = io::load_robot(robot_path, &info);
  Survey s{robot.get(), std::make_unique<CollisionWorld>(), Scene{}, FramePoses{}};
  if (s.world->init(robot.get(), &s.scene) != Status::Ok) return 2;
  const int a = robot->arm_dofs;
  auto hand_deg = [&](const char* name, double deg, DofVector& q) { q[find_dof(*robot, name)] = deg_to_rad(deg); };

  DofVector open = DofVector::Zero(robot->dof_count);
  for (const char* f : {"thumb", "index", "middle", "ring"}) hand_deg((std::string(f) + "_medial").c_str(), 4.0, open);
  hand_deg("thumb_rotation", 45.0, open);
  std::printf("open hand: %zu colliding pairs\n", s.colliding(open).size());
  for (const auto& [pa, pb] : s.colliding(open)) std::printf("  %s vs %s\n", s.name(pa).c_str(), s.name(pb).c_str());

  std::map<std::pair<int, int>, int> counts;
  Rng rng(seed);
  int any = 0;
  for (int i = 0; i < samples; ++i) {
    DofVector q = DofVector::Zero(robot->dof_count);
    for (int d = a; d < robot->dof_count; ++d) {
      q[d] = rng.uniform(robot->dofs[static_cast<std::size_t>(d)].lower, robot->dofs[static_cast<std::size_t>(d)].upper);
    }
    const auto c = s.colliding(q);
    any += c.empty() ? 0 : 1;
    for (const auto& p : c) counts[p] += 1;
  }
  std::printf("\n%d random postures (uniform in the joint ranges): %.1f%% self-colliding; pairs:\n", samples,
              100.0 * any / samples);
  for (const auto& [p, n] : counts) {
    std::printf("  %6.2f%%  %s vs %s\n", 100.0 * n / samples, s.name(p.first).c_str(), s.name(p.second).c_str());
  }

  const PmdModel& pmd = robot->pmd;
  for (int dir = 0; dir < 2; ++dir) {
    std::printf("\nsweep along PMD %d (λ-scaled coordinate):\n", dir + 1);
    for (int k = -4; k <= 4; ++k) {
      const double c = 0.25 * k;
      PmdVector e = PmdVector::Zero(pmd.dims);
      e[dir] = c * pmd.half_side[dir];
      HandVector hand;
      hand_from_glove(pmd, pmd.mean + pmd.basis * e, hand);
      DofVector q = DofVector::Zero(robot->dof_count);
      for (int d = 0; d < kHandDofs; ++d) q[a + d] = denormalize(robot->dofs[static_cast<std::size_t>(a + d)], hand[d]);
      const auto col = s.colliding(q);
      std::printf("  %+5.2f: %s", c, col.empty() ? "free" : "collides:");
      for (const auto& [pa, pb] : col) std::printf(" %s-%s", s.name(pa).c_str(), s.name(pb).c_str());
      std::printf("\n");
    }
  }
  return 0;
}
