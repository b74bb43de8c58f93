// PMD fitting: synthetic postures from a known basis and variances are recovered.
#include <doctest/doctest.h>

#include <Eigen/QR>

#include <cmath>
#include <random>
#include <sstream>

#include "json_reader.hpp"
#include "pmd_fit.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

struct Synthetic {
  Eigen::MatrixXd basis;   // H x H, orthonormal
  Eigen::VectorXd sigma;   // standard deviations along its columns
  Eigen::VectorXd mean;
};

Synthetic make_synthetic(std::mt19937_64& rng, int h, double ratio) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.3, 0.7);
  Eigen::MatrixXd g(h, h);
  for (int i = 0; i < h; ++i)
    for (int j = 0; j < h; ++j) g(i, j) = gauss(rng);
  Synthetic s;
  s.basis = Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
  s.sigma.resize(h);
  s.mean.resize(h);
  for (int i = 0; i < h; ++i) {
    s.sigma[i] = 0.2 * std::pow(ratio, i);
    s.mean[i] = unit(rng);
  }
  return s;
}

Eigen::MatrixXd draw(const Synthetic& s, std::mt19937_64& rng, int n) {
  std::normal_distribution<double> gauss(0.0, 1.0);
  const auto h = s.sigma.size();
  Eigen::MatrixXd x(n, h);
  Eigen::VectorXd z(h);
  for (int r = 0; r < n; ++r) {
    for (Eigen::Index i = 0; i < h; ++i) z[i] = s.sigma[i] * gauss(rng);
    x.row(r) = (s.mean + s.basis * z).transpose();
  }
  return x;
}

double inside_fraction(const io::PmdFit& fit, const Eigen::MatrixXd& x) {
  int inside = 0;
  for (Eigen::Index r = 0; r < x.rows(); ++r) {
    const Eigen::VectorXd y = fit.columns.transpose() * (x.row(r).transpose() - fit.mean);
    if ((y.cwiseAbs().array() <= fit.half_sides.array()).all()) ++inside;
  }
  return static_cast<double>(inside) / static_cast<double>(x.rows());
}

