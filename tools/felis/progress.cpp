// SPDX-License-Identifier: MIT
#include "progress.hpp"

#include <unistd.h>

#include <cstdio>
#include <string>

namespace felis::tools {
namespace {

// "12.5/s", or for work slower than one item a second (a bound search, a rollout drop) the
// seconds each item takes: "33 s each" says more than "0.0/s".
std::string RateText(double per_s) {
  char text[32];
  if (per_s >= 1.0 || per_s <= 0.0) {
    std::snprintf(text, sizeof text, "%.1f/s", per_s);
  } else {
    std::snprintf(text, sizeof text, "%.0f s each", 1.0 / per_s);
  }
  return text;
}

// "45 s", "23 min", "2.5 h": the time left, in a unit a reader takes in at a glance.
std::string DurationText(double s) {
  char text[32];
  if (s < 120.0) {
    std::snprintf(text, sizeof text, "%.0f s", s);
  } else if (s < 7200.0) {
    std::snprintf(text, sizeof text, "%.0f min", s / 60.0);
  } else {
    std::snprintf(text, sizeof text, "%.1f h", s / 3600.0);
  }
  return text;
}

}  // namespace

Progress::Progress(std::string what, long total, long done)
    : what_(std::move(what)),
      total_(total),
      last_done_(done),
      tty_(::isatty(STDERR_FILENO) != 0),
      last_update_(std::chrono::steady_clock::now()),
      last_line_(last_update_) {}

void Progress::Update(long done, const std::string& detail) {
  const auto now = std::chrono::steady_clock::now();
  rate_.Add(std::chrono::duration<double>(now - last_update_).count(),
            static_cast<double>(done - last_done_));
  last_update_ = now;
  last_done_ = done;
  const double rate = rate_.PerSecond();
  const double left = rate > 0 ? static_cast<double>(total_ - done) / rate : 0.0;
  const int pct = total_ > 0 ? static_cast<int>(100 * done / total_) : 100;
  const std::string sep_detail = detail.empty() ? "" : " " + detail + ",";
  if (tty_) {
    const int width = 30, fill = width * pct / 100;
    std::fprintf(stderr, "\r%s [%.*s%*s] %3d%% %ld/%ld %s,%s %s left  ", what_.c_str(), fill,
                 "##############################", width - fill, "", pct, done, total_,
                 RateText(rate).c_str(), sep_detail.c_str(), DurationText(left).c_str());
    std::fflush(stderr);
    return;
  }
  const bool step = last_reported_ < 0 || (done - last_reported_) * 20 >= total_ ||
                    std::chrono::duration<double>(now - last_line_).count() > 10.0;
  if (!step && done < total_) {
    return;
  }
  std::fprintf(stderr, "%s: %ld/%ld (%d%%), %s,%s %s left\n", what_.c_str(), done, total_, pct,
               RateText(rate).c_str(), sep_detail.c_str(), DurationText(left).c_str());
  last_reported_ = done;
  last_line_ = now;
}

void Progress::Finish() {
  if (tty_) {
    std::fprintf(stderr, "\n");
  }
}

}  // namespace felis::tools
