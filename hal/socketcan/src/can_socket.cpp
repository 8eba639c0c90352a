// SPDX-License-Identifier: MIT
#include "felis/hal/socketcan/can_socket.hpp"

#include <linux/can.h>
#include <linux/can/error.h>
#include <linux/can/raw.h>
#include <net/if.h>
#include <poll.h>
#include <sys/ioctl.h>
#include <sys/socket.h>
#include <sys/uio.h>
#include <time.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace felis::hal::socketcan {
namespace {

constexpr int64_t kRecoverIntervalNs = 20'000'000;

int64_t ClockNs(clockid_t id) {
  timespec ts{};
  clock_gettime(id, &ts);
  return int64_t{ts.tv_sec} * 1'000'000'000 + ts.tv_nsec;
}

bool IsDownErrno(int err) {
  return err == ENETDOWN || err == ENODEV || err == ENXIO;
}

}  // namespace

int64_t MonotonicNs() {
  return ClockNs(CLOCK_MONOTONIC);
}
int64_t RealtimeNs() {
  return ClockNs(CLOCK_REALTIME);
}

CanSocket::~CanSocket() {
  Close();
}

void CanSocket::Close() {
  if (fd_ >= 0) {
    close(fd_);
  }
  fd_ = -1;
}

void CanSocket::Adopt(int fd, const std::string& iface) {
  Close();
  fd_ = fd;
  iface_ = iface;
  down_ = false;
  error_.clear();
}

bool CanSocket::Open(const std::string& iface, const std::vector<Filter>& filters) {
  iface_ = iface;
  filters_ = filters;
  down_ = false;
  const bool ok = OpenSocket();
  if (!ok && fd_ < 0) {
    down_ = true;
  }
  return ok;
}

bool CanSocket::OpenSocket() {
  Close();
  const int fd = socket(PF_CAN, SOCK_RAW | SOCK_NONBLOCK | SOCK_CLOEXEC, CAN_RAW);
  if (fd < 0) {
    error_ = std::string("socket(PF_CAN): ") + std::strerror(errno);
    return false;
  }
  ifreq ifr{};
  std::strncpy(ifr.ifr_name, iface_.c_str(), IFNAMSIZ - 1);
  if (ioctl(fd, SIOCGIFINDEX, &ifr) < 0) {
    error_ = iface_ + ": " + std::strerror(errno);
    close(fd);
    return false;
  }
  std::vector<can_filter> kf;
  for (const Filter& f : filters_) {
    // CAN_EFF_FLAG in the mask: extended frames never match a standard-ID filter.
    kf.push_back(
        can_filter{f.id & CAN_SFF_MASK, (f.mask & CAN_SFF_MASK) | CAN_EFF_FLAG | CAN_RTR_FLAG});
  }
  if (!kf.empty()) {
    setsockopt(fd, SOL_CAN_RAW, CAN_RAW_FILTER, kf.data(),
               static_cast<socklen_t>(kf.size() * sizeof(can_filter)));
  }
  const can_err_mask_t err_mask = CAN_ERR_MASK;
  setsockopt(fd, SOL_CAN_RAW, CAN_RAW_ERR_FILTER, &err_mask, sizeof err_mask);
  const int one = 1;
  setsockopt(fd, SOL_SOCKET, SO_TIMESTAMPNS, &one, sizeof one);
  setsockopt(fd, SOL_SOCKET, SO_RXQ_OVFL, &one, sizeof one);
  sockaddr_can addr{};
  addr.can_family = AF_CAN;
  addr.can_ifindex = ifr.ifr_ifindex;
  if (bind(fd, reinterpret_cast<sockaddr*>(&addr), sizeof addr) < 0) {
    error_ = std::string("bind: ") + std::strerror(errno);
    close(fd);
    return false;
  }
  // A socket bound to an interface that is administratively down reports it on first use.
  ioctl(fd, SIOCGIFFLAGS, &ifr);
  fd_ = fd;
  down_ = (ifr.ifr_flags & IFF_UP) == 0;
  error_.clear();
  return true;
}

void CanSocket::MarkDown(int err) {
  if (!down_) {
    ++stats_.down_events;
  }
  down_ = true;
  error_ = iface_ + ": " + std::strerror(err);
  last_recover_ns_ = MonotonicNs();
}

bool CanSocket::Recover() {
  last_recover_ns_ = MonotonicNs();
  if (fd_ >= 0) {
    ifreq ifr{};
    std::strncpy(ifr.ifr_name, iface_.c_str(), IFNAMSIZ - 1);
    if (ioctl(fd_, SIOCGIFFLAGS, &ifr) < 0 || (ifr.ifr_flags & IFF_UP) == 0) {
      return false;
    }
  }
  // Interface up (or unknown): re-open so a deleted and re-created interface is re-bound
  // and the pending socket error (ENETDOWN) is cleared.
  if (!OpenSocket() || down_) {
    down_ = true;
    return false;
  }
  ++stats_.recoveries;
  return true;
}

