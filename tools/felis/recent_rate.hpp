// SPDX-License-Identifier: MIT
// Items per second over the recent past, for a progress line's rate and time left. Each
// interval's items and seconds decay by exp(-dt / time constant): a steady rate is reported
// exactly, a run far younger than the time constant gets its mean since the start, and after a
// change of load (a CI job starting beside a 40-minute run) the rate follows within a few time
// constants instead of the whole run's mean.
#pragma once

#include <cmath>

namespace felis::tools {

class RecentRate {
 public:
  explicit RecentRate(double time_constant_s) : time_constant_s_(time_constant_s) {}

  // `items` finished in the `dt_s` seconds since the previous call (items may be 0).
  void Add(double dt_s, double items) {
    const double keep = std::exp(-dt_s / time_constant_s_);
    items_ = items_ * keep + items;
    seconds_ = seconds_ * keep + dt_s;
  }

  // 0 before any time has passed.
  double PerSecond() const { return seconds_ > 0.0 ? items_ / seconds_ : 0.0; }

 private:
  double time_constant_s_;
  double items_ = 0.0;
  double seconds_ = 0.0;
};

}  // namespace felis::tools
