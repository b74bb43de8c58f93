// The seeded random generator the planners draw from. The caller owns it, so
// the same seed and input give the same path, bit for bit, on one platform.
// xoshiro256** (Blackman & Vigna), seeded through splitmix64.
#pragma once

#include <cstdint>

namespace handplan {

class Rng {
 public:
  explicit Rng(std::uint64_t seed = 1) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept;
  std::uint64_t next_u64() noexcept;
  // Uniform in [0, 1) with 53 random bits.
  double uniform() noexcept { return static_cast<double>(next_u64() >> 11) * 0x1.0p-53; }
  // Uniform in [lo, hi).
  double uniform(double lo, double hi) noexcept { return lo + (hi - lo) * uniform(); }
  // Uniform integer in [0, n), n > 0 (Lemire's nearly divisionless method).
  std::uint32_t below(std::uint32_t n) noexcept;

 private:
  std::uint64_t s_[4]{};
};

}  // namespace handplan
