#include "handplan/geometry/simd.hpp"

namespace handplan::simd {
namespace {

// pi/2 in three parts: the first two have 33 significant bits, so k * part is
// exact for |k| < 2^20; together they are pi/2 to 1e-37.
constexpr double kPio2Hi = 0x1.921fb544p+0;
constexpr double kPio2Mid = 0x1.0b4611a6p-34;
constexpr double kPio2Lo = 0x1.3198a2e037073p-69;
constexpr double kTwoOverPi = 0x1.45f306dc9c883p-1;

// The series' coefficients past the first terms, highest degree first:
// sin r = r + r z (-1/3! + z/5! - ...), cos r = 1 - z/2 + z^2 (1/4! - z/6! + ...).
constexpr double kSinTail[] = {1.0 / 355687428096000.0, -1.0 / 1307674368000.0, 1.0 / 6227020800.0,
                               -1.0 / 39916800.0,        1.0 / 362880.0,          -1.0 / 5040.0,
                               1.0 / 120.0,              -1.0 / 6.0};
constexpr double kCosTail[] = {-1.0 / 6402373705728000.0, 1.0 / 20922789888000.0, -1.0 / 87178291200.0,
                               1.0 / 479001600.0,         -1.0 / 3628800.0,       1.0 / 40320.0,
                               -1.0 / 720.0,              1.0 / 24.0};

template <int N>
Lanes horner(Lanes z, const double (&coefficients)[N]) noexcept {
  Lanes p = splat(coefficients[0]);
  for (int i = 1; i < N; ++i) p = p * z + splat(coefficients[i]);
  return p;
}

}  // namespace

void sincos(Lanes x, Lanes& s, Lanes& c) noexcept {
  // x = k pi/2 + r, |r| <= pi/4 (a hair more at rounding ties: harmless).
  const Lanes k = round_nearest(x * splat(kTwoOverPi));
  const Lanes r = ((x - k * splat(kPio2Hi)) - k * splat(kPio2Mid)) - k * splat(kPio2Lo);
  const Lanes z = r * r;
  // Taylor series, Horner form.
  const Lanes sin_r = r + (r * z) * horner(z, kSinTail);
  const Lanes cos_r = (splat(1.0) - splat(0.5) * z) + (z * z) * horner(z, kCosTail);
  // The quadrant q = k mod 4 in {0, 1, 2, 3}, exactly: k - 4 floor(k / 4).
  const Lanes quarter = k * splat(0.25);
  Lanes fl = round_nearest(quarter);
  fl = select(fl > quarter, fl - splat(1.0), fl);
  const Lanes q = k - splat(4.0) * fl;
  // sin(r + q pi/2) = sin r, cos r, -sin r, -cos r; cos(...) = cos r, -sin r, -cos r, sin r.
  const Mask odd = (q == splat(1.0)) | (q == splat(3.0));
  const Mask sin_negative = q >= splat(2.0);
  const Mask cos_negative = (q == splat(1.0)) | (q == splat(2.0));
  const Lanes zero = splat(0.0);
  const Lanes s0 = select(odd, cos_r, sin_r);
  const Lanes c0 = select(odd, sin_r, cos_r);
  s = select(sin_negative, zero - s0, s0);
  c = select(cos_negative, zero - c0, c0);
}

void sincos_scalar(double x, double& s, double& c) noexcept {
  Lanes ls, lc;
  sincos(splat(x), ls, lc);
  double out_s[kWidth], out_c[kWidth];
  store(out_s, ls);
  store(out_c, lc);
  s = out_s[0];
  c = out_c[0];
}

}  // namespace handplan::simd
