// HAND MOTION (the paper's Section III-B, steps 1-7): the subspaces SC^j of the
// PMD box, their ordering and the per-sample map.
#include <doctest/doctest.h>

#include <limits>

#include <Eigen/LU>

#include <cmath>
#include <memory>
#include <random>

#include "alloc_counter.hpp"
#include "handplan/planner/hand_motion.hpp"
#include "json_reader.hpp"
#include "test_support.hpp"

using namespace handplan;

namespace {

PmdVector vec(std::initializer_list<double> v) {
  PmdVector out(static_cast<Eigen::Index>(v.size()));
  Eigen::Index i = 0;
  for (double x : v) out[i++] = x;
  return out;
}

// A small H-D model: hand DOF i <- glove coordinate i for i < H, the rest held at 0.5.
PmdModel small_model(const PmdMatrix& basis, const PmdVector& lambda, double mean, int published) {
  PmdModel m;
  const auto h = static_cast<int>(lambda.size());
  m.dims = h;
  m.published = published;
  m.basis = basis;
  m.mean = PmdVector::Constant(h, mean);
  m.half_side = lambda;
  for (int d = 0; d < kHandDofs; ++d) {
    const auto u = static_cast<std::size_t>(d);
    m.coordinate[u] = d < h ? d : -1;
    m.gain[u] = d < h ? 1.0 : 0.0;
    m.offset[u] = d < h ? 0.0 : 0.5;
  }
  return m;
}

PmdVector glove_of(const HandMotion& hm, int j, const PmdVector& s) {
  PmdVector e, g;
  REQUIRE(hand_motion_point(hm, j, s, e) == Status::Ok);
  hand_motion_glove_of(hm, e, g);
  return g;
}

// The posture lies in SC^j: some s in [0, 1]^j maps onto it (within 1e-9).
void check_in_subspace(const HandMotion& hm, int j, const PmdVector& glove) {
  PmdVector s;
  double residual = 1.0;
  REQUIRE(hand_motion_locate(hm, j, glove, s, &residual) == Status::Ok);
  REQUIRE(s.size() == j);
  for (int k = 0; k < j; ++k) {
    CHECK(s[k] >= -1e-12);
    CHECK(s[k] <= 1.0 + 1e-12);
    s[k] = std::fmin(1.0, std::fmax(0.0, s[k]));
  }
  CHECK(residual <= 1e-9);
  CHECK((glove_of(hm, j, s) - glove).cwiseAbs().maxCoeff() <= 1e-9);
}

// SC^j as a matrix (H x j): the point map is affine, so its columns are e(s + 1_k/2) - e(s).
Eigen::MatrixXd subspace_matrix(const HandMotion& hm, int j) {
  const PmdVector centre = PmdVector::Constant(j, 0.5);
  PmdVector e0, ek;
  REQUIRE(hand_motion_point(hm, j, centre, e0) == Status::Ok);
  Eigen::MatrixXd a(hm.dims, j);
  for (int k = 0; k < j; ++k) {
    PmdVector s = centre;
    s[k] = 1.0;
    REQUIRE(hand_motion_point(hm, j, s, ek) == Status::Ok);
    a.col(k) = 2.0 * (ek - e0);
  }
  return a;
}

int rank_of(const Eigen::MatrixXd& a) {
  Eigen::FullPivLU<Eigen::MatrixXd> lu(a);
  lu.setThreshold(1e-9);
  return static_cast<int>(lu.rank());
}

// The 3-4-5 rotation: ê_1 = (0.6, 0.8), ê_2 = (-0.8, 0.6).
PmdMatrix rotation345() {
  PmdMatrix e(2, 2);
  e << 0.6, -0.8, 0.8, 0.6;
  return e;
}

// The SAH glove model from the robot file's "pmd" block (published data, Kautham's
// convention), built by the core; the map is the SAH one (the loader checks the file's).
std::unique_ptr<PmdModel> sah_model() {
  const nlohmann::json pmd = io::read_json_file(test::source_dir() + "/config/robots/sah_arm3.json").at("pmd");
  PmdPublishedData d;
  const auto& published = pmd.at("published");
  d.dims = static_cast<int>(pmd.at("kautham_mean").size());
  d.published = static_cast<int>(published.size());
  d.mean.resize(d.dims);
  d.columns.resize(d.dims, d.published);
  d.full_side.resize(d.published);
  for (int i = 0; i < d.dims; ++i) {
    const auto u = static_cast<std::size_t>(i);
    d.mean[i] = pmd.at("kautham_mean")[u].get<double>();
    d.flip[u] = pmd.at("kautham_flip")[u].get<bool>();
  }
  for (int j = 0; j < d.published; ++j) {
    const auto& col = published[static_cast<std::size_t>(j)];
    d.pca_index[static_cast<std::size_t>(j)] = col.at("pca_index").get<int>();
    d.full_side[j] = col.at("eig_value").get<double>();
    for (int i = 0; i < d.dims; ++i) d.columns(i, j) = col.at("column")[static_cast<std::size_t>(i)].get<double>();
  }
  d.map = sah_glove_hand_map();
  auto m = std::make_unique<PmdModel>();
  REQUIRE(pmd_model_from_published(d, *m) == Status::Ok);
  return m;
}

}  // namespace

