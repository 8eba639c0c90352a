// SPDX-License-Identifier: MIT
#include "felis/hal/canbus/slcan.hpp"

namespace felis::hal::canbus::slcan {
namespace {

constexpr char kHexDigits[] = "0123456789ABCDEF";
constexpr size_t kHeaderBytes = 5;                     // 't', 3 ID digits, DLC digit
constexpr size_t kLineStoreBytes = kMaxLineBytes - 1;  // a line without its terminator
constexpr uint8_t kCr = '\r', kLf = '\n', kBel = 0x07;

// The value of one hex digit (either case), or -1.
int HexValue(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

size_t EncodeLine(const can::Frame& frame, char* buf, size_t size) {
  if (frame.id > can::kMaxStandardId || frame.dlc > can::kMaxDlc) return 0;
  const size_t length = kHeaderBytes + 2U * frame.dlc + 1U;
  if (buf == nullptr || size < length) return 0;
  char* p = buf;
  *p++ = 't';
  *p++ = kHexDigits[(frame.id >> 8) & 0xFU];
  *p++ = kHexDigits[(frame.id >> 4) & 0xFU];
  *p++ = kHexDigits[frame.id & 0xFU];
  *p++ = static_cast<char>('0' + frame.dlc);
  for (uint8_t i = 0; i < frame.dlc; ++i) {
    *p++ = kHexDigits[frame.data[i] >> 4];
    *p++ = kHexDigits[frame.data[i] & 0xFU];
  }
  *p++ = '\r';
  return length;
}

bool LineDecoder::Push(uint8_t byte, can::Frame* frame) {
  if (byte == kCr || byte == kLf || byte == kBel) return EndLine(byte == kBel, frame);
  if (overlong_) return false;
  if (length_ == kLineStoreBytes) {
    overlong_ = true;  // no frame line is this long: drop it up to its end
    return false;
  }
  line_[length_++] = static_cast<char>(byte);
  return false;
}

bool LineDecoder::EndLine(bool nack, can::Frame* frame) {
  const size_t n = length_;
  const bool overlong = overlong_;
  Reset();
  if (overlong) {
    ++counters_.overlong;
    return false;
  }
  if (nack || n == 0 || line_[0] != 't') {
    ++counters_.ignored;
    return false;
  }
  const int dlc = n >= kHeaderBytes ? line_[4] - '0' : -1;
  if (dlc < 0 || dlc > can::kMaxDlc || n != kHeaderBytes + 2U * static_cast<size_t>(dlc)) {
    ++counters_.malformed;
    return false;
  }
  uint32_t id = 0;
  for (size_t i = 1; i < 4; ++i) {
    const int v = HexValue(line_[i]);
    if (v < 0) {
      ++counters_.malformed;
      return false;
    }
    id = (id << 4) | static_cast<uint32_t>(v);
  }
  can::Frame f;
  for (int i = 0; i < dlc; ++i) {
    const int hi = HexValue(line_[kHeaderBytes + 2 * i]);
    const int lo = HexValue(line_[kHeaderBytes + 2 * i + 1]);
    if (hi < 0 || lo < 0) {
      ++counters_.malformed;
      return false;
    }
    f.data[i] = static_cast<uint8_t>((hi << 4) | lo);
  }
  if (id > can::kMaxStandardId) {
    ++counters_.malformed;
    return false;
  }
  f.id = id;
  f.dlc = static_cast<uint8_t>(dlc);
  *frame = f;
  ++counters_.frames;
  return true;
}

}  // namespace felis::hal::canbus::slcan
