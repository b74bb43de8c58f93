// A few lanes of doubles at a time: the one SIMD layer of the core.
//
// `Lanes` holds kWidth doubles: 8 with AVX-512 (HANDPLAN_HOST_ISA=avx512), 4
// with AVX (HANDPLAN_HOST_ISA=avx2), 2 with SSE2 (every x86-64) and NEON
// (aarch64), 1 elsewhere (armhf, the Cortex-M7: plain doubles). Every operation
// is one IEEE-754 operation per lane (add, sub, mul, div, sqrt, compare, min,
// max, select), with no fused multiply-add, so a computation written with these
// gives the same bits in every lane and on every ISA: the batched checker's
// verdicts do not depend on the width. min/max follow the x86 rule (the second
// operand when the first compare is false, NaN included) on every target.
#pragma once

#include <cmath>
#include <cstdint>

#if defined(__AVX512F__)
#include <immintrin.h>
#define HANDPLAN_SIMD_AVX512 1
#elif defined(__AVX__)
#include <immintrin.h>
#define HANDPLAN_SIMD_AVX 1
#elif defined(__SSE2__)
#include <emmintrin.h>
#define HANDPLAN_SIMD_SSE2 1
#elif defined(__aarch64__) && defined(__ARM_NEON)
#include <arm_neon.h>
#define HANDPLAN_SIMD_NEON 1
#endif