TEST_CASE("HAND MOTION, 2-D (Fig. 4): hand-computed chord, order and samples") {
  // b = 0.5, λ = (0.4, 0.2) along ê_1, ê_2. Start and goal at λ-scaled PMD
  // coordinates (-0.5, 0) and (0, 0.5): d = (0.5, 0.5); the line meets the faces
  // at α ∈ {-1, 3} (axis 1) and {-2, 2} (axis 2): α_min = -1, α_max = 2,
  // e_min = (-1, -0.5), e_max = (0.5, 1), e_mid = (-0.25, 0.25), p = (0.75, 0.75).
  // Unscaled |p·ê|: 0.3 (ê_1), 0.15 (ê_2): ê_2 comes first.
  const PmdModel m = small_model(rotation345(), vec({0.4, 0.2}), 0.5, 2);
  const PmdVector ini = vec({0.38, 0.34});  // b + 0.4·(-0.5)·ê_1
  const PmdVector goal = vec({0.42, 0.56}); // b + 0.2·0.5·ê_2
  HandMotion hm;
  REQUIRE(prepare_hand_motion(m, ini, goal, HandMotionOptions{}, hm) == Status::Ok);
  CHECK(hm.order[0] == 1);
  CHECK(hm.order[1] == 0);
  CHECK(hm.alpha_min == doctest::Approx(-1.0));
  CHECK(hm.alpha_max == doctest::Approx(2.0));
  CHECK((hm.e_mid - vec({0.25, -0.25})).cwiseAbs().maxCoeff() < 1e-12);  // reordered: (ê_2, ê_1)
  CHECK((hm.p - vec({0.75, 0.75})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((hm.e_min - vec({-0.5, -1.0})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((hm.e_max - vec({1.0, 0.5})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(hm.s_ini == doctest::Approx(1.0 / 3.0));
  CHECK(hm.s_goal == doctest::Approx(2.0 / 3.0));
  CHECK_FALSE(hm.box_grown);
  CHECK(hm.p_tail == 2);

  // j = 1: the chord. s = 0 -> e_min = b - 0.4 ê_1 - 0.1 ê_2 = (0.34, 0.12); s = 1 -> (0.46, 0.78).
  CHECK((glove_of(hm, 1, vec({0.0})) - vec({0.34, 0.12})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 1, vec({1.0})) - vec({0.46, 0.78})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 1, vec({1.0 / 3.0})) - ini).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 1, vec({2.0 / 3.0})) - goal).cwiseAbs().maxCoeff() < 1e-12);
  // j = 2: s[0] sweeps ê_2 over the whole box, s[1] the projection of P onto ê_1 (e_1 ∈ [-1, 0.5]).
  CHECK((glove_of(hm, 2, vec({0.0, 0.0})) - vec({0.42, 0.06})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 2, vec({1.0, 1.0})) - vec({0.46, 0.78})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 2, vec({0.25, 0.5})) - vec({0.52, 0.36})).cwiseAbs().maxCoeff() < 1e-12);
  // The start in SC^2 at s = (0.5, 1/3).
  PmdVector s;
  REQUIRE(hand_motion_locate(hm, 2, ini, s) == Status::Ok);
  CHECK((s - vec({0.5, 1.0 / 3.0})).cwiseAbs().maxCoeff() < 1e-12);
}

