// The simulated clock the SIL tests drive: time advances only when the test
// says so, one control period at a time, so runs are repeatable and never sleep.
#pragma once

#include <cstdint>

namespace handplan::sim {

class SimClock {
 public:
  explicit SimClock(std::int64_t period_ns = 1'000'000) noexcept : period_ns_(period_ns) {}
  void advance() noexcept { ++cycles_; }
  std::int64_t cycles() const noexcept { return cycles_; }
  std::int64_t now_ns() const noexcept { return cycles_ * period_ns_; }
  std::int64_t period_ns() const noexcept { return period_ns_; }

 private:
  std::int64_t period_ns_;
  std::int64_t cycles_ = 0;
};

}  // namespace handplan::sim
