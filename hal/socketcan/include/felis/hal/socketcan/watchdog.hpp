// SPDX-License-Identifier: MIT
// A deadline that must be fed: a servo that stops replying or a silent IMU trips it. Pure
// logic on caller-supplied times (ns, monotonic) so it is testable without a bus.
#pragma once

#include <cstdint>

namespace felis::hal::socketcan {

class Watchdog {
 public:
  explicit Watchdog(int64_t timeout_ns = 0) : timeout_ns_(timeout_ns) {}
  // Arms the watchdog at `now_ns` as if it had just been fed (start of a run).
  void Start(int64_t now_ns) {
    last_ns_ = now_ns;
    started_ = true;
  }
  void Feed(int64_t now_ns) {
    last_ns_ = now_ns;
    started_ = true;
  }
  // True once more than timeout_ns passed since the last feed (never before Start/Feed).
  bool Expired(int64_t now_ns) const { return started_ && now_ns - last_ns_ > timeout_ns_; }
  int64_t last_ns() const { return last_ns_; }
  int64_t timeout_ns() const { return timeout_ns_; }

 private:
  int64_t timeout_ns_;
  int64_t last_ns_ = 0;
  bool started_ = false;
};

}  // namespace felis::hal::socketcan
