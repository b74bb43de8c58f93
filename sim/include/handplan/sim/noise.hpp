// Seeded sensor noise for the SIL mock. sim/ may depend on hal/ and geometry/
// only (docs/ARCHITECTURE.md), so it cannot use the planner's handplan::Rng: this is a
// separate, smaller generator (splitmix64, Steele/Lea/Flood) with normal
// deviates by the Box-Muller transform. Same seed, same sequence, bit for bit
// on one platform (libm's log/cos/sin differ between platforms).
#pragma once

#include <cmath>
#include <cstdint>

namespace handplan::sim {

class NoiseSource {
 public:
  explicit NoiseSource(std::uint64_t seed = 1) noexcept { reseed(seed); }

  void reseed(std::uint64_t seed) noexcept {
    state_ = seed;
    has_spare_ = false;
  }
  std::uint64_t next_u64() noexcept {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  // Uniform in (0, 1]: never 0, so log() below is finite.
  double uniform_open() noexcept { return (static_cast<double>(next_u64() >> 11) + 1.0) * 0x1.0p-53; }
  // Standard normal deviate.
  double normal() noexcept {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double r = std::sqrt(-2.0 * std::log(uniform_open()));
    const double phi = 2.0 * M_PI * uniform_open();
    spare_ = r * std::sin(phi);
    has_spare_ = true;
    return r * std::cos(phi);
  }
  // Normal with standard deviation sigma (0 when sigma <= 0, drawing nothing).
  double normal(double sigma) noexcept { return sigma > 0.0 ? sigma * normal() : 0.0; }

 private:
  std::uint64_t state_ = 0;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace handplan::sim