TEST_CASE("HAND MOTION, 3-D (Fig. 5): SC^1, SC^2, SC^3 by hand") {
  // E = I, b = 0.5, λ = (0.4, 0.3, 0.2). Scaled start (0, -0.5, 0.5), goal (0.5, 0, 0.5):
  // d = (0.5, 0.5, 0), axis 3 parallel to the line (skipped). α ∈ [-1, 2];
  // e_min = (-0.5, -1, 0.5), e_max = (1, 0.5, 0.5); e_mid = (0.25, -0.25, 0.5), p = (0.75, 0.75, 0).
  // Unscaled keys 0.3, 0.225, 0: the order is ê_3, ê_2, ê_1.
  const PmdModel m = small_model(PmdMatrix::Identity(3, 3), vec({0.4, 0.3, 0.2}), 0.5, 3);
  const PmdVector ini = vec({0.5, 0.35, 0.6});
  const PmdVector goal = vec({0.7, 0.5, 0.6});
  HandMotion hm;
  REQUIRE(prepare_hand_motion(m, ini, goal, HandMotionOptions{}, hm) == Status::Ok);
  CHECK(hm.order[0] == 2);
  CHECK(hm.order[1] == 1);
  CHECK(hm.order[2] == 0);
  CHECK(hm.alpha_min == doctest::Approx(-1.0));
  CHECK(hm.alpha_max == doctest::Approx(2.0));
  CHECK((hm.e_mid - vec({0.5, -0.25, 0.25})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((hm.p - vec({0.0, 0.75, 0.75})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK(hm.p_tail == 3);
  // SC^1: the chord, from b + λ∘e_min = (0.3, 0.2, 0.6) to (0.9, 0.65, 0.6).
  CHECK((glove_of(hm, 1, vec({0.0})) - vec({0.3, 0.2, 0.6})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 1, vec({1.0})) - vec({0.9, 0.65, 0.6})).cwiseAbs().maxCoeff() < 1e-12);
  // SC^2 = (ê_3, p^2 = p): s = (0, 0) -> e = (-0.5, -1, -1) -> (0.3, 0.2, 0.3).
  CHECK((glove_of(hm, 2, vec({0.0, 0.0})) - vec({0.3, 0.2, 0.3})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((glove_of(hm, 2, vec({1.0, 0.5})) - vec({0.6, 0.425, 0.7})).cwiseAbs().maxCoeff() < 1e-12);
  // SC^3 = (ê_3, ê_2, p^3 = 0.75 ê_1): s = (1, 0, 0) -> e = (-0.5, -1, 1) -> (0.3, 0.2, 0.7).
  CHECK((glove_of(hm, 3, vec({1.0, 0.0, 0.0})) - vec({0.3, 0.2, 0.7})).cwiseAbs().maxCoeff() < 1e-12);
  // The start in SC^3 at s = (0.75, 0.25, 1/3); in SC^1 at 1/3.
  PmdVector s;
  REQUIRE(hand_motion_locate(hm, 3, ini, s) == Status::Ok);
  CHECK((s - vec({0.75, 0.25, 1.0 / 3.0})).cwiseAbs().maxCoeff() < 1e-12);
  REQUIRE(hand_motion_locate(hm, 1, ini, s) == Status::Ok);
  CHECK(s[0] == doctest::Approx(1.0 / 3.0));
  for (int j = 1; j <= 3; ++j) {
    check_in_subspace(hm, j, ini);
    check_in_subspace(hm, j, goal);
    CHECK(rank_of(subspace_matrix(hm, j)) == j);
  }
}

TEST_CASE("HAND MOTION ordering: ties, completed directions, box size") {
  const PmdMatrix eye = PmdMatrix::Identity(3, 3);
  HandMotion hm;
  SUBCASE("a tie in |p·ê| goes to the larger λ") {
    // Scaled d = (0.3, 0.4, 0): unscaled keys ∝ 0.3·0.4 = 0.4·0.3, a tie.
    const PmdModel m = small_model(eye, vec({0.4, 0.3, 0.2}), 0.5, 3);
    REQUIRE(prepare_hand_motion(m, vec({0.5, 0.5, 0.5}), vec({0.62, 0.62, 0.5}), HandMotionOptions{}, hm) ==
            Status::Ok);
    CHECK(hm.order[0] == 2);
    CHECK(hm.order[1] == 0);  // λ 0.4 before λ 0.3
    CHECK(hm.order[2] == 1);
    // Goal slightly further along ê_1: its key (0.325) passes ê_2's (0.3), so ê_2 comes first.
    REQUIRE(prepare_hand_motion(m, vec({0.5, 0.5, 0.5}), vec({0.63, 0.62, 0.5}), HandMotionOptions{}, hm) ==
            Status::Ok);
    CHECK(hm.order[1] == 1);
    CHECK(hm.order[2] == 0);
  }
  SUBCASE("the completed directions come after the published ones") {
    // The 3-D case above with only ê_1, ê_2 published: ê_3 has the smallest key (0) but goes last.
    const PmdModel m = small_model(eye, vec({0.4, 0.3, 0.2}), 0.5, 2);
    REQUIRE(prepare_hand_motion(m, vec({0.5, 0.35, 0.6}), vec({0.7, 0.5, 0.6}), HandMotionOptions{}, hm) ==
            Status::Ok);
    CHECK(hm.order[0] == 1);
    CHECK(hm.order[1] == 0);
    CHECK(hm.order[2] == 2);
    // p = (0.75, 0.75, 0) over (ê_2, ê_1, ê_3): p^3 vanishes, SC^3 sweeps ê_3 instead.
    CHECK(hm.p_tail == 2);
    CHECK(rank_of(subspace_matrix(hm, 3)) == 3);
    CHECK((glove_of(hm, 3, vec({0.5, 0.5, 0.0})) - vec({0.5, 0.5, 0.3})).cwiseAbs().maxCoeff() < 1e-12);
    for (int j = 1; j <= 3; ++j) {
      check_in_subspace(hm, j, vec({0.5, 0.35, 0.6}));
      check_in_subspace(hm, j, vec({0.7, 0.5, 0.6}));
    }
  }
  SUBCASE("by box size: larger λ first, completed still last") {
    const PmdModel m = small_model(eye, vec({0.3, 0.4, 0.5}), 0.5, 2);
    HandMotionOptions by_size;
    by_size.ordering = PmdOrdering::ByBoxSize;
    REQUIRE(prepare_hand_motion(m, vec({0.5, 0.35, 0.6}), vec({0.7, 0.5, 0.6}), by_size, hm) == Status::Ok);
    CHECK(hm.order[0] == 1);
    CHECK(hm.order[1] == 0);
    CHECK(hm.order[2] == 2);
  }
}

TEST_CASE("HAND MOTION: start == goal sweeps the first axes of the ordering through the posture") {
  const PmdModel m = small_model(rotation345(), vec({0.4, 0.2}), 0.5, 2);
  const PmdVector posture = vec({0.38, 0.34});
  HandMotion hm;
  REQUIRE(prepare_hand_motion(m, posture, posture, HandMotionOptions{}, hm) == Status::Ok);
  CHECK(hm.same_posture);
  CHECK(hm.p_tail == 0);
  CHECK(hm.order[0] == 0);  // all keys 0: the larger λ first
  // SC^1: the line along ê_1 through the posture, across the whole box.
  const PmdVector lo = glove_of(hm, 1, vec({0.0}));
  const PmdVector hi = glove_of(hm, 1, vec({1.0}));
  // posture = b - 0.2 ê_1: the ends are b ∓ 0.4 ê_1 with the same ê_2 part (0).
  CHECK((lo - vec({0.5 - 0.24, 0.5 - 0.32})).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((hi - vec({0.5 + 0.24, 0.5 + 0.32})).cwiseAbs().maxCoeff() < 1e-12);
  for (int j = 1; j <= 2; ++j) {
    check_in_subspace(hm, j, posture);
    CHECK(rank_of(subspace_matrix(hm, j)) == j);
  }
}

TEST_CASE("HAND MOTION: a start outside W^H grows the box and says so") {
  const PmdModel m = small_model(PmdMatrix::Identity(3, 3), vec({0.2, 0.2, 0.2}), 0.5, 3);
  HandMotion hm;
  // Start 0.3 beyond b along ê_2 (λ 0.2): λ_2 becomes 0.3.
  REQUIRE(prepare_hand_motion(m, vec({0.5, 0.8, 0.5}), vec({0.6, 0.5, 0.5}), HandMotionOptions{}, hm) ==
          Status::Ok);
  CHECK(hm.box_grown);
  CHECK(hm.grown_columns == 2u);
  CHECK(hm.max_growth == doctest::Approx(1.5));
  for (int i = 0; i < 3; ++i) {
    const double expect = hm.order[static_cast<std::size_t>(i)] == 1 ? 0.3 : 0.2;
    CHECK(hm.frame.half_side[i] == doctest::Approx(expect));
  }
  for (int j = 1; j <= 3; ++j) {
    check_in_subspace(hm, j, vec({0.5, 0.8, 0.5}));
    check_in_subspace(hm, j, vec({0.6, 0.5, 0.5}));
  }
}

TEST_CASE("HAND MOTION rejects bad input and samples outside the joint ranges") {
  const PmdModel m = small_model(PmdMatrix::Identity(2, 2), vec({0.6, 0.2}), 0.5, 2);
  HandMotion hm;
  REQUIRE(prepare_hand_motion(m, vec({0.5, 0.5}), vec({0.6, 0.55}), HandMotionOptions{}, hm) == Status::Ok);
  PmdVector e, glove;
  HandVector hand;
  CHECK(hand_motion_point(hm, 0, vec({}), e) == Status::InvalidArgument);
  CHECK(hand_motion_point(hm, 3, vec({0.5, 0.5, 0.5}), e) == Status::InvalidArgument);
  CHECK(hand_motion_point(hm, 2, vec({0.5}), e) == Status::InvalidArgument);
  CHECK(hand_motion_point(hm, 1, vec({1.5}), e) == Status::InvalidArgument);
  CHECK(hand_motion_point(hm, 1, vec({std::numeric_limits<double>::quiet_NaN()}), e) == Status::InvalidArgument);
  CHECK(prepare_hand_motion(m, vec({0.5}), vec({0.6, 0.55}), HandMotionOptions{}, hm) == Status::InvalidArgument);
  // λ_1 = 0.6 around 0.5 and a line mostly along ê_1 (p = (1, 0.3)): SC^2 reaches glove
  // coordinate 0 = -0.1 and 1.1, beyond DOF 0's range.
  REQUIRE(prepare_hand_motion(m, vec({0.5, 0.5}), vec({0.6, 0.51}), HandMotionOptions{}, hm) == Status::Ok);
  CHECK((hm.p - vec({0.3, 1.0})).cwiseAbs().maxCoeff() < 1e-12);
  int bad = 99;
  CHECK(hand_motion_sample(hm, 2, vec({0.5, 0.5}), glove, hand, &bad) == Status::Ok);
  CHECK(bad == -1);
  bool rejected = false;
  for (double s0 : {0.0, 1.0}) {
    for (double s1 : {0.0, 1.0}) {
      const Status st = hand_motion_sample(hm, 2, vec({s0, s1}), glove, hand, &bad);
      HandVector expect;
      hand_from_glove(m, glove, expect);
      int first_bad = -1;
      for (int d = kHandDofs - 1; d >= 0; --d) {
        if (expect[d] < -kHandRangeTolerance || expect[d] > 1.0 + kHandRangeTolerance) first_bad = d;
      }
      CHECK((st == Status::OutOfRange) == (first_bad >= 0));
      CHECK(bad == first_bad);
      rejected = rejected || st == Status::OutOfRange;
    }
  }
  CHECK(rejected);
}

TEST_CASE("HAND MOTION on the SAH model: random start/goal pairs") {
  const std::unique_ptr<PmdModel> model = sah_model();
  const PmdModel& m = *model;
  REQUIRE(m.dims == kSahGloveDims);
  const int h = m.dims;
  std::mt19937_64 rng(test::sweep_seed(21));
  std::uniform_real_distribution<double> cube(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int pairs = test::sweep_count(40);
  std::array<long, kMaxPmdDims + 1> samples{}, rejected{};
  for (int t = 0; t < pairs; ++t) {
    CAPTURE(t);
    // Start and goal inside the box (most pairs), or anywhere in the joint ranges (grows the box).
    const bool anywhere = t % 4 == 3;
    PmdVector ini, goal;
    for (PmdVector* g : {&ini, &goal}) {
      if (anywhere) {
        HandVector hand;
        for (int d = 0; d < kHandDofs; ++d) hand[d] = unit(rng);
        hand[0] = 1.0 - hand[1];  // the thumb coupling
        hand[7] = 0.5;            // middle abduction at its centre
        REQUIRE(glove_from_hand(m, hand, *g) == Status::Ok);
      } else {
        PmdVector e(h);
        for (int i = 0; i < h; ++i) e[i] = cube(rng);
        *g = m.mean + m.basis * m.half_side.cwiseProduct(e);
      }
    }
    const PmdOrdering ordering = t % 5 == 4 ? PmdOrdering::ByBoxSize : PmdOrdering::ByProjection;
    HandMotionOptions options;
    options.ordering = ordering;
    HandMotion hm;
    REQUIRE(prepare_hand_motion(m, ini, goal, options, hm) == Status::Ok);
    if (!anywhere) CHECK_FALSE(hm.box_grown);

    // The ordering: a permutation, published first, keys (|p·ê| unscaled) non-decreasing.
    std::array<bool, kMaxPmdDims> seen{};
    for (int i = 0; i < h; ++i) {
      const int c = hm.order[static_cast<std::size_t>(i)];
      REQUIRE(c >= 0);
      REQUIRE(c < h);
      CHECK_FALSE(seen[static_cast<std::size_t>(c)]);
      seen[static_cast<std::size_t>(c)] = true;
      CHECK((i < m.published) == (c < m.published));
      CHECK((hm.frame.basis.col(i) - m.basis.col(c)).cwiseAbs().maxCoeff() == 0.0);
      if (ordering == PmdOrdering::ByProjection && i > 0 && i != m.published) {
        CHECK(std::fabs(hm.p[i]) * hm.frame.half_side[i] >=
              std::fabs(hm.p[i - 1]) * hm.frame.half_side[i - 1] - kPmdOrderTieTolerance);
      }
    }
    CHECK(hm.frame.mean == m.mean);  // b does not change

    for (int j = 1; j <= h; ++j) {
      CAPTURE(j);
      check_in_subspace(hm, j, ini);
      check_in_subspace(hm, j, goal);
      CHECK(rank_of(subspace_matrix(hm, j)) == j);
      for (int l = 0; l < 8; ++l) {
        PmdVector s(j);
        for (int k = 0; k < j; ++k) s[k] = unit(rng);
        if (l == 0) s.setZero();  // a corner
        PmdVector glove, e;
        HandVector hand;
        const Status st = hand_motion_sample(hm, j, s, glove, hand);
        ++samples[static_cast<std::size_t>(j)];
        rejected[static_cast<std::size_t>(j)] += st == Status::OutOfRange ? 1 : 0;
        CHECK((st == Status::Ok || st == Status::OutOfRange));
        // Every sample in W^H (the query's box), checked from its glove coordinates.
        hand_motion_point_of(hm, glove, e);
        CHECK(e.cwiseAbs().maxCoeff() <= 1.0 + 1e-9);
        // SC^j lies in SC^(j+1).
        if (j < h) check_in_subspace(hm, j + 1, glove);
      }
    }
  }
  for (int j = 1; j <= h; ++j) {
    MESSAGE("SAH, j = " << j << ": " << rejected[static_cast<std::size_t>(j)] << " of "
                        << samples[static_cast<std::size_t>(j)] << " samples outside the joint ranges");
  }
}

TEST_CASE("HAND MOTION is deterministic and allocates nothing") {
  REQUIRE(test::allocation_counting_available());
  const std::unique_ptr<PmdModel> model = sah_model();
  const PmdModel& m = *model;
  PmdVector ini = m.mean;
  PmdVector goal = m.mean + 0.6 * m.half_side[0] * m.basis.col(0) - 0.3 * m.half_side[3] * m.basis.col(3);
  ini += 0.2 * m.half_side[1] * m.basis.col(1);
  auto hm1 = std::make_unique<HandMotion>();
  auto hm2 = std::make_unique<HandMotion>();
  PmdVector s1, s2, g1, g2;
  HandVector h1, h2;
  Rng r1(5), r2(5);
  long allocations = 0;
  bool same = true;
  {
    test::CountAllocations counter;
    const Status a = prepare_hand_motion(m, ini, goal, HandMotionOptions{}, *hm1);
    const Status b = prepare_hand_motion(m, ini, goal, HandMotionOptions{}, *hm2);
    same = same && a == Status::Ok && b == Status::Ok;
    for (int j = 1; j <= m.dims; ++j) {
      for (int l = 0; l < 50; ++l) {
        const Status x = hand_motion_draw(*hm1, j, r1, s1, g1, h1);
        const Status y = hand_motion_draw(*hm2, j, r2, s2, g2, h2);
        same = same && x == y && s1 == s2 && g1 == g2 && h1 == h2;
        double residual = 0.0;
        same = same && hand_motion_locate(*hm1, j, g1, s2, &residual) == Status::Ok;
      }
    }
    allocations = counter.count();
  }
  CHECK(allocations == 0);
  CHECK(same);
  CHECK(hm1->order == hm2->order);
  CHECK(hm1->p == hm2->p);
  CHECK(hm1->e_mid == hm2->e_mid);
}
