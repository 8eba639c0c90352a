// SPDX-License-Identifier: MIT
// Progress of long work on stderr: a redrawn bar on a terminal, a plain line every ~5 % (or
// 10 s) otherwise, so logs stay readable.
#pragma once

#include <chrono>
#include <string>

namespace felis::tools {

class Progress {
 public:
  Progress(std::string what, long total, long done = 0);
  void Update(long done, const std::string& detail = "");
  void Finish();

 private:
  std::string what_;
  long total_, start_done_, last_reported_ = -1;
  bool tty_;
  std::chrono::steady_clock::time_point start_, last_line_;
};

}  // namespace felis::tools
