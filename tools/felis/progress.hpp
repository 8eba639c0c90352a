// SPDX-License-Identifier: MIT
// Progress of long work on stderr: a redrawn bar on a terminal, a plain line every ~5 % (or
// 10 s) otherwise, so logs stay readable. Rate and time left follow the last few minutes.
#pragma once

#include <chrono>
#include <string>

#include "recent_rate.hpp"

namespace felis::tools {

class Progress {
 public:
  Progress(std::string what, long total, long done = 0);
  void Update(long done, const std::string& detail = "");
  void Finish();

 private:
  // Long enough to hold several items of the slowest work (a bound search: ~30-60 s each).
  static constexpr double kRateTimeConstantS = 300.0;

  std::string what_;
  long total_, last_done_, last_reported_ = -1;
  bool tty_;
  RecentRate rate_{kRateTimeConstantS};
  std::chrono::steady_clock::time_point last_update_, last_line_;
};

}  // namespace felis::tools
