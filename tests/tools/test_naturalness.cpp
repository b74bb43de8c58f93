// Naturalness (tools/metrics/naturalness.hpp): the distance of hand postures from
// the affine plane b + span(PMD 1, PMD 2) of sah_arm3's glove model, and the
// naturalness keys of `handplan bench --json`; the PMD radius beside it.
#include <doctest/doctest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <random>
#include <string>

#include "command.hpp"
#include "naturalness.hpp"
#include "robot_io.hpp"
#include "test_support.hpp"

using namespace handplan;
namespace test = handplan::test;

namespace {

std::unique_ptr<RobotModel> sah_arm3() { return io::load_robot(test::source_dir() + "/config/robots/sah_arm3.json"); }

PmdVector column(const PmdModel& pmd, int i) { return pmd.basis.col(i).head(pmd.dims); }

// b + a1 ê_1 + a2 ê_2 (+ c ê_3).
PmdVector on_plane(const PmdModel& pmd, double a1, double a2, double c = 0.0) {
  PmdVector g = pmd.mean.head(pmd.dims);
  g += a1 * column(pmd, 0) + a2 * column(pmd, 1) + c * column(pmd, 2);
  return g;
}

// Planning coordinates: the arm joints, then the glove coordinates.
DofVector config(const RobotModel& robot, const PmdVector& glove, double arm) {
  DofVector x(robot.arm_dofs + robot.pmd.dims);
  x.head(robot.arm_dofs).setConstant(arm);
  x.segment(robot.arm_dofs, robot.pmd.dims) = glove;
  return x;
}

}  // namespace

TEST_CASE("naturalness: postures on the PMD 1-2 plane are at 0, a displacement along PMD 3 at its size") {
  const auto robot = sah_arm3();
  const PmdModel& pmd = robot->pmd;
  REQUIRE(pmd.dims == 11);
  std::mt19937_64 rng(test::sweep_seed(6));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int cases = test::sweep_count(200);
  for (int k = 0; k < cases; ++k) {
    const double a1 = unit(rng) * pmd.half_side[0], a2 = unit(rng) * pmd.half_side[1];
    const double c = unit(rng) * pmd.half_side[2];
    CAPTURE(k);
    CHECK(io::pmd_plane_distance(pmd, on_plane(pmd, a1, a2)) < 1e-12);
    CHECK(io::pmd_plane_distance(pmd, on_plane(pmd, a1, a2, c)) == doctest::Approx(std::abs(c)).epsilon(1e-9));
    // A displacement spread over PMDs 3..11 counts with its Euclidean norm.
    PmdVector offset = PmdVector::Zero(pmd.dims);
    for (int i = 2; i < pmd.dims; ++i) offset += unit(rng) * 0.1 * column(pmd, i);
    CHECK(io::pmd_plane_distance(pmd, on_plane(pmd, a1, a2) + offset) == doctest::Approx(offset.norm()).epsilon(1e-9));
  }
  // The mean posture itself, and a posture off the plane, without the PMD frame.
  CHECK(io::pmd_plane_distance(pmd, pmd.mean.head(pmd.dims)) < 1e-12);
  PmdVector bent = pmd.mean.head(pmd.dims);
  bent[4] += 0.2;  // index_proximal alone: not a synergy
  CHECK(io::pmd_plane_distance(pmd, bent) > 0.01);
}

