// The libm probe: the math functions the planner's checks call on the target
// (std::sin and std::cos in forward kinematics, std::pow in the arm
// resampling), on a seeded stream of inputs that host and target generate
// alike, printed as exact bit patterns; tools/cross/libm_diff.cpp recomputes
// them with the host's libm and counts the differences. It tells whether the
// image and the host can plan the same path bit for bit.
#pragma once

#include <cstdint>

namespace handplan::board {

inline constexpr int kLibmProbeCount = 20000;

// The i-th probe inputs: an angle in [-pi, pi) and u in [0, 1) (from one
// xorshift64* stream, seed 1; integer arithmetic, identical everywhere).
struct LibmProbeInput {
  double angle;
  double u;
};
class LibmProbeStream {
 public:
  LibmProbeInput next() noexcept {
    LibmProbeInput in;
    in.angle = -3.141592653589793 + 6.283185307179586 * unit();
    in.u = unit();
    return in;
  }

 private:
  double unit() noexcept {
    state_ ^= state_ >> 12;
    state_ ^= state_ << 25;
    state_ ^= state_ >> 27;
    const std::uint64_t r = state_ * 0x2545F4914F6CDD1DULL;
    return static_cast<double>(r >> 11) * (1.0 / 9007199254740992.0);
  }
  std::uint64_t state_ = 1;
};

}  // namespace handplan::board
