// Distances between configurations. Configurations are DofVectors in
// normalized joint units ([0,1] per joint: arm joints, then hand coordinates),
// so the planners' default metric is plain Euclidean distance in those units.
// Anything templated on a "Distance" takes a functor with this call signature:
//   double operator()(const DofVector& a, const DofVector& b) const noexcept
#pragma once

#include "handplan/geometry/types.hpp"

namespace handplan {

struct EuclideanDistance {
  double operator()(const DofVector& a, const DofVector& b) const noexcept { return (a - b).norm(); }
};

// The zero heuristic (turns A* into Dijkstra).
struct ZeroDistance {
  double operator()(const DofVector&, const DofVector&) const noexcept { return 0.0; }
};

}  // namespace handplan
