// SPDX-License-Identifier: MIT
#include "progress.hpp"

#include <unistd.h>

#include <cstdio>

namespace felis::tools {

Progress::Progress(std::string what, long total, long done)
    : what_(std::move(what)),
      total_(total),
      start_done_(done),
      tty_(::isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_line_(start_) {}

void Progress::Update(long done, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double rate = elapsed > 0 ? static_cast<double>(done - start_done_) / elapsed : 0.0;
  const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  const int pct = total_ > 0 ? static_cast<int>(100 * done / total_) : 100;
  const std::string sep_detail = detail.empty() ? "" : " " + detail + ",";
  if (tty_) {
    const int width = 30, fill = width * pct / 100;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %ld/%ld %.1f/s,%s %.0f s left  ", what_.c_str(),
                 fill, "##############################", width - fill, "", pct, done, total_, rate,
                 sep_detail.c_str(), left);
    std::fflush(stderr);
    return;
  }
  const bool step = last_reported_ < 0 || (done - last_reported_) * 20 >= total_ ||
                    std::chrono::duration<double>(now - last_line_).count() > 10.0;
  if (!step && done < total_) return;
  std::fprintf(stderr, "%s: %ld/%ld (%d%%), %.1f/s,%s %.0f s left\n", what_.c_str(), done, total_,
               pct, rate, sep_detail.c_str(), left);
  last_reported_ = done;
  last_line_ = now;
}

void Progress::Finish() {
  if (tty_) std::fprintf(stderr, "\n");
}

}  // namespace felis::tools