SendResult CanSocket::Send(const can::Frame& frame, int retry_budget_us) {
  if (down_ && !Recover()) {
    return SendResult::kDown;
  }
  can_frame cf{};
  cf.can_id = frame.id & CAN_SFF_MASK;
  cf.can_dlc = frame.dlc > can::kMaxDlc ? can::kMaxDlc : frame.dlc;
  std::memcpy(cf.data, frame.data, cf.can_dlc);
  const int64_t deadline = MonotonicNs() + int64_t{retry_budget_us} * 1000;
  for (;;) {
    const ssize_t n = write(fd_, &cf, sizeof cf);
    if (n == static_cast<ssize_t>(sizeof cf)) {
      ++stats_.tx_frames;
      return SendResult::kOk;
    }
    const int err = n < 0 ? errno : EIO;
    if (IsDownErrno(err)) {
      MarkDown(err);
      return SendResult::kDown;
    }
    const int64_t now = MonotonicNs();
    if ((err != ENOBUFS && err != EAGAIN && err != EINTR) || now >= deadline) {
      ++stats_.tx_dropped;
      return SendResult::kDropped;
    }
    if (err != EINTR) {
      ++stats_.enobufs_retries;
    }
    // ENOBUFS does not wake POLLOUT reliably on CAN (the queue is the device's), so sleep a
    // short, bounded slice instead of polling.
    pollfd p{fd_, POLLOUT, 0};
    poll(&p, 1, 0);
    usleep(100);
  }
}

RecvResult CanSocket::Receive(can::Frame* frame, int64_t* timestamp_ns, int timeout_ms,
                              uint32_t* error_class) {
  if (down_) {
    if (MonotonicNs() - last_recover_ns_ < kRecoverIntervalNs || !Recover()) {
      if (timeout_ms > 0) {
        usleep(static_cast<useconds_t>(timeout_ms < 20 ? timeout_ms : 20) * 1000U);
      }
      return RecvResult::kDown;
    }
  }
  pollfd p{fd_, POLLIN, 0};
  const int pr = poll(&p, 1, timeout_ms);
  if (pr <= 0) {
    return RecvResult::kNone;
  }
  can_frame cf{};
  iovec iov{&cf, sizeof cf};
  alignas(cmsghdr) char ctrl[CMSG_SPACE(sizeof(timespec)) + CMSG_SPACE(sizeof(uint32_t))];
  msghdr msg{};
  msg.msg_iov = &iov;
  msg.msg_iovlen = 1;
  msg.msg_control = ctrl;
  msg.msg_controllen = sizeof ctrl;
  const ssize_t n = recvmsg(fd_, &msg, 0);
  if (n < 0) {
    if (IsDownErrno(errno)) {
      MarkDown(errno);
      return RecvResult::kDown;
    }
    return RecvResult::kNone;
  }
  if (n != static_cast<ssize_t>(sizeof cf)) {
    return RecvResult::kNone;
  }
  int64_t ts = 0;
  for (cmsghdr* c = CMSG_FIRSTHDR(&msg); c != nullptr; c = CMSG_NXTHDR(&msg, c)) {
    if (c->cmsg_level != SOL_SOCKET) {
      continue;
    }
    if (c->cmsg_type == SO_TIMESTAMPNS) {
      timespec t{};
      std::memcpy(&t, CMSG_DATA(c), sizeof t);
      ts = int64_t{t.tv_sec} * 1'000'000'000 + t.tv_nsec;
    } else if (c->cmsg_type == SO_RXQ_OVFL) {
      uint32_t drops = 0;
      std::memcpy(&drops, CMSG_DATA(c), sizeof drops);
      stats_.rx_overflows = drops;  // cumulative count kept by the kernel
    }
  }
  if (timestamp_ns != nullptr) {
    *timestamp_ns = ts != 0 ? ts : RealtimeNs();
  }
  frame->id = cf.can_id & (cf.can_id & CAN_EFF_FLAG ? CAN_EFF_MASK : CAN_SFF_MASK);
  frame->dlc = cf.can_dlc > can::kMaxDlc ? can::kMaxDlc : cf.can_dlc;
  std::memcpy(frame->data, cf.data, sizeof cf.data);
  if (cf.can_id & CAN_ERR_FLAG) {
    ++stats_.rx_error_frames;
    if (error_class != nullptr) {
      *error_class = cf.can_id & CAN_ERR_MASK;
    }
    if (cf.can_id & CAN_ERR_BUSOFF) {
      MarkDown(ENETDOWN);
    }
    return RecvResult::kErrorFrame;
  }
  ++stats_.rx_frames;
  return RecvResult::kFrame;
}

}  // namespace felis::hal::socketcan
