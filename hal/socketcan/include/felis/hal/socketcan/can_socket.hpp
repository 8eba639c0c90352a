// SPDX-License-Identifier: MIT
// A Linux CAN_RAW socket on one interface (can0, vcan0), with what a controller on a real bus
// needs: ID filters, kernel receive timestamps, error frames, bounded retry on ENOBUFS (full
// TX queue) and recovery from an interface that goes down or disappears (the socket is
// re-opened and re-bound once the interface is up again). Non-blocking; no exceptions.
// Not thread-safe: one owner thread.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "felis/can/frame.hpp"

namespace felis::hal::socketcan {

struct Filter {
  uint32_t id = 0;
  uint32_t mask = 0x7FF;  // standard-ID mask; the filter also rejects extended frames
};

enum class SendResult : uint8_t { kOk, kDropped, kDown };
enum class RecvResult : uint8_t { kFrame, kErrorFrame, kNone, kDown };

// Counters for telemetry and the HIL report.
struct SocketStats {
  uint64_t tx_frames = 0;
  uint64_t rx_frames = 0;
  uint64_t rx_error_frames = 0;  // CAN error frames from the controller (bus-off, ...)
  uint64_t enobufs_retries = 0;  // writes retried after ENOBUFS
  uint64_t tx_dropped = 0;       // frames given up after the retry budget
  uint64_t rx_overflows = 0;     // kernel socket-queue drops (SO_RXQ_OVFL)
  uint64_t down_events = 0;      // transitions to "interface down"
  uint64_t recoveries = 0;       // successful re-opens after down
};

class CanSocket {
 public:
  CanSocket() = default;
  ~CanSocket();
  CanSocket(const CanSocket&) = delete;
  CanSocket& operator=(const CanSocket&) = delete;

  // Opens CAN_RAW on `iface` with `filters` (empty = receive everything). Error frames of all
  // classes are delivered. Returns false (and fills error()) if AF_CAN or the interface is
  // missing; a later Recover() may still succeed.
  bool Open(const std::string& iface, const std::vector<Filter>& filters);
  void Close();
  // Takes ownership of an already opened, non-blocking datagram socket carrying struct
  // can_frame (a CAN_RAW socket bound elsewhere, or a socketpair in tests of the ENOBUFS and
  // error-frame paths). Recover() re-opens `iface` as CAN_RAW.
  void Adopt(int fd, const std::string& iface);

  // Sends one standard frame. On ENOBUFS waits for POLLOUT up to `retry_budget_us` in total,
  // then drops it (counted). kDown while the interface is down (frame not sent).
  SendResult Send(const can::Frame& frame, int retry_budget_us = 2000);

  // Receives one frame, waiting up to timeout_ms (0 = poll). *timestamp_ns: kernel receive
  // time (CLOCK_REALTIME, ns). Error frames return kErrorFrame with *error_class = can_id &
  // CAN_ERR_MASK. While down, tries Recover() at most every 20 ms and returns kDown.
  RecvResult Receive(can::Frame* frame, int64_t* timestamp_ns, int timeout_ms,
                     uint32_t* error_class = nullptr);

  // Re-opens the socket if the interface is up again; true when usable.
  bool Recover();

  bool is_open() const { return fd_ >= 0; }
  bool is_down() const { return down_; }
  int fd() const { return fd_; }
  const std::string& iface() const { return iface_; }
  const std::string& error() const { return error_; }
  const SocketStats& stats() const { return stats_; }

 private:
  bool OpenSocket();
  void MarkDown(int err);

  int fd_ = -1;
  bool down_ = false;
  int64_t last_recover_ns_ = 0;
  std::string iface_;
  std::vector<Filter> filters_;
  std::string error_;
  SocketStats stats_;
};

// Monotonic clock in ns (CLOCK_MONOTONIC) and wall clock in ns (CLOCK_REALTIME).
int64_t MonotonicNs();
int64_t RealtimeNs();

}  // namespace felis::hal::socketcan