namespace handplan::simd {

#if defined(HANDPLAN_SIMD_AVX512)
inline constexpr int kWidth = 8;
inline constexpr const char* kIsaName = "avx512";
struct Lanes {
  __m512d v;
};
// A compare's result is a mask register: bit i is lane i.
struct Mask {
  __mmask8 v;
};
inline Lanes splat(double x) noexcept { return {_mm512_set1_pd(x)}; }
inline Lanes load(const double* p) noexcept { return {_mm512_loadu_pd(p)}; }
inline void store(double* p, Lanes a) noexcept { _mm512_storeu_pd(p, a.v); }
inline Lanes operator+(Lanes a, Lanes b) noexcept { return {_mm512_add_pd(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) noexcept { return {_mm512_sub_pd(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) noexcept { return {_mm512_mul_pd(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) noexcept { return {_mm512_div_pd(a.v, b.v)}; }
inline Lanes sqrt(Lanes a) noexcept { return {_mm512_sqrt_pd(a.v)}; }
inline Lanes min(Lanes a, Lanes b) noexcept { return {_mm512_min_pd(a.v, b.v)}; }
inline Lanes max(Lanes a, Lanes b) noexcept { return {_mm512_max_pd(a.v, b.v)}; }
inline Mask operator<(Lanes a, Lanes b) noexcept { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask operator<=(Lanes a, Lanes b) noexcept { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_LE_OQ)}; }
inline Mask operator>(Lanes a, Lanes b) noexcept { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask operator>=(Lanes a, Lanes b) noexcept { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_GE_OQ)}; }
inline Mask operator==(Lanes a, Lanes b) noexcept { return {_mm512_cmp_pd_mask(a.v, b.v, _CMP_EQ_OQ)}; }
inline Mask operator&(Mask a, Mask b) noexcept { return {static_cast<__mmask8>(a.v & b.v)}; }
inline Mask operator|(Mask a, Mask b) noexcept { return {static_cast<__mmask8>(a.v | b.v)}; }
inline Mask and_not(Mask a, Mask b) noexcept { return {static_cast<__mmask8>(a.v & ~b.v)}; }  // a & ~b
inline unsigned bits(Mask m) noexcept { return static_cast<unsigned>(m.v); }
inline Lanes select(Mask m, Lanes yes, Lanes no) noexcept { return {_mm512_mask_blend_pd(m.v, no.v, yes.v)}; }
#elif defined(HANDPLAN_SIMD_AVX)
inline constexpr int kWidth = 4;
inline constexpr const char* kIsaName = "avx";
struct Lanes {
  __m256d v;
};
struct Mask {
  __m256d v;
};
inline Lanes splat(double x) noexcept { return {_mm256_set1_pd(x)}; }
inline Lanes load(const double* p) noexcept { return {_mm256_loadu_pd(p)}; }
inline void store(double* p, Lanes a) noexcept { _mm256_storeu_pd(p, a.v); }
inline Lanes operator+(Lanes a, Lanes b) noexcept { return {_mm256_add_pd(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) noexcept { return {_mm256_sub_pd(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) noexcept { return {_mm256_mul_pd(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) noexcept { return {_mm256_div_pd(a.v, b.v)}; }
inline Lanes sqrt(Lanes a) noexcept { return {_mm256_sqrt_pd(a.v)}; }
inline Lanes min(Lanes a, Lanes b) noexcept { return {_mm256_min_pd(a.v, b.v)}; }
inline Lanes max(Lanes a, Lanes b) noexcept { return {_mm256_max_pd(a.v, b.v)}; }
inline Mask operator<(Lanes a, Lanes b) noexcept { return {_mm256_cmp_pd(a.v, b.v, _CMP_LT_OQ)}; }
inline Mask operator<=(Lanes a, Lanes b) noexcept { return {_mm256_cmp_pd(a.v, b.v, _CMP_LE_OQ)}; }
inline Mask operator>(Lanes a, Lanes b) noexcept { return {_mm256_cmp_pd(a.v, b.v, _CMP_GT_OQ)}; }
inline Mask operator>=(Lanes a, Lanes b) noexcept { return {_mm256_cmp_pd(a.v, b.v, _CMP_GE_OQ)}; }
inline Mask operator==(Lanes a, Lanes b) noexcept { return {_mm256_cmp_pd(a.v, b.v, _CMP_EQ_OQ)}; }
inline Mask operator&(Mask a, Mask b) noexcept { return {_mm256_and_pd(a.v, b.v)}; }
inline Mask operator|(Mask a, Mask b) noexcept { return {_mm256_or_pd(a.v, b.v)}; }
inline Mask and_not(Mask a, Mask b) noexcept { return {_mm256_andnot_pd(b.v, a.v)}; }  // a & ~b
// Bit i set: lane i's mask is true.
inline unsigned bits(Mask m) noexcept { return static_cast<unsigned>(_mm256_movemask_pd(m.v)); }
inline Lanes select(Mask m, Lanes yes, Lanes no) noexcept { return {_mm256_blendv_pd(no.v, yes.v, m.v)}; }
#elif defined(HANDPLAN_SIMD_SSE2)
inline constexpr int kWidth = 2;
inline constexpr const char* kIsaName = "sse2";
struct Lanes {
  __m128d v;
};
struct Mask {
  __m128d v;
};
inline Lanes splat(double x) noexcept { return {_mm_set1_pd(x)}; }
inline Lanes load(const double* p) noexcept { return {_mm_loadu_pd(p)}; }
inline void store(double* p, Lanes a) noexcept { _mm_storeu_pd(p, a.v); }
inline Lanes operator+(Lanes a, Lanes b) noexcept { return {_mm_add_pd(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) noexcept { return {_mm_sub_pd(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) noexcept { return {_mm_mul_pd(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) noexcept { return {_mm_div_pd(a.v, b.v)}; }
inline Lanes sqrt(Lanes a) noexcept { return {_mm_sqrt_pd(a.v)}; }
inline Lanes min(Lanes a, Lanes b) noexcept { return {_mm_min_pd(a.v, b.v)}; }
inline Lanes max(Lanes a, Lanes b) noexcept { return {_mm_max_pd(a.v, b.v)}; }
inline Mask operator<(Lanes a, Lanes b) noexcept { return {_mm_cmplt_pd(a.v, b.v)}; }
inline Mask operator<=(Lanes a, Lanes b) noexcept { return {_mm_cmple_pd(a.v, b.v)}; }
inline Mask operator>(Lanes a, Lanes b) noexcept { return {_mm_cmpgt_pd(a.v, b.v)}; }
inline Mask operator>=(Lanes a, Lanes b) noexcept { return {_mm_cmpge_pd(a.v, b.v)}; }
inline Mask operator==(Lanes a, Lanes b) noexcept { return {_mm_cmpeq_pd(a.v, b.v)}; }
inline Mask operator&(Mask a, Mask b) noexcept { return {_mm_and_pd(a.v, b.v)}; }
inline Mask operator|(Mask a, Mask b) noexcept { return {_mm_or_pd(a.v, b.v)}; }
inline Mask and_not(Mask a, Mask b) noexcept { return {_mm_andnot_pd(b.v, a.v)}; }
inline unsigned bits(Mask m) noexcept { return static_cast<unsigned>(_mm_movemask_pd(m.v)); }
inline Lanes select(Mask m, Lanes yes, Lanes no) noexcept {
  return {_mm_or_pd(_mm_and_pd(m.v, yes.v), _mm_andnot_pd(m.v, no.v))};
}
#elif defined(HANDPLAN_SIMD_NEON)
inline constexpr int kWidth = 2;
inline constexpr const char* kIsaName = "neon";
struct Lanes {
  float64x2_t v;
};
struct Mask {
  uint64x2_t v;
};
inline Lanes splat(double x) noexcept { return {vdupq_n_f64(x)}; }
inline Lanes load(const double* p) noexcept { return {vld1q_f64(p)}; }
inline void store(double* p, Lanes a) noexcept { vst1q_f64(p, a.v); }
inline Lanes operator+(Lanes a, Lanes b) noexcept { return {vaddq_f64(a.v, b.v)}; }
inline Lanes operator-(Lanes a, Lanes b) noexcept { return {vsubq_f64(a.v, b.v)}; }
inline Lanes operator*(Lanes a, Lanes b) noexcept { return {vmulq_f64(a.v, b.v)}; }
inline Lanes operator/(Lanes a, Lanes b) noexcept { return {vdivq_f64(a.v, b.v)}; }
inline Lanes sqrt(Lanes a) noexcept { return {vsqrtq_f64(a.v)}; }
inline Mask operator<(Lanes a, Lanes b) noexcept { return {vcltq_f64(a.v, b.v)}; }
inline Mask operator<=(Lanes a, Lanes b) noexcept { return {vcleq_f64(a.v, b.v)}; }
inline Mask operator>(Lanes a, Lanes b) noexcept { return {vcgtq_f64(a.v, b.v)}; }
inline Mask operator>=(Lanes a, Lanes b) noexcept { return {vcgeq_f64(a.v, b.v)}; }
inline Mask operator==(Lanes a, Lanes b) noexcept { return {vceqq_f64(a.v, b.v)}; }
inline Mask operator&(Mask a, Mask b) noexcept { return {vandq_u64(a.v, b.v)}; }
inline Mask operator|(Mask a, Mask b) noexcept { return {vorrq_u64(a.v, b.v)}; }
inline Mask and_not(Mask a, Mask b) noexcept { return {vbicq_u64(a.v, b.v)}; }
inline unsigned bits(Mask m) noexcept {
  return static_cast<unsigned>((vgetq_lane_u64(m.v, 0) & 1u) | ((vgetq_lane_u64(m.v, 1) & 1u) << 1));
}
inline Lanes select(Mask m, Lanes yes, Lanes no) noexcept { return {vbslq_f64(m.v, yes.v, no.v)}; }
// The x86 rule, not vminq/vmaxq's (which return NaN for a NaN operand).
inline Lanes min(Lanes a, Lanes b) noexcept { return select(a < b, a, b); }
inline Lanes max(Lanes a, Lanes b) noexcept { return select(a > b, a, b); }
#else
inline constexpr int kWidth = 1;
inline constexpr const char* kIsaName = "scalar";
struct Lanes {
  double v;
};
struct Mask {
  bool v;
};
inline Lanes splat(double x) noexcept { return {x}; }
inline Lanes load(const double* p) noexcept { return {*p}; }
inline void store(double* p, Lanes a) noexcept { *p = a.v; }
inline Lanes operator+(Lanes a, Lanes b) noexcept { return {a.v + b.v}; }
inline Lanes operator-(Lanes a, Lanes b) noexcept { return {a.v - b.v}; }
inline Lanes operator*(Lanes a, Lanes b) noexcept { return {a.v * b.v}; }
inline Lanes operator/(Lanes a, Lanes b) noexcept { return {a.v / b.v}; }
inline Lanes sqrt(Lanes a) noexcept { return {std::sqrt(a.v)}; }
inline Lanes min(Lanes a, Lanes b) noexcept { return {a.v < b.v ? a.v : b.v}; }
inline Lanes max(Lanes a, Lanes b) noexcept { return {a.v > b.v ? a.v : b.v}; }
inline Mask operator<(Lanes a, Lanes b) noexcept { return {a.v < b.v}; }
inline Mask operator<=(Lanes a, Lanes b) noexcept { return {a.v <= b.v}; }
inline Mask operator>(Lanes a, Lanes b) noexcept { return {a.v > b.v}; }
inline Mask operator>=(Lanes a, Lanes b) noexcept { return {a.v >= b.v}; }
inline Mask operator==(Lanes a, Lanes b) noexcept { return {a.v == b.v}; }
inline Mask operator&(Mask a, Mask b) noexcept { return {a.v && b.v}; }
inline Mask operator|(Mask a, Mask b) noexcept { return {a.v || b.v}; }
inline Mask and_not(Mask a, Mask b) noexcept { return {a.v && !b.v}; }
inline unsigned bits(Mask m) noexcept { return m.v ? 1u : 0u; }
inline Lanes select(Mask m, Lanes yes, Lanes no) noexcept { return m.v ? yes : no; }
#endif

inline constexpr unsigned kAllLanes = (1u << kWidth) - 1u;

inline Lanes abs(Lanes a) noexcept { return max(a, splat(0.0) - a); }
inline bool any(Mask m) noexcept { return bits(m) != 0u; }
inline bool all(Mask m) noexcept { return bits(m) == kAllLanes; }

// The nearest integer (ties to even) of each lane, for |x| < 2^51: the
// classic add-and-subtract of 1.5 * 2^52, exact in IEEE double arithmetic.
inline Lanes round_nearest(Lanes x) noexcept {
  const Lanes magic = splat(6755399441055744.0);
  return (x + magic) - magic;
}

// sin and cos of every lane, for |x| <= 1e6 (joint angles: a few radians).
// The argument is reduced by the nearest multiple k of pi/2 in three exact
// parts (Cody and Waite), then the Taylor series of sin and cos to degree 17
// and 18 on |r| <= pi/4 (their truncation error is below 1e-19 there), and
// the quadrant k mod 4 picks the signs. Within 2 ulp of the exact values;
// the same bits on every ISA (docs/COLLISION.md, "Batched checks").
void sincos(Lanes x, Lanes& s, Lanes& c) noexcept;

// The same for one double (computed in lane 0: bit for bit the lane-wise result).
void sincos_scalar(double x, double& s, double& c) noexcept;

}  // namespace handplan::simd
