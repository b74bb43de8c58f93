// The 11-D PMD model built from the published Kautham data: conventions,
// canonical completion, half-sides, the 11 -> 13 map.
#include <doctest/doctest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include <Eigen/QR>

#include "alloc_counter.hpp"
#include "handplan/geometry/pmd_model.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

// Input data: the 5 published PMD columns of 3DOFCy_RHand_5PMD.rob (Kautham
// Project, commit f4c0fef1), in Kautham's sign convention, over the 11 glove
// coordinates Thumb(=Thumb-Base), T-Prox, T-Med, I-Base, I-Prox, I-Med, M-Prox,
// M-Med, R-Base, R-Prox, R-Med. PCA indices 1, 2, 3, 4, 8.
constexpr int kH = kSahGloveDims;
constexpr int kK = 5;
constexpr std::array<double, kH> kKauthamMean = {0.3055, 0.6308, 0.5143, 0.5544, 0.5400, 0.5075,
                                                 0.5579, 0.4118, 0.4909, 0.5407, 0.4806};
constexpr std::array<std::array<double, kH>, kK> kKauthamColumns = {{
    {-0.0683, 0.2222, 0.3194, 0.2409, -0.4246, 0.2125, -0.4884, 0.2399, -0.1741, -0.4451, 0.1897},
    {-0.0144, -0.1323, -0.2335, 0.2090, -0.2023, -0.5050, -0.2759, -0.4695, -0.1258, -0.2616, -0.4554},
    {0.6638, 0.6816, -0.0597, 0.0137, 0.1785, -0.1633, 0.0215, -0.0470, 0.1078, -0.1351, 0.0030},
    {-0.2879, 0.2207, 0.5468, -0.4425, 0.0076, 0.0258, 0.0387, -0.3149, 0.4037, -0.1768, -0.2791},
    {0.1692, 0.0844, -0.0681, -0.2715, -0.7987, -0.1197, 0.0321, -0.0169, 0.1239, 0.4609, 0.0669},
}};
constexpr std::array<double, kK> kEigValues = {1.6550, 1.4355, 0.8851, 0.7174, 0.3032};
constexpr std::array<int, kK> kPcaIndex = {1, 2, 3, 4, 8};

PmdPublishedData sah_published() {
  PmdPublishedData d;
  d.dims = kH;
  d.published = kK;
  d.mean.resize(kH);
  d.columns.resize(kH, kK);
  d.full_side.resize(kK);
  for (int i = 0; i < kH; ++i) d.mean[i] = kKauthamMean[static_cast<std::size_t>(i)];
  for (int j = 0; j < kK; ++j) {
    const auto uj = static_cast<std::size_t>(j);
    for (int i = 0; i < kH; ++i) d.columns(i, j) = kKauthamColumns[uj][static_cast<std::size_t>(i)];
    d.full_side[j] = kEigValues[uj];
    d.pca_index[uj] = kPcaIndex[uj];
  }
  d.flip = sah_glove_kautham_flip();
  d.map = sah_glove_hand_map();
  return d;
}

// Handplan's joint ranges (deg) of the 13 hand DOF, docs/FORMATS.md's order.
struct Range {
  double lo, hi;
};
constexpr Range kAbd{-15, 15}, kProx{-4, 75}, kMed{4, 75}, kRot{0, 90};
constexpr std::array<Range, kHandDofs> kOurRange = {kRot, kAbd, kProx, kMed, kAbd, kProx, kMed,
                                                     kAbd, kProx, kMed, kAbd, kProx, kMed};

double deg_of(const HandVector& hand, int d) {
  const Range r = kOurRange[static_cast<std::size_t>(d)];
  return r.lo + hand[d] * (r.hi - r.lo);
}