TEST_CASE("naturalness of a path: dense samples, arc-length mean, maximum at the waypoints") {
  const auto robot = sah_arm3();
  const PmdModel& pmd = robot->pmd;
  const double c = 0.3;
  SUBCASE("from the plane to an offset along PMD 3: d grows linearly, mean c/2, max c") {
    const std::vector<DofVector> path{config(*robot, on_plane(pmd, 0.2, -0.1), 0.1),
                                      config(*robot, on_plane(pmd, -0.3, 0.4, c), 0.9)};
    const io::Naturalness n = io::path_naturalness(*robot, path);
    CHECK(n.max == doctest::Approx(c).epsilon(1e-9));
    CHECK(n.mean == doctest::Approx(c / 2).epsilon(1e-9));
    // Dense: at least one sample per step of the segment's length.
    CHECK(n.samples >= static_cast<int>((path[1] - path[0]).norm() / io::kNaturalnessStep) + 1);
  }
  SUBCASE("an arm motion at a fixed posture: d constant") {
    const PmdVector g = on_plane(pmd, 0.1, 0.1, -c);
    const std::vector<DofVector> path{config(*robot, g, 0.0), config(*robot, g, 1.0)};
    const io::Naturalness n = io::path_naturalness(*robot, path);
    CHECK(n.mean == doctest::Approx(c).epsilon(1e-9));
    CHECK(n.max == doctest::Approx(c).epsilon(1e-9));
  }
  SUBCASE("through the plane: +c to -c along PMD 3, the waypoints hold the maximum, the mean is c/2") {
    const std::vector<DofVector> path{config(*robot, on_plane(pmd, 0.0, 0.0, c), 0.5),
                                      config(*robot, on_plane(pmd, 0.0, 0.0, -c), 0.5)};
    const io::Naturalness n = io::path_naturalness(*robot, path);
    CHECK(n.max == doctest::Approx(c).epsilon(1e-9));
    // The trapezoid rule is exact on each piece except the one that crosses 0.
    CHECK(n.mean == doctest::Approx(c / 2).epsilon(io::kNaturalnessStep));
  }
  SUBCASE("one waypoint, and no waypoint") {
    const std::vector<DofVector> one{config(*robot, on_plane(pmd, 0.0, 0.0, c), 0.5)};
    const io::Naturalness n = io::path_naturalness(*robot, one);
    CHECK(n.mean == doctest::Approx(c));
    CHECK(n.max == doctest::Approx(c));
    CHECK(io::path_naturalness(*robot, std::vector<DofVector>{}).samples == 0);
  }
}

TEST_CASE("handplan bench --json rows carry naturalness_mean, naturalness_max and pmd_radius_mean") {
  const test::CommandResult r = test::run_command(std::string(HANDPLAN_CLI) + " bench " + test::source_dir() +
                                                  "/config/scenarios/iros09-scenario1.json --planners pmd,rrtc --runs 2 --json");
  INFO(r.err);
  REQUIRE(r.exit_code == 0);
  const auto rows = nlohmann::json::parse(r.out);
  REQUIRE(rows.size() == 2);
  for (const auto& row : rows) {
    CAPTURE(row.dump());
    REQUIRE(row.contains("naturalness_mean"));
    REQUIRE(row.contains("naturalness_max"));
    REQUIRE(row.contains("pmd_radius_mean"));
    if (row["success_rate"].get<double>() == 0.0) continue;  // null without a path
    CHECK(row["pmd_radius_mean"].get<double>() > 0.0);
    const double mean = row["naturalness_mean"].get<double>(), max = row["naturalness_max"].get<double>();
    CHECK(mean >= 0.0);
    CHECK(mean <= max);
    CHECK(max <= std::sqrt(11.0));  // no glove posture is farther from b than the diagonal of [0,1]^11
  }
}

TEST_CASE("PMD radius: 0 at the mean, |c| / sqrt(H) at c half-sides along one PMD, convex along a segment") {
  const auto robot = sah_arm3();
  const PmdModel& pmd = robot->pmd;
  const int h = pmd.dims;
  CHECK(io::pmd_radius(pmd, pmd.mean.head(h)) == doctest::Approx(0.0).epsilon(1e-12));
  std::mt19937_64 rng(test::sweep_seed(9));
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const int cases = test::sweep_count(200);
  for (int k = 0; k < cases; ++k) {
    const int i = static_cast<int>(rng() % static_cast<unsigned>(h));
    const double c = 2.0 * unit(rng);
    const PmdVector g = pmd.mean.head(h) + c * pmd.half_side[i] * column(pmd, i);
    CHECK(io::pmd_radius(pmd, g) == doctest::Approx(std::fabs(c) / std::sqrt(h)).epsilon(1e-9));
    // Convex along a segment: never above the larger end.
    PmdVector a(h), b(h);
    for (int d = 0; d < h; ++d) {
      a[d] = 0.5 + 0.5 * unit(rng);
      b[d] = 0.5 + 0.5 * unit(rng);
    }
    const double t = 0.5 * (unit(rng) + 1.0);
    const PmdVector m = a + t * (b - a);
    CHECK(io::pmd_radius(pmd, m) <= std::max(io::pmd_radius(pmd, a), io::pmd_radius(pmd, b)) + 1e-12);
  }
  // The path measure: a constant posture's path has its radius as the mean.
  const PmdVector g = pmd.mean.head(h) + 0.5 * pmd.half_side[2] * column(pmd, 2);
  const std::vector<DofVector> path{config(*robot, g, 0.2), config(*robot, g, 0.8)};
  CHECK(io::path_naturalness(*robot, path).radius_mean == doctest::Approx(io::pmd_radius(pmd, g)));
}
