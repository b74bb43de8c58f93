#include "naturalness.hpp"

#include <algorithm>
#include <cmath>

namespace handplan::io {

double pmd_plane_distance(const PmdModel& pmd, const PmdVector& glove) {
  const int h = pmd.dims;
  if (h <= 2) return 0.0;
  PmdVector r = glove.head(h) - pmd.mean.head(h);
  for (int i = 0; i < 2; ++i) {
    const PmdVector e = pmd.basis.col(i).head(h);
    r -= e.dot(r) * e;
  }
  return r.norm();
}

double pmd_radius(const PmdModel& pmd, const PmdVector& glove) {
  const int h = pmd.dims;
  if (h <= 0) return 0.0;
  const PmdVector r = glove.head(h) - pmd.mean.head(h);
  double sum = 0.0;
  for (int i = 0; i < h; ++i) {
    const double e = pmd.basis.col(i).head(h).dot(r) / pmd.half_side[i];
    sum += e * e;
  }
  return std::sqrt(sum / h);
}

Naturalness path_naturalness(const RobotModel& robot, const DofVector* waypoints, std::size_t count, double step) {
  Naturalness out;
  if (count == 0 || waypoints == nullptr) return out;
  const int a = robot.arm_dofs;
  const int h = robot.pmd.dims;
  const auto distance_at = [&](const DofVector& x) {
    ++out.samples;
    return pmd_plane_distance(robot.pmd, x.segment(a, h));
  };
  const double first = distance_at(waypoints[0]);
  const double first_radius = pmd_radius(robot.pmd, waypoints[0].segment(a, h));
  out.max = first;
  double weighted = 0.0;  // integral of d over arc length
  double weighted_radius = 0.0;
  double length = 0.0;
  for (std::size_t i = 1; i < count; ++i) {
    const DofVector& from = waypoints[i - 1];
    const DofVector delta = waypoints[i] - from;
    const double seg = delta.norm();
    const int pieces = std::max(1, static_cast<int>(std::ceil(seg / step)));
    double prev = pmd_plane_distance(robot.pmd, from.segment(a, h));
    double prev_radius = pmd_radius(robot.pmd, from.segment(a, h));
    for (int k = 1; k <= pieces; ++k) {
      const DofVector x = from + (static_cast<double>(k) / pieces) * delta;
      const double d = distance_at(x);
      const double r = pmd_radius(robot.pmd, x.segment(a, h));
      weighted += 0.5 * (prev + d) * (seg / pieces);
      weighted_radius += 0.5 * (prev_radius + r) * (seg / pieces);
      out.max = std::max(out.max, d);
      prev = d;
      prev_radius = r;
    }
    length += seg;
  }
  out.mean = length > 0.0 ? weighted / length : first;
  out.radius_mean = length > 0.0 ? weighted_radius / length : first_radius;
  return out;
}

}  // namespace handplan::io