// Kautham's model of the same 13 DOF: the glove coordinate (or the fixed 0.5)
// that drives each, Kautham's range, and whether handplan counts it opposite.
struct KauthamDof {
  int coordinate;
  Range range;
  bool opposite;
};
constexpr Range kKProx{-75, 4}, kKMed{-75, -4}, kKThumb{-90, 0};
constexpr std::array<KauthamDof, kHandDofs> kKautham = {{
    {0, kKThumb, true},   // Thumb
    {0, kAbd, false},     // Thumb-Base
    {1, kKProx, true},  {2, kKMed, true},                      // thumb
    {3, kAbd, false},   {4, kKProx, true}, {5, kKMed, true},   // index
    {-1, kAbd, false},  {6, kKProx, true}, {7, kKMed, true},   // middle
    {8, kAbd, false},   {9, kKProx, true}, {10, kKMed, true},  // ring
}};

// Kautham's joint angles (deg) for control values c: p = b + Σ s_k ê_k (c_k - 0.5).
std::array<double, kHandDofs> kautham_angles(const std::array<double, kK>& c) {
  std::array<double, kH> p{};
  for (int i = 0; i < kH; ++i) {
    const auto ui = static_cast<std::size_t>(i);
    p[ui] = kKauthamMean[ui];
    for (std::size_t k = 0; k < kK; ++k) p[ui] += kEigValues[k] * kKauthamColumns[k][ui] * (c[k] - 0.5);
  }
  std::array<double, kHandDofs> q{};
  for (std::size_t d = 0; d < q.size(); ++d) {
    const KauthamDof& kd = kKautham[d];
    const double pn = kd.coordinate >= 0 ? p[static_cast<std::size_t>(kd.coordinate)] : 0.5;
    q[d] = kd.range.lo + pn * (kd.range.hi - kd.range.lo);
  }
  return q;
}

PmdModel built_sah(PmdBuildReport* report = nullptr) {
  PmdModel m;
  REQUIRE(pmd_model_from_published(sah_published(), m, report) == Status::Ok);
  return m;
}

}  // namespace

TEST_CASE("SAH PMD model: the basis is orthonormal and keeps the published columns") {
  PmdBuildReport report;
  const PmdModel m = built_sah(&report);
  REQUIRE(m.dims == kH);
  REQUIRE(m.published == kK);
  REQUIRE(m.basis.rows() == kH);
  REQUIRE(m.basis.cols() == kH);
  const PmdMatrix gram = m.basis.transpose() * m.basis;
  CHECK((gram - PmdMatrix::Identity(kH, kH)).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(report.orthonormality_error < 1e-12);

  const std::array<bool, kMaxPmdDims> flip = sah_glove_kautham_flip();
  double deviation = 0.0;
  for (int j = 0; j < kK; ++j) {
    for (int i = 0; i < kH; ++i) {
      const double published = kKauthamColumns[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)];
      const double ours = flip[static_cast<std::size_t>(i)] ? -published : published;
      deviation = std::fmax(deviation, std::fabs(m.basis(i, j) - ours));
    }
  }
  CHECK(deviation < kPmdPublishedTolerance);
  CHECK(report.max_published_deviation == doctest::Approx(deviation).epsilon(1e-12));
  MESSAGE("max deviation of the QR columns from the published ones: " << deviation);

  // The mean in handplan's convention: 1 - b for the flipped coordinates.
  for (int i = 0; i < kH; ++i) {
    const double b = kKauthamMean[static_cast<std::size_t>(i)];
    CHECK(m.mean[i] == doctest::Approx(flip[static_cast<std::size_t>(i)] ? 1.0 - b : b).epsilon(1e-15));
  }
}

