// SPDX-License-Identifier: MIT
#include "plant_slcan.hpp"

#include <errno.h>
#include <poll.h>
#include <time.h>
#include <unistd.h>

#include <cstring>
#include <stdexcept>

#include "felis/hal/socketcan/can_socket.hpp"

namespace felis::tools {
namespace {

namespace sc = hal::socketcan;

// Waits for `events` on fd for up to timeout_ns; true when ready (or in error: the next read
// or write tells which).
bool PollFor(int fd, short events, int64_t timeout_ns) {
  pollfd p{fd, events, 0};
  const timespec ts{static_cast<time_t>(timeout_ns / 1000000000),
                    static_cast<long>(timeout_ns % 1000000000)};
  for (;;) {
    const int r = ppoll(&p, 1, &ts, nullptr);
    if (r >= 0) return r > 0;
    if (errno != EINTR)
      throw std::runtime_error(std::string("slcan link: poll: ") + strerror(errno));
  }
}

constexpr int64_t kSendStallNs = 2000000000;  // a peer that reads nothing for 2 s is gone

}  // namespace

SlcanStreamLink::SlcanStreamLink(int fd, std::string name) : fd_(fd), name_(std::move(name)) {}

SlcanStreamLink::~SlcanStreamLink() {
  if (fd_ >= 0) close(fd_);
}

bool SlcanStreamLink::Send(const can::Frame& f) {
  char line[hal::canbus::slcan::kMaxLineBytes];
  const size_t n = hal::canbus::slcan::EncodeLine(f, line, sizeof line);
  if (n == 0) return false;
  for (size_t done = 0; done < n;) {
    const ssize_t w = write(fd_, line + done, n - done);
    if (w > 0) {
      done += static_cast<size_t>(w);
      continue;
    }
    if (w < 0 && errno == EINTR) continue;
    if (w < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
      if (!PollFor(fd_, POLLOUT, kSendStallNs))
        throw std::runtime_error("slcan link: the controller has read nothing for 2 s");
      continue;
    }
    throw std::runtime_error(std::string("slcan link: the controller's end is closed (") +
                             (w < 0 ? strerror(errno) : "write returned 0") + ")");
  }
  bytes_sent_ += n;
  return true;
}

bool SlcanStreamLink::Receive(can::Frame* f, int64_t* rx_realtime_ns, int64_t timeout_ns) {
  const int64_t end_ns = sc::MonotonicNs() + timeout_ns;
  for (;;) {
    while (in_pos_ < in_len_) {
      if (lines_.Push(in_[in_pos_++], f)) {
        *rx_realtime_ns = sc::RealtimeNs();
        return true;
      }
    }
    const int64_t left_ns = end_ns - sc::MonotonicNs();
    if (timeout_ns > 0 && left_ns <= 0) return false;
    if (!PollFor(fd_, POLLIN, left_ns > 0 ? left_ns : 0)) return false;
    const ssize_t r = read(fd_, in_, sizeof in_);
    if (r > 0) {
      in_pos_ = 0;
      in_len_ = static_cast<size_t>(r);
      bytes_received_ += in_len_;
      continue;
    }
    if (r < 0 && (errno == EINTR || errno == EAGAIN || errno == EWOULDBLOCK)) continue;
    throw std::runtime_error(std::string("slcan link: the controller's end is closed") +
                             (r < 0 ? std::string(" (") + strerror(errno) + ")" : ""));
  }
}

void SlcanStreamLink::Report(nlohmann::json* report) const {
  const hal::canbus::slcan::LineCounters& c = lines_.counters();
  (*report)["slcan"] = {{"bytes_sent", bytes_sent_},
                        {"bytes_received", bytes_received_},
                        {"lines_malformed", c.malformed},
                        {"lines_overlong", c.overlong},
                        {"lines_ignored", c.ignored}};
}

}  // namespace felis::tools
