// SPDX-License-Identifier: MIT
#include "felis/hal/socketcan/candump_log.hpp"

#include <cinttypes>

namespace felis::hal::socketcan {

size_t FormatCandumpLine(int64_t timestamp_ns, const char* iface, const can::Frame& frame,
                         bool error_frame, char* buf, size_t size) {
  const int64_t us = timestamp_ns / 1000;
  const int64_t sec = us / 1'000'000;
  const int64_t frac_us = us % 1'000'000;
  int n = 0;
  if (error_frame) {
    n = std::snprintf(buf, size, "(%" PRId64 ".%06" PRId64 ") %s %08" PRIX32 "#", sec, frac_us,
                      iface, frame.id | 0x20000000U);
  } else if (frame.id > can::kMaxStandardId) {
    n = std::snprintf(buf, size, "(%" PRId64 ".%06" PRId64 ") %s %08" PRIX32 "#", sec, frac_us,
                      iface, frame.id);
  } else {
    n = std::snprintf(buf, size, "(%" PRId64 ".%06" PRId64 ") %s %03" PRIX32 "#", sec, frac_us,
                      iface, frame.id);
  }
  if (n < 0 || static_cast<size_t>(n) >= size) {
    return 0;
  }
  size_t len = static_cast<size_t>(n);
  const uint8_t dlc = frame.dlc > can::kMaxDlc ? can::kMaxDlc : frame.dlc;
  constexpr char kHex[] = "0123456789ABCDEF";
  if (len + size_t{2} * dlc + 2 > size) {
    return 0;
  }
  for (uint8_t i = 0; i < dlc; ++i) {
    buf[len++] = kHex[frame.data[i] >> 4];
    buf[len++] = kHex[frame.data[i] & 0xF];
  }
  buf[len++] = '\n';
  buf[len] = '\0';
  return len;
}

CandumpLogger::~CandumpLogger() {
  Close();
}

bool CandumpLogger::Open(const std::string& path, const std::string& iface) {
  Close();
  iface_ = iface;
  lines_ = 0;
  file_ = std::fopen(path.c_str(), "w");
  return file_ != nullptr;
}

void CandumpLogger::Log(int64_t timestamp_ns, const can::Frame& frame, bool error_frame) {
  if (file_ == nullptr) {
    return;
  }
  char line[96];
  const size_t n =
      FormatCandumpLine(timestamp_ns, iface_.c_str(), frame, error_frame, line, sizeof line);
  if (n > 0 && std::fwrite(line, 1, n, file_) == n) {
    ++lines_;
  }
}

void CandumpLogger::Flush() {
  if (file_ != nullptr) {
    std::fflush(file_);
  }
}

void CandumpLogger::Close() {
  if (file_ != nullptr) {
    std::fclose(file_);
  }
  file_ = nullptr;
}

}  // namespace felis::hal::socketcan
