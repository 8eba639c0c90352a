// SPDX-License-Identifier: MIT
// Writes frames in can-utils' `candump -L` log format, one per line:
//   (1700000000.123456) vcan0 123#DEADBEEF
// which can-utils (canplayer, log2asc), python-can's LogReader / CanutilsLogReader, SavvyCAN
// and cantools read. Error frames are written as candump does: 8 hex digits of can_id with
// CAN_ERR_FLAG (0x20000000) set, then the 8 data bytes.
#pragma once

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include "felis/can/frame.hpp"

namespace felis::hal::socketcan {

// Formats one line (with '\n') into buf; returns its length, or 0 if it does not fit.
// timestamp_ns: CLOCK_REALTIME ns (written as seconds with 6 decimals, as candump does).
// error_frame: `frame.id` is the error class (can_id & CAN_ERR_MASK).
size_t FormatCandumpLine(int64_t timestamp_ns, const char* iface, const can::Frame& frame,
                         bool error_frame, char* buf, size_t size);

class CandumpLogger {
 public:
  CandumpLogger() = default;
  ~CandumpLogger();
  CandumpLogger(const CandumpLogger&) = delete;
  CandumpLogger& operator=(const CandumpLogger&) = delete;

  // Opens (truncates) `path`; false on error.
  bool Open(const std::string& path, const std::string& iface);
  void Log(int64_t timestamp_ns, const can::Frame& frame, bool error_frame = false);
  void Flush();
  void Close();
  bool is_open() const { return file_ != nullptr; }
  uint64_t lines() const { return lines_; }

 private:
  std::FILE* file_ = nullptr;
  std::string iface_;
  uint64_t lines_ = 0;
};

}  // namespace felis::hal::socketcan