// c with (2Φ(c) - 1)^H = target: the box scale for independent Gaussian axes.
double gaussian_box_scale(int h, double target) {
  const double per_axis = std::pow(target, 1.0 / h);
  double lo = 0.0, hi = 10.0;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (std::erf(mid / std::sqrt(2.0)) < per_axis ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

}  // namespace

TEST_CASE("fit_pmd recovers a known basis, the mean and a 95% box") {
  std::mt19937_64 rng(test::sweep_seed(3));
  const int runs = test::sweep_count(6);
  const int n = 40000;
  for (int run = 0; run < runs; ++run) {
    const int h = 3 + static_cast<int>(rng() % 9);  // 3..11
    CAPTURE(run);
    CAPTURE(h);
    const Synthetic s = make_synthetic(rng, h, 0.6);
    const Eigen::MatrixXd x = draw(s, rng, n);
    const io::PmdFit fit = io::fit_pmd(x);
    REQUIRE(fit.columns.rows() == h);
    REQUIRE(fit.columns.cols() == h);
    CHECK(fit.samples == static_cast<std::size_t>(n));
    CHECK((fit.columns.transpose() * fit.columns - Eigen::MatrixXd::Identity(h, h)).cwiseAbs().maxCoeff() < 1e-12);
    for (int i = 0; i < h; ++i) {
      CAPTURE(i);
      CHECK(std::fabs(fit.columns.col(i).dot(s.basis.col(i))) > 0.999);
      CHECK(fit.std_devs[i] == doctest::Approx(s.sigma[i]).epsilon(0.03));
      if (i > 0) CHECK(fit.std_devs[i] < fit.std_devs[i - 1]);
      Eigen::Index largest = 0;
      fit.columns.col(i).cwiseAbs().maxCoeff(&largest);
      CHECK(fit.columns(largest, i) > 0.0);
      CHECK(fit.half_sides[i] == doctest::Approx(fit.scale * fit.std_devs[i]).epsilon(1e-11));
      // The mean, per coordinate, within 5 standard errors (σ_1 / sqrt(N) bounds each).
      CHECK(std::fabs(fit.mean[i] - s.mean[i]) < 5.0 * s.sigma[0] / std::sqrt(static_cast<double>(n)));
    }
    // At least 95% inside, and not more than the ties at the quantile allow.
    CHECK(fit.inside_fraction >= 0.95);
    CHECK(fit.inside_fraction <= 0.95 + 2.0 / n);
    CHECK(fit.inside_fraction == doctest::Approx(inside_fraction(fit, x)).epsilon(1e-12));
    // Fresh samples of the same distribution: about 95% inside too.
    CHECK(std::fabs(inside_fraction(fit, draw(s, rng, n)) - 0.95) < 0.01);
    // The common scale is the Gaussian box's.
    CHECK(fit.scale == doctest::Approx(gaussian_box_scale(h, 0.95)).epsilon(0.03));
  }
}

TEST_CASE("fit_pmd honours other targets and rejects too few samples") {
  std::mt19937_64 rng(test::sweep_seed(4));
  const Synthetic s = make_synthetic(rng, 4, 0.5);
  const Eigen::MatrixXd x = draw(s, rng, 5000);
  io::PmdFitOptions half;
  half.inside_target = 0.5;
  const io::PmdFit fit = io::fit_pmd(x, half);
  CHECK(fit.inside_fraction >= 0.5);
  CHECK(fit.inside_fraction <= 0.5 + 2.0 / 5000);
  CHECK(fit.scale == doctest::Approx(gaussian_box_scale(4, 0.5)).epsilon(0.05));
  CHECK_THROWS_AS(io::fit_pmd(x.topRows(4)), std::invalid_argument);
  half.inside_target = 1.5;
  CHECK_THROWS_AS(io::fit_pmd(x, half), std::invalid_argument);
}

TEST_CASE("the posture CSV reader and the JSON output") {
  std::istringstream good("# postures\n a, b ,c\n0.1,0.2,0.3\n\n0.4, 0.5,0.6\n0.7,0.8,0.9\n1.0,0.0,0.5\n");
  const io::PostureTable t = io::read_posture_csv(good, "good.csv");
  REQUIRE(t.names == std::vector<std::string>{"a", "b", "c"});
  REQUIRE(t.samples.rows() == 4);
  CHECK(t.samples(1, 1) == 0.5);
  CHECK(t.samples(3, 0) == 1.0);

  std::istringstream short_row("a,b\n0.1,0.2\n0.3\n");
  CHECK_THROWS_WITH_AS(io::read_posture_csv(short_row, "s.csv"), doctest::Contains("s.csv:3"), io::LoadError);
  std::istringstream not_number("a,b\n0.1,x\n");
  CHECK_THROWS_WITH_AS(io::read_posture_csv(not_number, "n.csv"), doctest::Contains("column 'b'"), io::LoadError);
  std::istringstream empty("# nothing\n");
  CHECK_THROWS_AS(io::read_posture_csv(empty, "e.csv"), io::LoadError);

  const io::PmdFit fit = io::fit_pmd(t.samples);
  const nlohmann::json j = io::pmd_fit_json(fit, t.names);
  CHECK(j.at("format") == "handplan-pmd-fit/1");
  CHECK(j.at("mean").size() == 3);
  REQUIRE(j.at("columns").size() == 3);
  CHECK(j.at("columns")[1].size() == 3);
  CHECK(j.at("columns")[1][2].get<double>() == fit.columns(2, 1));
  CHECK(j.at("half_sides")[0].get<double>() == fit.half_sides[0]);
  CHECK(j.at("inside_fraction").get<double>() == fit.inside_fraction);
}
