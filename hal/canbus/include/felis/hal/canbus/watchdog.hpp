// SPDX-License-Identifier: MIT
// A deadline that must be fed: a servo that stops replying or a silent IMU trips it. Pure
// logic on caller-supplied microsecond times (wrapping uint32_t, compared by difference), so
// it is testable without a bus and costs no 64-bit arithmetic on a Cortex-M3.
#ifndef FELIS_HAL_CANBUS_WATCHDOG_HPP_
#define FELIS_HAL_CANBUS_WATCHDOG_HPP_

#include <cstdint>

namespace felis::hal::canbus {

class Watchdog {
 public:
  explicit Watchdog(uint32_t timeout_us = 0) : timeout_us_(timeout_us) {}
  // Arms the watchdog at now_us as if it had just been fed (start of a run).
  void Start(uint32_t now_us) { Feed(now_us); }
  void Feed(uint32_t now_us) {
    last_us_ = now_us;
    started_ = true;
  }
  // True once more than timeout_us passed since the last feed (never before Start/Feed).
  bool Expired(uint32_t now_us) const { return started_ && now_us - last_us_ > timeout_us_; }
  uint32_t last_us() const { return last_us_; }
  uint32_t timeout_us() const { return timeout_us_; }

 private:
  uint32_t timeout_us_;
  uint32_t last_us_ = 0;
  bool started_ = false;
};

}  // namespace felis::hal::canbus

#endif  // FELIS_HAL_CANBUS_WATCHDOG_HPP_
