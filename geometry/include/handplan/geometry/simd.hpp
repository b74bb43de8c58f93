// A few lanes of doubles at a time: the one SIMD layer of the core.
//
// `Lanes` holds kWidth doubles: 4 with AVX (AVX2 builds: HANDPLAN_HOST_ISA),
// 2 with SSE2 (every x86-64) and NEON (aarch64), 1 elsewhere (armhf, the
// Cortex-M7: plain doubles). Every operation is one IEEE-754 operation per
// lane (add, sub, mul, div, sqrt, compare, min, max, select), with no fused
// multiply-add (the build sets -ffp-contract=off), so a computation written
// with these gives the same bits in every lane and on every ISA: the batched
// checker's verdicts do not depend on the width. min/max follow the x86 rule (the second operand when the
// first compare is false, NaN included) on every target.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstring>

#if defined(__AVX__)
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

#if defined(HANDPLAN_SIMD_AVX)
inline constexpr int kWidth = 4;
inline constexpr const char* kIsaName = "avx";
#elif defined(HANDPLAN_SIMD_SSE2)
inline constexpr int kWidth = 2;
inline constexpr const char* kIsaName = "sse2";
#elif defined(HANDPLAN_SIMD_NEON)
inline constexpr int kWidth = 2;
inline constexpr const char* kIsaName = "neon";
#else
inline constexpr int kWidth = 1;
inline constexpr const char* kIsaName = "scalar";
#endif

// GCC's and Clang's vector types: the arithmetic, compare and select below
// are written once for every width, and the compiler emits the ISA's
// instructions for them (one width-1 vector is a plain double). A compare
// gives a lane of all ones (true) or zeros (false).
using DoubleVector = double __attribute__((vector_size(8 * kWidth)));
using MaskVector = std::int64_t __attribute__((vector_size(8 * kWidth)));

struct Lanes {
  DoubleVector v;
};
struct Mask {
  MaskVector v;
};

inline Lanes splat(double x) noexcept {
  Lanes a;
  for (int i = 0; i < kWidth; ++i) a.v[i] = x;
  return a;
}
inline Lanes load(const double* p) noexcept {
  Lanes a;
  std::memcpy(&a.v, p, sizeof a.v);
  return a;
}
inline void store(double* p, Lanes a) noexcept { std::memcpy(p, &a.v, sizeof a.v); }
inline Lanes operator+(Lanes a, Lanes b) noexcept { return {a.v + b.v}; }
inline Lanes operator-(Lanes a, Lanes b) noexcept { return {a.v - b.v}; }
inline Lanes operator*(Lanes a, Lanes b) noexcept { return {a.v * b.v}; }
inline Lanes operator/(Lanes a, Lanes b) noexcept { return {a.v / b.v}; }
inline Mask operator<(Lanes a, Lanes b) noexcept { return {a.v < b.v}; }
inline Mask operator<=(Lanes a, Lanes b) noexcept { return {a.v <= b.v}; }
inline Mask operator>(Lanes a, Lanes b) noexcept { return {a.v > b.v}; }
inline Mask operator>=(Lanes a, Lanes b) noexcept { return {a.v >= b.v}; }
inline Mask operator==(Lanes a, Lanes b) noexcept { return {a.v == b.v}; }
inline Mask operator&(Mask a, Mask b) noexcept { return {a.v & b.v}; }
inline Mask operator|(Mask a, Mask b) noexcept { return {a.v | b.v}; }
inline Mask and_not(Mask a, Mask b) noexcept { return {a.v & ~b.v}; }  // a & ~b
inline Lanes select(Mask m, Lanes yes, Lanes no) noexcept { return {m.v ? yes.v : no.v}; }
// The x86 rule on every target: the second operand when the compare is false.
inline Lanes min(Lanes a, Lanes b) noexcept { return select(a < b, a, b); }
inline Lanes max(Lanes a, Lanes b) noexcept { return select(a > b, a, b); }

// What the vector types do not spell: the square root and the lane bits.
#if defined(HANDPLAN_SIMD_AVX)
inline Lanes sqrt(Lanes a) noexcept { return {_mm256_sqrt_pd(a.v)}; }
inline unsigned bits(Mask m) noexcept { return static_cast<unsigned>(_mm256_movemask_pd(__m256d(m.v))); }
#elif defined(HANDPLAN_SIMD_SSE2)
inline Lanes sqrt(Lanes a) noexcept { return {_mm_sqrt_pd(a.v)}; }
inline unsigned bits(Mask m) noexcept { return static_cast<unsigned>(_mm_movemask_pd(__m128d(m.v))); }
#elif defined(HANDPLAN_SIMD_NEON)
inline Lanes sqrt(Lanes a) noexcept { return {DoubleVector(vsqrtq_f64(float64x2_t(a.v)))}; }
inline unsigned bits(Mask m) noexcept {
  return static_cast<unsigned>((m.v[0] & 1) | ((m.v[1] & 1) << 1));
}
#else
inline Lanes sqrt(Lanes a) noexcept {
  a.v[0] = std::sqrt(a.v[0]);
  return a;
}
inline unsigned bits(Mask m) noexcept { return static_cast<unsigned>(m.v[0] & 1); }
#endif

// Bit i of bits(m) is set when lane i of m is true.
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
