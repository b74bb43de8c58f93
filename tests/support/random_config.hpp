// Seeded random configurations for the tests' sweeps.
#pragma once

#include "handplan/geometry/robot_model.hpp"
#include "handplan/planner/rng.hpp"

namespace handplan::test {

// dim coordinates, each uniform in [0, 1) (normalized planning coordinates).
inline DofVector random_config(Rng& rng, int dim) {
  DofVector q(dim);
  for (int i = 0; i < dim; ++i) q[i] = rng.uniform();
  return q;
}

// Every DOF uniform in its joint range.
inline DofVector uniform_in_ranges(const RobotModel& robot, Rng& rng) {
  DofVector q(robot.dof_count);
  for (int d = 0; d < robot.dof_count; ++d) {
    const DofModel& m = robot.dofs[static_cast<std::size_t>(d)];
    q[d] = rng.uniform(m.lower, m.upper);
  }
  return q;
}

}  // namespace handplan::test
