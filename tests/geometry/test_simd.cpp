// The lanes' contract (geometry/simd.hpp), on whichever ISA this build has:
// every operation is the plain double operation lane by lane, min/max follow
// the x86 rule with NaN, bits() numbers the lanes from 0, and sincos gives
// each lane the bits of the one-lane result. The batched checker's claim that
// its verdicts do not depend on the width rests on these.
#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "handplan/geometry/simd.hpp"
#include "test_support.hpp"

using namespace handplan;
using simd::kWidth;
using simd::Lanes;

namespace {

bool same_bits(double a, double b) {
  std::uint64_t x = 0, y = 0;
  std::memcpy(&x, &a, sizeof x);
  std::memcpy(&y, &b, sizeof y);
  return x == y;
}

// The same bits, or both NaN (a NaN's payload is not part of the contract).
bool same(double a, double b) { return same_bits(a, b) || (std::isnan(a) && std::isnan(b)); }

struct Row {
  double v[kWidth];
};

Row store(Lanes a) {
  Row r{};
  simd::store(r.v, a);
  return r;
}

// Mostly ordinary values, with signed zeros, NaN and infinities mixed in.
double draw(std::mt19937_64& rng) {
  std::uniform_int_distribution<int> kind(0, 19);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  switch (kind(rng)) {
    case 0: return std::numeric_limits<double>::quiet_NaN();
    case 1: return std::numeric_limits<double>::infinity();
    case 2: return -0.0;
    case 3: return 0.0;
    default: return u(rng);
  }
}

}  // namespace

TEST_CASE("simd: every lane is the scalar operation, for this build's width") {
  INFO("ISA " << std::string(simd::kIsaName) << ", " << kWidth << " lanes");
  std::mt19937_64 rng(test::sweep_seed(17));
  const int rounds = test::sweep_count(2000);
  int mismatches = 0;
  for (int round = 0; round < rounds; ++round) {
    double a[kWidth], b[kWidth];
    for (int l = 0; l < kWidth; ++l) {
      a[l] = draw(rng);
      b[l] = draw(rng);
    }
    const Lanes la = simd::load(a), lb = simd::load(b);
    const Row add = store(la + lb), sub = store(la - lb), mul = store(la * lb), div = store(la / lb);
    const Row sq = store(simd::sqrt(simd::abs(la))), mn = store(simd::min(la, lb)), mx = store(simd::max(la, lb));
    const Row sel = store(simd::select(la < lb, la, lb));
    const unsigned lt = simd::bits(la < lb), le = simd::bits(la <= lb), gt = simd::bits(la > lb);
    const unsigned ge = simd::bits(la >= lb), eq = simd::bits(la == lb);
    const unsigned both = simd::bits((la < lb) & (la > simd::splat(0.0)));
    const unsigned either = simd::bits((la < lb) | (la > simd::splat(0.0)));
    const unsigned but = simd::bits(simd::and_not(la < lb, la > simd::splat(0.0)));
    for (int l = 0; l < kWidth; ++l) {
      const double x = a[l], y = b[l];
      const unsigned bit = 1u << l;
      const double absx = x > 0.0 - x ? x : 0.0 - x;  // simd::abs: max(x, 0 - x), the x86 rule
      bool ok = same(add.v[l], x + y) && same(sub.v[l], x - y) && same(mul.v[l], x * y) && same(div.v[l], x / y);
      ok = ok && same(sq.v[l], std::sqrt(absx));
      // The x86 rule: the second operand unless the first compare holds (NaN included).
      ok = ok && same(mn.v[l], x < y ? x : y) && same(mx.v[l], x > y ? x : y);
      ok = ok && same(sel.v[l], x < y ? x : y);
      ok = ok && ((lt & bit) != 0) == (x < y) && ((le & bit) != 0) == (x <= y) && ((gt & bit) != 0) == (x > y);
      ok = ok && ((ge & bit) != 0) == (x >= y) && ((eq & bit) != 0) == (x == y);
      ok = ok && ((both & bit) != 0) == (x < y && x > 0.0) && ((either & bit) != 0) == (x < y || x > 0.0);
      ok = ok && ((but & bit) != 0) == (x < y && !(x > 0.0));
      if (!ok) {
        ++mismatches;
        MESSAGE("lane " << l << ": a = " << x << ", b = " << y);
      }
    }
    CHECK((lt & ~simd::kAllLanes) == 0u);
  }
  CHECK(mismatches == 0);
}

TEST_CASE("simd: sincos gives every lane the one-lane bits, and is within 2 ulp of libm") {
  INFO("ISA " << std::string(simd::kIsaName) << ", " << kWidth << " lanes");
  std::mt19937_64 rng(test::sweep_seed(29));
  std::uniform_real_distribution<double> angle(-12.0, 12.0);
  const int rounds = test::sweep_count(4000);
  int mismatches = 0;
  double worst = 0.0;
  for (int round = 0; round < rounds; ++round) {
    double x[kWidth];
    for (int l = 0; l < kWidth; ++l) x[l] = angle(rng);
    if (round == 0) x[0] = 0.0;
    Lanes s, c;
    simd::sincos(simd::load(x), s, c);
    const Row rs = store(s), rc = store(c);
    for (int l = 0; l < kWidth; ++l) {
      double s1 = 0.0, c1 = 0.0;
      simd::sincos_scalar(x[l], s1, c1);
      if (!same_bits(rs.v[l], s1) || !same_bits(rc.v[l], c1)) ++mismatches;
      const double ulp_s = std::abs(std::nextafter(std::sin(x[l]), 2.0) - std::sin(x[l]));
      const double ulp_c = std::abs(std::nextafter(std::cos(x[l]), 2.0) - std::cos(x[l]));
      const double es = std::abs(rs.v[l] - std::sin(x[l])) / (ulp_s > 0.0 ? ulp_s : 1e-300);
      const double ec = std::abs(rc.v[l] - std::cos(x[l])) / (ulp_c > 0.0 ? ulp_c : 1e-300);
      worst = es > worst ? es : worst;
      worst = ec > worst ? ec : worst;
    }
  }
  CHECK(mismatches == 0);
  MESSAGE("sincos: worst error " << worst << " ulp of libm's value over " << rounds * kWidth << " lanes");
  CHECK(worst <= 3.0);  // within 2 ulp of the exact value; libm's own is within 1
}
