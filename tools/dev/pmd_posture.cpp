// Developer tool: project a hand posture onto the PMD model.
//   pmd_posture ROBOT.json DEG0 .. DEG12
// prints the posture's λ-scaled PMD coordinates (ê_i·(θ − b))/λ_i in the
// model's column order, and the nearest posture of b + span(published PMDs)
// (what docs/SCENARIOS.md uses to build start and goal hand postures that lie
// in the PMD box with components along every published PMD).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <string>

#include "robot_io.hpp"

using namespace handplan;

int main(int argc, char** argv) {
  io::RobotInfo info;
  if (argc >= 3 && std::string(argv[2]) == "--coords") {
    // pmd_posture ROBOT.json --coords c_1 .. c_H: the posture at these λ-scaled coordinates.
    auto robot = io::load_robot(argv[1], &info);
    const PmdModel& pmd = robot->pmd;
    if (argc != 3 + pmd.dims) return 2;
    PmdVector e(pmd.dims);
    for (int i = 0; i < pmd.dims; ++i) e[i] = std::atof(argv[3 + i]) * pmd.half_side[i];
    HandVector back;
    hand_from_glove(pmd, pmd.mean + pmd.basis * e, back);
    std::printf("posture (deg):");
    for (int d = 0; d < kHandDofs; ++d) {
      std::printf(" %.2f", rad_to_deg(denormalize(robot->dofs[static_cast<std::size_t>(robot->arm_dofs + d)], back[d])));
    }
    std::printf("\n");
    return 0;
  }
  if (argc != 2 + kHandDofs) {
    std::fprintf(stderr, "usage: %s ROBOT.json 13-hand-DOF-in-degrees | --coords c_1..c_H\n", argv[0]);
    return 2;
  }
  auto robot = io::load_robot(argv[1], &info);
  const PmdModel& pmd = robot->pmd;
  HandVector hand;
  for (int d = 0; d < kHandDofs; ++d) {
    hand[d] = normalize(robot->dofs[static_cast<std::size_t>(robot->arm_dofs + d)], deg_to_rad(std::atof(argv[2 + d])));
  }
  // Glove coordinates by least squares over the map (the thumb pair averaged).
  PmdVector glove = PmdVector::Zero(pmd.dims);
  PmdVector weight = PmdVector::Zero(pmd.dims);
  for (int d = 0; d < kHandDofs; ++d) {
    const int c = pmd.coordinate[static_cast<std::size_t>(d)];
    if (c < 0) continue;
    glove[c] += (hand[d] - pmd.offset[static_cast<std::size_t>(d)]) / pmd.gain[static_cast<std::size_t>(d)];
    weight[c] += 1.0;
  }
  glove = glove.cwiseQuotient(weight);
  const PmdVector e = pmd.basis.transpose() * (glove - pmd.mean);
  std::printf("scaled PMD coordinates:");
  for (int i = 0; i < pmd.dims; ++i) std::printf(" %+.3f", e[i] / pmd.half_side[i]);
  std::printf("\n");
  PmdVector e5 = e;
  for (int i = pmd.published; i < pmd.dims; ++i) e5[i] = 0.0;
  const PmdVector projected = pmd.mean + pmd.basis * e5;
  HandVector back;
  hand_from_glove(pmd, projected, back);
  std::printf("projected posture (deg):");
  for (int d = 0; d < kHandDofs; ++d) {
    std::printf(" %.1f", rad_to_deg(denormalize(robot->dofs[static_cast<std::size_t>(robot->arm_dofs + d)], back[d])));
  }
  std::printf("\n");
  return 0;
}
