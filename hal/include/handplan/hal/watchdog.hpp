// Heartbeat watching, both ways: a device watches the controller's command
// heartbeat (the counter in every ArmCommand / HandCommand), the controller
// watches the device's (DeviceStatus::heartbeat). A counter that has not
// changed for `timeout` consecutive updates has expired.
#pragma once

#include <cstdint>

namespace handplan::hal {

class HeartbeatMonitor {
 public:
  explicit HeartbeatMonitor(int timeout_cycles = 10) noexcept : timeout_(timeout_cycles) {}

  void set_timeout(int timeout_cycles) noexcept { timeout_ = timeout_cycles; }
  int timeout() const noexcept { return timeout_; }
  // Start watching afresh from `counter`.
  void reset(std::uint32_t counter) noexcept {
    last_ = counter;
    stale_ = 0;
  }
  // Once per cycle with the latest counter seen (or, when nothing arrived this
  // cycle, with the previous one). True while the heartbeat is alive.
  bool update(std::uint32_t counter) noexcept {
    if (counter != last_) {
      last_ = counter;
      stale_ = 0;
    } else if (stale_ < timeout_) {
      ++stale_;
    }
    return !expired();
  }
  // A cycle in which no counter arrived at all.
  bool miss() noexcept {
    if (stale_ < timeout_) ++stale_;
    return !expired();
  }
  bool expired() const noexcept { return stale_ >= timeout_; }
  int stale_cycles() const noexcept { return stale_; }
  std::uint32_t last() const noexcept { return last_; }

 private:
  int timeout_;
  int stale_ = 0;
  std::uint32_t last_ = 0;
};

}  // namespace handplan::hal