TEST_CASE("SAH PMD model: the completion is canonical and deterministic") {
  const PmdModel a = built_sah();
  const PmdModel b = built_sah();
  CHECK(a.basis == b.basis);
  CHECK(a.half_side == b.half_side);
  for (int j = kK; j < kH; ++j) {
    Eigen::Index largest = 0;
    a.basis.col(j).cwiseAbs().maxCoeff(&largest);
    CHECK(a.basis(largest, j) > 0.0);
    // Orthogonal to the published data columns themselves, not only to their re-orthonormalized copies.
    for (int k = 0; k < kK; ++k) {
      double dot = 0.0;
      for (int i = 0; i < kH; ++i) {
        const double e = kKauthamColumns[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
        dot += (sah_glove_kautham_flip()[static_cast<std::size_t>(i)] ? -e : e) * a.basis(i, j);
      }
      CHECK(std::fabs(dot) < 1e-12);  // QR: the first k columns span the data exactly
    }
  }
  for (int j = 0; j < kH; ++j) MESSAGE("basis column " << j << ": " << a.basis.col(j).transpose());
}

TEST_CASE("SAH PMD model: half-sides are s/2 and the geometric decay between PMD4 and PMD8") {
  const PmdModel m = built_sah();
  for (int j = 0; j < kK; ++j) CHECK(m.half_side[j] == kEigValues[static_cast<std::size_t>(j)] / 2.0);
  const double lambda4 = kEigValues[3] / 2.0;
  const double lambda8 = kEigValues[4] / 2.0;
  const double r = std::pow(0.3032 / 0.7174, 0.25);
  const std::array<double, 6> expect = {lambda4 * r,     lambda4 * r * r, lambda4 * r * r * r,
                                        lambda8 * r,     lambda8 * r * r, lambda8 * r * r * r};
  for (std::size_t n = 0; n < expect.size(); ++n) {
    CHECK(m.half_side[kK + static_cast<int>(n)] == doctest::Approx(expect[n]).epsilon(1e-12));
  }
  // PMD7 * r lands on PMD8: the interpolation is continuous.
  CHECK(m.half_side[7] * r == doctest::Approx(lambda8).epsilon(1e-12));
  MESSAGE("half-sides: " << m.half_side.transpose());
}

TEST_CASE("SAH PMD model: the mean posture matches docs/FORMATS.md's worked check") {
  const PmdModel m = built_sah();
  HandVector hand;
  hand_from_glove(m, m.mean, hand);
  // docs/FORMATS.md (the 11-D glove model), rounded to 0.1°.
  const std::array<double, kHandDofs> expect = {62.5, -5.8, 25.2, 38.5, 1.6,  32.3, 39.0,
                                                0.0,  30.9, 45.8, -0.3, 32.3, 40.9};
  for (int d = 0; d < kHandDofs; ++d) {
    CAPTURE(d);
    CHECK(std::fabs(deg_of(hand, d) - expect[static_cast<std::size_t>(d)]) <= 0.05 + 1e-9);
  }
  // The thumb coupling in degrees: thumb_abduction = 15° - thumb_rotation / 3.
  CHECK(deg_of(hand, 1) == doctest::Approx(15.0 - deg_of(hand, 0) / 3.0).epsilon(1e-12));
}

TEST_CASE("SAH PMD model: Kautham's postures and ours are the same physical pose") {
  PmdBuildReport report;
  const PmdModel m = built_sah(&report);
  const std::array<bool, kMaxPmdDims> flip = sah_glove_kautham_flip();
  std::mt19937_64 rng(test::sweep_seed(7));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = test::sweep_count(50);
  for (int t = 0; t < n; ++t) {
    std::array<double, kK> c{};
    for (double& v : c) v = unit(rng);
    if (t == 0) c.fill(0.5);  // the mean posture
    const std::array<double, kHandDofs> qk = kautham_angles(c);

    // Ours, (a) with the published columns converted exactly, (b) with the model's basis.
    PmdVector exact = m.mean;
    PmdVector model = m.mean;
    double bound = 0.0;  // |model - exact| per coordinate, from the reported column deviation
    for (int k = 0; k < kK; ++k) {
      const double w = kEigValues[static_cast<std::size_t>(k)] * (c[static_cast<std::size_t>(k)] - 0.5);
      for (int i = 0; i < kH; ++i) {
        const double e = kKauthamColumns[static_cast<std::size_t>(k)][static_cast<std::size_t>(i)];
        exact[i] += w * (flip[static_cast<std::size_t>(i)] ? -e : e);
      }
      model += w * m.basis.col(k);
      bound += std::fabs(w) * report.max_published_deviation;
    }
    HandVector hand_exact, hand_model;
    hand_from_glove(m, exact, hand_exact);
    hand_from_glove(m, model, hand_model);
    for (int d = 0; d < kHandDofs; ++d) {
      CAPTURE(t);
      CAPTURE(d);
      const KauthamDof& kd = kKautham[static_cast<std::size_t>(d)];
      const double physical = kd.opposite ? -qk[static_cast<std::size_t>(d)] : qk[static_cast<std::size_t>(d)];
      const Range r = kOurRange[static_cast<std::size_t>(d)];
      CHECK(std::fabs(deg_of(hand_exact, d) - physical) < 1e-9);
      CHECK(std::fabs(deg_of(hand_model, d) - physical) <= bound * (r.hi - r.lo) + 1e-9);
    }
  }
}

TEST_CASE("glove_from_hand inverts the map and names the broken constraint") {
  const PmdModel m = built_sah();
  HandVector hand;
  hand_from_glove(m, m.mean, hand);
  PmdVector glove;
  int broken = 99;
  REQUIRE(glove_from_hand(m, hand, glove, &broken) == Status::Ok);
  CHECK(broken == -1);
  CHECK((glove - m.mean).cwiseAbs().maxCoeff() < 1e-15);

  SUBCASE("thumb rotation and abduction must sum to 1 in normalized units") {
    HandVector bad = hand;
    bad[0] += 10.0 / 90.0;  // thumb_rotation 10° further, thumb_abduction unchanged
    CHECK(glove_from_hand(m, bad, glove, &broken) == Status::NotInPmdMap);
    CHECK(broken == 1);  // coordinate 0 is read from thumb_rotation, so thumb_abduction disagrees
    bad = hand;
    bad[1] -= 2.0 * kPmdMapTolerance;
    CHECK(glove_from_hand(m, bad, glove, &broken) == Status::NotInPmdMap);
    CHECK(broken == 1);
    bad = hand;
    bad[1] -= 0.5 * kPmdMapTolerance;  // within the tolerance
    CHECK(glove_from_hand(m, bad, glove, &broken) == Status::Ok);
  }
  SUBCASE("middle abduction stays at its centre") {
    HandVector bad = hand;
    bad[7] = 0.6;
    CHECK(glove_from_hand(m, bad, glove, &broken) == Status::NotInPmdMap);
    CHECK(broken == 7);
  }
}

// The least-squares problem project_onto_map solves, stated as a matrix: A g = h - offset
// with A(d, coordinate[d]) = gain[d] (a held DOF's row is zero), solved by QR.
PmdVector least_squares_glove(const PmdModel& m, const HandVector& hand) {
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(kHandDofs, m.dims);
  Eigen::VectorXd b(kHandDofs);
  for (int d = 0; d < kHandDofs; ++d) {
    const auto i = static_cast<std::size_t>(d);
    if (m.coordinate[i] >= 0) a(d, m.coordinate[i]) = m.gain[i];
    b[d] = hand[d] - m.offset[i];
  }
  const Eigen::VectorXd g = a.colPivHouseholderQr().solve(b);
  PmdVector out(m.dims);
  for (int c = 0; c < m.dims; ++c) out[c] = g[c];
  return out;
}

double squared_residual(const PmdModel& m, const HandVector& hand, const PmdVector& glove) {
  HandVector back;
  hand_from_glove(m, glove, back);
  return (back - hand).squaredNorm();
}

TEST_CASE("project_onto_map inverts the map on postures on the map") {
  const PmdModel m = built_sah();
  std::mt19937_64 rng(test::sweep_seed(13));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = test::sweep_count(200);
  for (int t = 0; t < n; ++t) {
    CAPTURE(t);
    PmdVector glove(m.dims);
    for (int c = 0; c < m.dims; ++c) glove[c] = unit(rng);
    HandVector hand;
    hand_from_glove(m, glove, hand);
    PmdVector projected;
    project_onto_map(m, hand, projected);
    REQUIRE(projected.size() == m.dims);
    CHECK((projected - glove).cwiseAbs().maxCoeff() < 1e-12);
    PmdVector inverse;
    REQUIRE(glove_from_hand(m, hand, inverse) == Status::Ok);
    CHECK((projected - inverse).cwiseAbs().maxCoeff() < 1e-12);
  }
}

TEST_CASE("project_onto_map gives the least-squares glove coordinates off the map") {
  const PmdModel m = built_sah();
  std::mt19937_64 rng(test::sweep_seed(17));
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = test::sweep_count(200);
  int off_map = 0;
  for (int t = 0; t < n; ++t) {
    CAPTURE(t);
    HandVector hand;
    for (int d = 0; d < kHandDofs; ++d) hand[d] = unit(rng);
    PmdVector glove;
    off_map += glove_from_hand(m, hand, glove) == Status::NotInPmdMap ? 1 : 0;
    PmdVector projected;
    project_onto_map(m, hand, projected);
    CHECK((projected - least_squares_glove(m, hand)).cwiseAbs().maxCoeff() < 1e-9);
    // No coordinate moved either way makes the residual smaller.
    const double best = squared_residual(m, hand, projected);
    for (int c = 0; c < m.dims; ++c) {
      for (const double step : {-1e-4, 1e-4}) {
        PmdVector moved = projected;
        moved[c] += step;
        CHECK(squared_residual(m, hand, moved) > best);
      }
    }
  }
  CHECK(off_map == n);  // random postures break the map's constraints
}

TEST_CASE("project_onto_map: a coordinate that drives no DOF is 0, held DOF do not count") {
  PmdModel m;
  m.dims = 2;
  m.coordinate.fill(-1);
  m.offset.fill(0.5);
  m.gain.fill(0.0);
  m.coordinate[0] = 0;  // two DOF driven by coordinate 0 with gains 1 and 2
  m.gain[0] = 1.0;
  m.coordinate[3] = 0;
  m.gain[3] = 2.0;
  HandVector hand = HandVector::Constant(0.9);  // the held DOF are off their offset
  hand[0] = 0.5 + 0.3;
  hand[3] = 0.5 + 0.4;
  PmdVector glove;
  project_onto_map(m, hand, glove);
  REQUIRE(glove.size() == 2);
  CHECK(glove[0] == doctest::Approx((1.0 * 0.3 + 2.0 * 0.4) / (1.0 + 4.0)).epsilon(1e-15));
  CHECK(glove[1] == 0.0);
}

TEST_CASE("pmd_model_from_published rejects bad data and leaves the model alone") {
  const PmdModel good = built_sah();
  PmdModel m = good;
  SUBCASE("PCA indices not increasing") {
    PmdPublishedData d = sah_published();
    d.pca_index[4] = 4;
    CHECK(pmd_model_from_published(d, m) == Status::InvalidArgument);
  }
  SUBCASE("columns not orthonormal") {
    PmdPublishedData d = sah_published();
    d.columns(4, 1) += 0.01;
    PmdBuildReport report;
    CHECK(pmd_model_from_published(d, m, &report) == Status::InvalidArgument);
    CHECK(report.max_published_deviation > kPmdPublishedTolerance);
  }
  SUBCASE("a coordinate that drives no DOF") {
    PmdPublishedData d = sah_published();
    d.map.coordinate[12] = -1;  // ring_medial held: coordinate 10 drives nothing
    CHECK(pmd_model_from_published(d, m) == Status::InvalidArgument);
  }
  SUBCASE("a non-positive side") {
    PmdPublishedData d = sah_published();
    d.full_side[2] = 0.0;
    CHECK(pmd_model_from_published(d, m) == Status::InvalidArgument);
  }
  CHECK(m.basis == good.basis);
  CHECK(m.half_side == good.half_side);
}

TEST_CASE("pmd_model_from_published: random exactly orthonormal data") {
  std::mt19937_64 rng(test::sweep_seed(11));
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int n = test::sweep_count(200);
  for (int t = 0; t < n; ++t) {
    const int h = 2 + static_cast<int>(rng() % (kMaxPmdDims - 1));
    const int k = 1 + static_cast<int>(rng() % static_cast<unsigned>(h));
    CAPTURE(t);
    CAPTURE(h);
    CAPTURE(k);
    Eigen::MatrixXd g(h, h);
    for (int i = 0; i < h; ++i)
      for (int j = 0; j < h; ++j) g(i, j) = gauss(rng);
    const Eigen::MatrixXd basis = Eigen::HouseholderQR<Eigen::MatrixXd>(g).householderQ();
    // k distinct PCA indices out of 1..h, increasing; decreasing published λ.
    std::array<int, kMaxPmdDims> all{};
    for (int i = 0; i < h; ++i) all[static_cast<std::size_t>(i)] = i + 1;
    std::shuffle(all.begin(), all.begin() + h, rng);
    std::sort(all.begin(), all.begin() + k);
    PmdPublishedData d;
    d.dims = h;
    d.published = k;
    d.mean.resize(h);
    d.columns.resize(h, k);
    d.full_side.resize(k);
    for (int i = 0; i < h; ++i) {
      d.mean[i] = unit(rng);
      d.flip[static_cast<std::size_t>(i)] = unit(rng) < 0.5;
    }
    for (int j = 0; j < k; ++j) {
      d.pca_index[static_cast<std::size_t>(j)] = all[static_cast<std::size_t>(j)];
      d.columns.col(j) = basis.col(j);
      d.full_side[j] = 2.0 * std::pow(0.7, all[static_cast<std::size_t>(j)]) * (1.0 + 0.01 * unit(rng));
    }
    for (int dof = 0; dof < kHandDofs; ++dof) {
      const auto u = static_cast<std::size_t>(dof);
      d.map.coordinate[u] = dof < h ? dof : -1;
      d.map.gain[u] = 1.0;
      d.map.offset[u] = dof < h ? 0.0 : 0.5;
    }
    PmdModel m;
    PmdBuildReport report;
    REQUIRE(pmd_model_from_published(d, m, &report) == Status::Ok);
    CHECK(report.max_published_deviation < 1e-12);
    CHECK((m.basis.transpose() * m.basis - PmdMatrix::Identity(h, h)).cwiseAbs().maxCoeff() < 1e-12);
    for (int j = 0; j < k; ++j) {
      for (int i = 0; i < h; ++i) {
        const double e = d.flip[static_cast<std::size_t>(i)] ? -d.columns(i, j) : d.columns(i, j);
        CHECK(std::fabs(m.basis(i, j) - e) < 1e-12);
      }
    }
    // Every λ is positive; interpolated ones lie between their published neighbours.
    CHECK(m.half_side.minCoeff() > 0.0);
    int completed = k;
    for (int idx = 1, j = 0; idx <= h; ++idx) {
      if (j < k && d.pca_index[static_cast<std::size_t>(j)] == idx) {
        ++j;
        continue;
      }
      if (j > 0 && j < k) {
        const double lo = std::fmin(m.half_side[j - 1], m.half_side[j]);
        const double hi = std::fmax(m.half_side[j - 1], m.half_side[j]);
        CHECK(m.half_side[completed] >= lo * (1 - 1e-12));
        CHECK(m.half_side[completed] <= hi * (1 + 1e-12));
      }
      ++completed;
    }
    CHECK(completed == h);
  }
}

TEST_CASE("building the model and mapping postures allocate nothing") {
  REQUIRE(test::allocation_counting_available());
  const PmdPublishedData d = sah_published();
  PmdModel m;
  PmdVector glove;
  HandVector hand;
  int broken = 0;
  test::CountAllocations counter;
  const Status built = pmd_model_from_published(d, m);
  hand_from_glove(m, m.mean, hand);
  const Status back = glove_from_hand(m, hand, glove, &broken);
  project_onto_map(m, hand, glove);
  CHECK(counter.count() == 0);
  CHECK(built == Status::Ok);
  CHECK(back == Status::Ok);
}
