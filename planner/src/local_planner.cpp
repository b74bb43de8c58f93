#include "handplan/planner/local_planner.hpp"

#include <cmath>

namespace handplan {

int bisection_depth(double length, double resolution) noexcept {
  if (!std::isfinite(length) || length < 0.0 || !std::isfinite(resolution) || !(resolution > 0.0)) return -1;
  int depth = 0;
  double spacing = length;
  while (spacing > resolution) {
    if (depth == kMaxBisectionDepth) return -1;
    spacing *= 0.5;  // exact halving: no rounding drift
    ++depth;
  }
  return depth;
}

}  // namespace handplan
